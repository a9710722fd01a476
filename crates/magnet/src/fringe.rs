//! The fringe permeance of one face over another (docs: [`crate::flux_tube`] module doc): the
//! contour of a face moved outwards by s, clipped to the other face, integrated in closed form
//! against Roters' tube length y₀ + π·s/2 with the taper (1 − s/s_max).

use crate::clip::{inside_length, inside_length_rect};
use crate::dual::{DVec, Dual, Point2};
use std::cell::Cell;

/// ∫ L(s)·(1 − s/S)/(y₀ + πs/2) ds over [s0, s1] for L linear from l0 to l1 (module doc).
/// With s = s0 + w·t (w = s1 − s0, t ∈ [0, 1]), y_a = y₀ + β·s0, β = π/2 and ε = β·w/y_a, the
/// numerator is the quadratic p0 + p1·t + p2·t² (p0 = l0·q0, p1 = Δl·q0 − l0·w/S,
/// p2 = −Δl·w/S, q0 = 1 − s0/S, Δl = l1 − l0) and the integral is
/// (w/y_a)·(p0·I0 + p1·I1 + p2·I2), I_n(ε) = ∫₀¹ tⁿ/(1 + ε·t) dt: for ε ≥ 1/8 from
/// I0 = ln(1 + ε)/ε and I_n = (1/n − I_{n−1})/ε, below it I2 = Σ_k (−ε)^k/(k + 3) (20 terms, the
/// error under ε²⁰/23 < 10⁻¹⁹) and I_{n−1} = 1/n − ε·I_n. The same closed form as
/// A·ln(y₁/y₀) + B·(y₁ − y₀) + C·(y₁² − y₀²)/2, but without its slope (l1 − l0)/w: for a
/// narrow interval between two nearly coincident breakpoints (a limb edge nearly parallel to a
/// face side) that form cancels terms ~1/w and its derivatives lose every digit (the torque
/// jittered at the µrad scale, docs/models.md); this one has no division by w.
fn tapered_over_tube<const K: usize>(
    s0: Dual<K>,
    s1: Dual<K>,
    l0: Dual<K>,
    l1: Dual<K>,
    y0: f64,
    s_cap: f64,
) -> Dual<K> {
    let beta = 0.5 * std::f64::consts::PI;
    if s1.v <= s0.v {
        return Dual::c(0.0);
    }
    let w = s1 - s0;
    let ya = y0 + beta * s0;
    let eps = beta * w / ya;
    let q0 = 1.0 - s0 / s_cap;
    let dl = l1 - l0;
    let ws = w / s_cap;
    let (p0, p1, p2) = (l0 * q0, dl * q0 - l0 * ws, -(dl * ws));
    let (i0, i1, i2) = if eps.v >= 0.125 {
        let i0 = (1.0 + eps).ln() / eps;
        let i1 = (1.0 - i0) / eps;
        let i2 = (0.5 - i1) / eps;
        (i0, i1, i2)
    } else {
        let mut i2 = Dual::c(0.0);
        for k in (0..20).rev() {
            // Horner: Σ_k (−ε)^k/(k + 3)
            i2 = 1.0 / (k as f64 + 3.0) - eps * i2;
        }
        let i1 = 0.5 - eps * i2;
        let i0 = 1.0 - eps * i1;
        (i0, i1, i2)
    };
    w / ya * (p0 * i0 + p1 * i1 + p2 * i2)
}

/// Fringe integral of the convex counter-clockwise polygon `poly` over the convex polygon
/// `other`: ∫₀^s_max Λ(s)·(1 − s/s_max)/(y₀ + πs/2) ds, Λ(s) the length inside `other` of the
/// level-s contour
/// of `poly` (every edge moved outwards by s, joined at mitre points; for rectangles the square
/// dilation). Edge by edge, Λ is linear between breakpoints (a moved vertex crossing a side line
/// of `other`, a moved edge line passing a vertex of `other`), sampled at 1/4 and 3/4 of each
/// interval and integrated exactly.
pub(crate) fn contour_fringe_d<const K: usize>(
    poly: &[DVec<K>; 4],
    other: &[DVec<K>],
    reach: [f64; 4],
    y0: f64,
    rect: Option<(f64, f64)>,
    degenerate: &Cell<bool>,
) -> Dual<K> {
    let mut normal = [DVec::ZERO; 4];
    for k in 0..4 {
        let e = poly[(k + 1) % 4] - poly[k];
        normal[k] = DVec::new(e.y, -e.x) / e.length();
    }
    // mitre directions: vertex k moves by s·m_k
    let mut mitre = [DVec::ZERO; 4];
    for k in 0..4 {
        let (a, b) = (normal[(k + 3) % 4], normal[k]);
        mitre[k] = (a + b) / (1.0 + a.dot(b));
    }
    let m = other.len();
    let (mut lo, mut hi) = (Point2::splat(f64::MAX), Point2::splat(f64::MIN));
    for p in other {
        lo = lo.min(p.value());
        hi = hi.max(p.value());
    }
    let mut total = Dual::c(0.0);
    for k in 0..4 {
        let s_max = reach[k];
        if s_max <= 0.0 {
            continue;
        }
        let (v0, v1) = (poly[k], poly[(k + 1) % 4]);
        let (m0, m1) = (mitre[k], mitre[(k + 1) % 4]);
        // the region the edge sweeps is the quadrilateral v0, v1, v1 + s·m1, v0 + s·m0: skip
        // the edge when its bounding box misses the other face's
        let (v0r, v1r, m0r, m1r) = (v0.value(), v1.value(), m0.value(), m1.value());
        let sweep = [v0r, v1r, v1r + m1r * s_max, v0r + m0r * s_max];
        let (slo, shi) = sweep.iter().fold(
            (Point2::splat(f64::MAX), Point2::splat(f64::MIN)),
            |(a, b), p| (a.min(*p), b.max(*p)),
        );
        if slo.x > hi.x || shi.x < lo.x || slo.y > hi.y || shi.y < lo.y {
            continue;
        }
        let n = normal[k];
        let mut breaks = [Dual::c(0.0); 3 * 8];
        let mut nb = 0;
        let mut push = |x: Dual<K>| {
            if x.v > 0.0 && x.v < s_max && nb < breaks.len() {
                breaks[nb] = x;
                nb += 1;
            }
        };
        // the level-s edge lies on the line n·(x − v0) = s (n·m0 = n·m1 = 1): it can meet
        // `other` only while s is within the range of n·(p − v0) over its vertices
        let (mut s_lo, mut s_hi) = (f64::MAX, f64::MIN);
        for j in 0..m {
            let (p, q) = (other[j], other[(j + 1) % m]);
            let sp = n.dot(p - v0);
            s_lo = s_lo.min(sp.v);
            s_hi = s_hi.max(sp.v);
            push(sp);
            let e = q - p;
            let nj = DVec::new(e.y, -e.x);
            for (v, mv) in [(v0, m0), (v1, m1)] {
                let den = nj.dot(mv);
                if den.v.abs() > 1e-12 * nj.value().length() * mv.value().length() {
                    push(nj.dot(p - v) / den);
                }
            }
        }
        let br = &mut breaks[..nb];
        br.sort_by(|a, b| a.v.total_cmp(&b.v));
        let length_at = |x: Dual<K>| match rect {
            Some((a, b)) => inside_length_rect(v0 + m0 * x, v1 + m1 * x, a, b, degenerate),
            None => inside_length(v0 + m0 * x, v1 + m1 * x, other, degenerate),
        };
        let mut s_prev = Dual::c(0.0);
        for &x in br.iter().chain(std::iter::once(&Dual::c(s_max))) {
            if x.v - s_prev.v <= 1e-12 * s_max {
                // two breakpoints coincide: G is the same whichever is kept, but its
                // derivative depends on how they separate on either side of this pose (where
                // a moved edge is parallel to a side of the other face, Λ jumps here); the
                // derivative is not that of either breakpoint alone unless they move alike
                if s_prev.v > 0.0
                    && x.v < s_max
                    && x.d
                        .iter()
                        .zip(&s_prev.d)
                        .any(|(a, b)| (a - b).abs() > 1e-9 * (a.abs() + b.abs()) + 1e-15 * s_max)
                {
                    degenerate.set(true);
                }
                continue;
            }
            if x.v <= s_lo || s_prev.v >= s_hi {
                // the whole interval's contour misses `other`: Λ = 0
                s_prev = x;
                continue;
            }
            let w = x - s_prev;
            let (la, lb) = (length_at(s_prev + 0.25 * w), length_at(s_prev + 0.75 * w));
            let (l0, l1) = (1.5 * la - 0.5 * lb, 1.5 * lb - 0.5 * la);
            total = total + tapered_over_tube(s_prev, x, l0, l1, y0, s_max);
            s_prev = x;
        }
    }
    total
}

/// [`contour_fringe_d`] of plain points.
#[cfg(test)]
pub(crate) fn contour_fringe(
    poly: &[Point2; 4],
    other: &[Point2],
    reach: [f64; 4],
    y0: f64,
) -> f64 {
    let p: [DVec<0>; 4] = poly.map(DVec::c);
    let o: Vec<DVec<0>> = other.iter().map(|&q| DVec::c(q)).collect();
    contour_fringe_d(&p, &o, reach, y0, None, &Cell::new(false)).v
}

#[cfg(test)]
mod tests {
    //! A straight edge inside the other face gives Roters' quarter hollow cylinder; a contour
    //! straddling a side integrates as a fine midpoint rule of the same contour length does.
    use super::*;
    use crate::clip::{inside_length_f, rect};

    #[test]
    fn edge_inside_other_face_is_quarter_hollow_cylinder() {
        let (l, g, s) = (1.0, 0.1, 0.3);
        let big = rect(10.0, 10.0);
        // a 1 x 1 square deep inside a big face: Λ(s) = 4(l + 2s) (square dilation)
        let sq = rect(0.5 * l, 0.5 * l);
        let got = contour_fringe(&sq, &big, [s; 4], g);
        let pi = std::f64::consts::PI;
        let n = 100_000;
        let expect: f64 = (0..n)
            .map(|i| {
                let si = (i as f64 + 0.5) * s / n as f64;
                4.0 * (l + 2.0 * si) * (1.0 - si / s) / (g + pi * si / 2.0) * s / n as f64
            })
            .sum();
        assert!((got - expect).abs() < 1e-8 * expect, "{got} vs {expect}");
        // a square straddling a tilted triangle's side: exact piecewise integration against
        // a fine midpoint rule of the same contour length
        let tri = [
            Point2::new(-5.0, -5.0),
            Point2::new(0.3, -5.0),
            Point2::new(0.2, 3.0),
        ];
        let sq = [
            Point2::new(-0.2, -0.4),
            Point2::new(0.5, -0.4),
            Point2::new(0.5, 0.3),
            Point2::new(-0.2, 0.3),
        ];
        let exact = contour_fringe(&sq, &tri, [s; 4], g);
        let n = 100_000;
        let mut q = 0.0;
        for i in 0..n {
            let si = (i as f64 + 0.5) * s / n as f64;
            let o = [
                sq[0] + Point2::new(-si, -si),
                sq[1] + Point2::new(si, -si),
                sq[2] + Point2::new(si, si),
                sq[3] + Point2::new(-si, si),
            ];
            let li: f64 = (0..4)
                .map(|k| inside_length_f(o[k], o[(k + 1) % 4], &tri))
                .sum();
            q += li * (1.0 - si / s) / (g + pi * si / 2.0) * s / n as f64;
        }
        assert!((exact - q).abs() < 1e-6 * q, "{exact} vs {q}");
    }
}
