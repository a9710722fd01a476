//! The hypervolume indicator: the Lebesgue measure of the region dominated by a set of points
//! (minimised objectives) and bounded by a reference point r, HV = λ(∪_p [p, r]).
//!
//! Exact in any dimension by slicing (Hypervolume by Slicing Objectives, While, Hingston,
//! Barone & Huband 2006): sorted by the last objective z, HV_d = Σ_i (z_{i+1} − z_i)·HV_{d−1}
//! (the first i points, projected), with the 2-D staircase sweep as the base case. In 3-D the
//! 2-D slice is kept as a staircase updated point by point (O(n·k), k its size); exact in
//! every case.

/// Hypervolume of `points` with respect to `reference`. Points not strictly better than the
/// reference in every objective, or not finite, add nothing.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let d = reference.len();
    let pts: Vec<&[f64]> = points
        .iter()
        .map(|p| p.as_slice())
        .filter(|p| p.len() == d && p.iter().zip(reference).all(|(x, r)| x.is_finite() && x < r))
        .collect();
    slice(pts, reference, d)
}

fn slice(mut pts: Vec<&[f64]>, r: &[f64], d: usize) -> f64 {
    if pts.is_empty() {
        return 0.0;
    }
    match d {
        1 => r[0] - pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        2 => {
            pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
            let mut area = 0.0;
            let mut prev = r[1];
            for p in pts {
                if p[1] < prev {
                    area += (r[0] - p[0]) * (prev - p[1]);
                    prev = p[1];
                }
            }
            area
        }
        3 => {
            pts.sort_by(|a, b| a[2].total_cmp(&b[2]));
            // the 2-D staircase of the points below the slice: x ascending, y descending
            let mut stair: Vec<(f64, f64)> = Vec::new();
            let mut area = 0.0;
            let mut vol = 0.0;
            for i in 0..pts.len() {
                let (x, y) = (pts[i][0], pts[i][1]);
                // predecessor: last step with x' <= x; dominated if its y' <= y
                let at = stair.partition_point(|s| s.0 <= x);
                if !(at > 0 && stair[at - 1].1 <= y) {
                    // drop the steps p dominates (x' >= x, y' >= y): they follow `at`
                    let end = at + stair[at..].iter().take_while(|s| s.1 >= y).count();
                    stair.splice(at..end, [(x, y)]);
                    let mut prev = r[1];
                    area = 0.0;
                    for s in &stair {
                        area += (r[0] - s.0) * (prev - s.1);
                        prev = s.1;
                    }
                }
                let top = if i + 1 < pts.len() {
                    pts[i + 1][2]
                } else {
                    r[2]
                };
                vol += (top - pts[i][2]) * area;
            }
            vol
        }
        _ => {
            pts.sort_by(|a, b| a[d - 1].total_cmp(&b[d - 1]));
            let mut vol = 0.0;
            for i in 0..pts.len() {
                let top = if i + 1 < pts.len() {
                    pts[i + 1][d - 1]
                } else {
                    r[d - 1]
                };
                let h = top - pts[i][d - 1];
                if h > 0.0 {
                    vol += h * slice(pts[..=i].to_vec(), r, d - 1);
                }
            }
            vol
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_d_staircase_by_hand() {
        // union of [1,4]x[3,4], [2,4]x[2,4], [3,4]x[1,4]: columns of heights 1, 2, 3
        let p = vec![
            vec![2.0, 2.0],
            vec![1.0, 3.0],
            vec![3.0, 1.0],
            vec![3.0, 3.0],
        ];
        assert_eq!(hypervolume(&p, &[4.0, 4.0]), 6.0);
        // a point outside the reference box adds nothing
        assert_eq!(hypervolume(&[vec![5.0, 0.0]], &[4.0, 4.0]), 0.0);
        assert_eq!(hypervolume(&[], &[4.0, 4.0]), 0.0);
    }

    #[test]
    fn three_d_by_inclusion_exclusion() {
        // two boxes to r = (2,2,2): from (0,1,1) [vol 2·1·1 = 2] and (1,0,0) [vol 1·2·2 = 4];
        // their intersection from (1,1,1): vol 1; union 5
        let p = vec![vec![0.0, 1.0, 1.0], vec![1.0, 0.0, 0.0]];
        assert_eq!(hypervolume(&p, &[2.0, 2.0, 2.0]), 5.0);
        // one point: the box
        assert_eq!(
            hypervolume(&[vec![0.5, 0.25, 0.0]], &[1.0, 1.0, 1.0]),
            0.5 * 0.75
        );
    }

    #[test]
    fn dense_linear_front_tends_to_the_integral() {
        // f2 = 1 − f1 on [0,1], r = (1,1): HV → 1/2 from below as the sampling gets dense
        let n = 2000;
        let p: Vec<Vec<f64>> = (0..=n)
            .map(|i| {
                let x = i as f64 / n as f64;
                vec![x, 1.0 - x]
            })
            .collect();
        let hv = hypervolume(&p, &[1.0, 1.0]);
        assert!(hv < 0.5 && hv > 0.5 - 1.0 / n as f64, "{hv}");
        // 3-D simplex front x+y+z = 1, r = (1,1,1): the corner region's volume 1 − 1/6 = 5/6
        let k = 40;
        let mut s = Vec::new();
        for i in 0..=k {
            for j in 0..=k - i {
                let (x, y) = (i as f64 / k as f64, j as f64 / k as f64);
                s.push(vec![x, y, 1.0 - x - y]);
            }
        }
        let hv3 = hypervolume(&s, &[1.0, 1.0, 1.0]);
        // the staircase of the 3-D case agrees with plain slicing through a 4-D embedding
        // (a constant fourth objective 0 with reference 1 leaves the volume unchanged)
        let s4: Vec<Vec<f64>> = s.iter().map(|p| vec![p[0], p[1], p[2], 0.0]).collect();
        let hv4 = hypervolume(&s4[..200], &[1.0, 1.0, 1.0, 1.0]);
        assert!((hv4 - hypervolume(&s[..200], &[1.0, 1.0, 1.0])).abs() < 1e-12);
        assert!(hv3 < 5.0 / 6.0 && hv3 > 5.0 / 6.0 - 0.06, "{hv3}");
    }
}
