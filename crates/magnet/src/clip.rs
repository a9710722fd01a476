//! Clipping in a face chart: the area of a polygon, the length of a segment inside a convex
//! polygon (Cyrus–Beck) or a rectangle (Liang–Barsky), and a quad clipped to a rectangle
//! (Sutherland–Hodgman), all in [`Dual`] numbers with the ties flagged where the exact
//! derivative is one-sided.

use crate::dual::{DVec, Dual, Point2};
use std::cell::Cell;

/// Area of the polygon `poly` (shoelace formula).
#[inline]
pub(crate) fn area<const K: usize>(poly: &[DVec<K>]) -> Dual<K> {
    let n = poly.len();
    if n < 3 {
        return Dual::c(0.0);
    }
    let mut s = Dual::c(0.0);
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        s = s + (p.x * q.y - q.x * p.y);
    }
    0.5 * s.abs()
}

/// Length of the segment p0→p1 inside the convex counter-clockwise polygon `poly`
/// (Cyrus–Beck clipping).
#[inline]
pub(crate) fn inside_length<const K: usize>(
    p0: DVec<K>,
    p1: DVec<K>,
    poly: &[DVec<K>],
    degenerate: &Cell<bool>,
) -> Dual<K> {
    let d = p1 - p0;
    let n = poly.len();
    // inside edge v→w: cross(w − v, x − v) ≥ 0, at p0 and its rate along d
    let sides = (0..n).map(|k| {
        let (v, w) = (poly[k], poly[(k + 1) % n]);
        let e = w - v;
        (
            e.x * (p0.y - v.y) - e.y * (p0.x - v.x),
            e.x * d.y - e.y * d.x,
            e.value().length_squared(),
        )
    });
    clip_length(d, sides, degenerate)
}

/// [`inside_length`] for the rectangle |x| ≤ a, |y| ≤ b (Liang–Barsky: each side's half-plane
/// is one coordinate bound), with the same tie flags.
#[inline]
pub(crate) fn inside_length_rect<const K: usize>(
    p0: DVec<K>,
    p1: DVec<K>,
    a: f64,
    b: f64,
    degenerate: &Cell<bool>,
) -> Dual<K> {
    let d = p1 - p0;
    // (signed distance of p0 inside the side, its rate along d): bottom, right, top, left
    let sides = [
        (p0.y + b, d.y, 1.0),
        (-p0.x + a, -d.x, 1.0),
        (-p0.y + b, -d.y, 1.0),
        (p0.x + a, d.x, 1.0),
    ];
    clip_length(d, sides, degenerate)
}

/// Length of the segment of direction `d` inside the half-planes g0 + t·gd ≥ 0, t ∈ [0, 1], each
/// given as (g0, gd, squared scale of g); flags a tie (a side through an end, or parallel and on it), where
/// the exact derivative is one-sided.
#[inline(always)]
fn clip_length<const K: usize>(
    d: DVec<K>,
    sides: impl IntoIterator<Item = (Dual<K>, Dual<K>, f64)>,
    degenerate: &Cell<bool>,
) -> Dual<K> {
    let tol = 1e-12 * d.value().length();
    let (mut t0, mut t1) = (Dual::c(0.0), Dual::c(1.0));
    for (g0, gd, scale2) in sides {
        if gd.v.abs() < 1e-300 {
            if g0.v.abs() <= tol * scale2.sqrt() {
                degenerate.set(true);
            }
            if g0.v < 0.0 {
                return Dual::c(0.0);
            }
            continue;
        }
        let t = -g0 / gd;
        if gd.v > 0.0 {
            if (t.v - t0.v).abs() <= 1e-12 {
                degenerate.set(true);
            }
            t0 = t0.max(t);
        } else {
            if (t.v - t1.v).abs() <= 1e-12 {
                degenerate.set(true);
            }
            t1 = t1.min(t);
        }
        if t0.v >= t1.v {
            return Dual::c(0.0);
        }
    }
    (t1 - t0) * d.length()
}

/// [`inside_length`] of plain points.
#[cfg(test)]
pub(crate) fn inside_length_f(p0: Point2, p1: Point2, poly: &[Point2]) -> f64 {
    let o: Vec<DVec<0>> = poly.iter().map(|&q| DVec::c(q)).collect();
    inside_length(DVec::c(p0), DVec::c(p1), &o, &Cell::new(false)).v
}

/// The part of the convex polygon `q` inside the rectangle |x| ≤ a, |y| ≤ b (Sutherland–Hodgman
/// against the rectangle's four sides): up to 8 vertices and their count.
#[inline]
pub(crate) fn clip_to_rect<const K: usize>(
    q: &[DVec<K>; 4],
    a: f64,
    b: f64,
    degenerate: &Cell<bool>,
) -> ([DVec<K>; 8], usize) {
    let tol = 1e-12 * (a + b);
    let mut cur: [DVec<K>; 8] = [DVec::ZERO; 8];
    let mut n = 4;
    cur[..4].copy_from_slice(q);
    // half-planes s·x_axis ≤ lim: (axis, sign, limit)
    for (axis, sign, lim) in [(0, 1.0, a), (0, -1.0, a), (1, 1.0, b), (1, -1.0, b)] {
        let mut next = [DVec::ZERO; 8];
        let mut m = 0;
        let d = |p: DVec<K>| (if axis == 0 { p.x } else { p.y }) * sign - lim;
        for i in 0..n {
            let (p, r) = (cur[i], cur[(i + 1) % n]);
            let (dp, dr) = (d(p), d(r));
            if dp.v.abs() <= tol {
                // a corner on a side: the overlap's derivative is one-sided here
                degenerate.set(true);
            }
            if dp.v <= 0.0 {
                next[m] = p;
                m += 1;
            }
            if (dp.v < 0.0 && dr.v > 0.0) || (dp.v > 0.0 && dr.v < 0.0) {
                next[m] = p + (r - p) * (dp / (dp - dr));
                m += 1;
            }
        }
        n = m;
        cur = next;
        if n == 0 {
            break;
        }
    }
    (cur, n)
}

/// The rectangle |x| ≤ a, |y| ≤ b, counter-clockwise from (−a, −b).
pub(crate) fn rect(a: f64, b: f64) -> [Point2; 4] {
    [
        Point2::new(-a, -b),
        Point2::new(a, -b),
        Point2::new(a, b),
        Point2::new(-a, b),
    ]
}

#[cfg(test)]
mod tests {
    //! The rectangle's coordinate-bound clip agrees with the general convex clip.
    use super::*;

    #[test]
    fn rectangle_clip_equals_general_clip() {
        let (a, b) = (0.7, 0.4);
        let r: Vec<DVec<0>> = rect(a, b).iter().map(|&p| DVec::c(p)).collect();
        let mut x = 0x1234_5678_9abc_def1u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
        };
        for _ in 0..2000 {
            let (p0, p1) = (
                DVec::c(Point2::new(next(), next())),
                DVec::c(Point2::new(next(), next())),
            );
            let f = Cell::new(false);
            let g = inside_length(p0, p1, &r, &f).v;
            let h = inside_length_rect(p0, p1, a, b, &f).v;
            assert!((g - h).abs() < 1e-12, "{g} vs {h}");
        }
    }
}
