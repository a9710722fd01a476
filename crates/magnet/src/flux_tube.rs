//! Air-gap flux tubes between one stator face and one limb tip, from their 3-D shapes.
//!
//! Stator faces ([`GapModel::faces`], per pitch): the pole face, and the magnet's inner face in
//! [`MAGNET_STRIPS`] strips (their potential graded between the magnet's ends, see
//! [`crate::network::Nodes::stator_face`]). Each face is a rectangle of its own chart, with the
//! fringe reach of each edge: pole-face sides t/2, pole-face ends the pole's radial depth (the
//! tubes off the pole piece's top and bottom faces), strip ends the magnet's radial length, strip
//! sides none (they adjoin the pole face and the other strip). The pole-face description below
//! applies to every face.
//!
//! Both faces lie on concentric spheres (pole faces at R_i = R_s + g, limb tips at R_s), so the
//! radial gap is g at every α; what changes with (θm, θh, α) is how the faces overlap when seen
//! radially, and how far their edges are apart. Each face is mapped to a chart of the mid-gap
//! sphere (radius R_g), the Lambert equal-area projection in the carrier frame R1:
//! u = R_g·(azimuth − pole azimuth), v = R_g·n_z (areas on the sphere are kept exactly). The pole
//! face is the rectangle |u| ≤ a = R_g·β_p/2, |v| ≤ b = R_g·h_p/(2R_i); the limb tip's four
//! corners (azimuth ±β_l/2, height ±h_l/2 in the propeller frame R3) are rotated by R1ᵀ·R3 and
//! mapped, giving a convex quadrilateral Q. So α, θm and θh enter through the 3-D rotation only.
//!
//! Permeance (Roters' flux tubes, docs/references.md §2): straight tubes over the overlap, μ0·A₀/g
//! (A₀ by clipping the quad to the face's rectangle), plus fringe tubes whose length grows with the
//! edge-to-edge distance s: dG = μ0·dA/(2g + π·s/2), Roters' quarter hollow cylinder with inner
//! radius 4g/π. The straight part 2g rather than g makes the torque continuous when an edge
//! crosses another: the overlap stops changing there (rate h/g → 0) while the two fringes trade
//! places, and with 2g the permeance changes at h/(2g) from both sides — half the overlap rate, as
//! the symmetry of two aligned edges requires (with g the torque would jump by ½u²·h/g).
//! The fringe region of a face is the ring swept by its contour moved outwards by s (edges
//! offset by s and joined at mitre points: for rectangles the square dilation, corners
//! included), clipped to the other face; with Λ(s) the clipped contour length,
//! G_f = μ0·∫₀^s_max Λ(s)·(1 − s/s_max)/(y₀ + π·s/2) ds, y₀ = 2g,
//! the taper (1 − s/s_max) fading the tubes out towards the end of the flank they land on (a
//! sharp cut-off would put a kink in G, a step in the torque, whenever an edge distance passes
//! s_max),
//! integrated exactly: edge by edge, Λ is linear in s between the breakpoints where a moved
//! vertex crosses a side of the other face or a moved edge passes one of its vertices (it is
//! sampled inside each interval, since it may jump at a breakpoint), in closed form (log and
//! polynomial terms, see `tapered_over_tube`).
//! Limb-tip edges sweep over the pole face up to the limb's flank height (s_max = R_s − r_c);
//! pole-face edges sweep over the limb tip up to half the magnet thickness (beyond it the
//! neighbouring pole is nearer). With the corners included, the permeance stays C¹ when
//! parallel edges cross (α = 0), so the torque is continuous. The fringes make
//! the stiffness near alignment even when the overlap does not change (pole face wider than limb
//! tip): G then depends on the edge-to-edge distances through the logarithms. G is continuous
//! and piecewise smooth in the angles, its derivative (the torque) continuous.

use crate::geometry::Geometry;
use crate::material::MU0;
use nalgebra::{Rotation3, Vector3};
use parry3d_f64::math::Vector2;
use rmct_core::units::wrap_pi;
use std::cell::Cell;

/// Strips of each magnet's inner face, a global constant of the model (docs/models.md): one per
/// half-magnet, the lowest order. Not converged in it: 4 or 8 strips change the FEM geometry's
/// α = 0 stiffness by −30 to −36 %.
pub const MAGNET_STRIPS: usize = 2;
/// Reach of the pole face's side-edge fringes over a limb tip, in half magnet thicknesses (issue
/// 3's t/2: beyond it the neighbouring face is nearer).
pub const POLE_SIDE_REACH: f64 = 1.0;

/// Permeance of one pole–limb air-gap element.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TubePermeance {
    /// Permeance [Wb/A].
    pub permeance: f64,
    /// Overlap area A₀ of the faces [m²].
    pub overlap_m2: f64,
    /// The faces are farther apart than the fringe reach plus a margin of 10⁻³·R_g (so a
    /// rotation by less than 10⁻³ rad leaves the permeance zero).
    pub far: bool,
}

/// One stator face on the bore: a rectangle |u| ≤ a, |v| ≤ b of its own chart, centred at
/// `offset_rad` of azimuth from its pole's centre, with the fringe reach of each of its edges
/// over a limb tip (order: bottom, +u side, top, −u side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatorFace {
    /// Azimuth of the face centre from the centre of pole k [rad].
    pub offset_rad: f64,
    /// Half-width in the chart [m].
    pub a: f64,
    /// Half-height in the chart [m].
    pub b: f64,
    /// Fringe reach of each edge over a limb tip [m].
    pub reach: [f64; 4],
}

/// The air-gap model of one geometry.
#[derive(Debug, Clone)]
pub struct GapModel {
    rg: f64,
    gap: f64,
    limb_half_span: f64,
    limb_nz: f64,
    s_max_pole: f64,
    /// Faces of one pitch (pole k's face first).
    pub faces: Vec<StatorFace>,
}

/// A number carrying its derivatives along `K` directions (forward-mode differentiation, the
/// chain rule applied step by step): the air-gap permeance computed in it carries ∂G/∂θm, ∂G/∂θh
/// and ∂G/∂α exactly, the derivatives of the same closed form (module doc) rather than central
/// differences of it. Branches (clipping, breakpoint ordering, pruning) follow the value, so on
/// each smooth piece of G the derivative is that piece's; real parts are computed by the same
/// operations in the same order as plain `f64` code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const K: usize> {
    /// Value.
    pub v: f64,
    /// Derivatives.
    pub d: [f64; K],
}

impl<const K: usize> Dual<K> {
    /// A constant (zero derivatives).
    #[inline]
    pub fn c(v: f64) -> Self {
        Self { v, d: [0.0; K] }
    }
    #[inline]
    fn ln(self) -> Self {
        let inv = 1.0 / self.v;
        Self {
            v: self.v.ln(),
            d: self.d.map(|x| x * inv),
        }
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        let k = if r > 0.0 { 0.5 / r } else { 0.0 };
        Self {
            v: r,
            d: self.d.map(|x| x * k),
        }
    }
    #[inline]
    fn abs(self) -> Self {
        if self.v < 0.0 {
            -self
        } else {
            self
        }
    }
    /// The larger by value (as `f64::max`).
    #[inline]
    fn max(self, o: Self) -> Self {
        if o.v > self.v {
            o
        } else {
            self
        }
    }
    /// The smaller by value (as `f64::min`).
    #[inline]
    fn min(self, o: Self) -> Self {
        if o.v < self.v {
            o
        } else {
            self
        }
    }
}

macro_rules! dual_ops {
    ($tr:ident, $f:ident, $body:expr, $sbody:expr) => {
        impl<const K: usize> std::ops::$tr for Dual<K> {
            type Output = Self;
            #[inline]
            fn $f(self, o: Self) -> Self {
                $body(self, o)
            }
        }
        impl<const K: usize> std::ops::$tr<f64> for Dual<K> {
            type Output = Self;
            #[inline]
            fn $f(self, o: f64) -> Self {
                $sbody(self, o)
            }
        }
    };
}

dual_ops!(
    Add,
    add,
    |a: Dual<K>, b: Dual<K>| {
        let mut d = a.d;
        for (x, y) in d.iter_mut().zip(&b.d) {
            *x += y;
        }
        Dual { v: a.v + b.v, d }
    },
    |a: Dual<K>, b: f64| Dual { v: a.v + b, d: a.d }
);
dual_ops!(
    Sub,
    sub,
    |a: Dual<K>, b: Dual<K>| {
        let mut d = a.d;
        for (x, y) in d.iter_mut().zip(&b.d) {
            *x -= y;
        }
        Dual { v: a.v - b.v, d }
    },
    |a: Dual<K>, b: f64| Dual { v: a.v - b, d: a.d }
);
dual_ops!(
    Mul,
    mul,
    |a: Dual<K>, b: Dual<K>| {
        let d = std::array::from_fn(|i| a.d[i] * b.v + a.v * b.d[i]);
        Dual { v: a.v * b.v, d }
    },
    |a: Dual<K>, b: f64| Dual {
        v: a.v * b,
        d: a.d.map(|x| x * b)
    }
);
dual_ops!(
    Div,
    div,
    |a: Dual<K>, b: Dual<K>| {
        let q = a.v / b.v;
        let inv = 1.0 / b.v;
        let d = std::array::from_fn(|i| (a.d[i] - q * b.d[i]) * inv);
        Dual { v: q, d }
    },
    |a: Dual<K>, b: f64| Dual {
        v: a.v / b,
        d: a.d.map(|x| x / b)
    }
);

impl<const K: usize> std::ops::Neg for Dual<K> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl<const K: usize> std::ops::Mul<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn mul(self, o: Dual<K>) -> Dual<K> {
        o * self
    }
}
impl<const K: usize> std::ops::Sub<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn sub(self, o: Dual<K>) -> Dual<K> {
        Dual {
            v: self - o.v,
            d: o.d.map(|x| -x),
        }
    }
}
impl<const K: usize> std::ops::Add<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn add(self, o: Dual<K>) -> Dual<K> {
        o + self
    }
}

/// A point of a chart with [`Dual`] coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DVec<const K: usize> {
    /// u [m].
    pub x: Dual<K>,
    /// v [m].
    pub y: Dual<K>,
}

impl<const K: usize> DVec<K> {
    const ZERO: Self = Self {
        x: Dual {
            v: 0.0,
            d: [0.0; K],
        },
        y: Dual {
            v: 0.0,
            d: [0.0; K],
        },
    };
    #[inline]
    fn new(x: Dual<K>, y: Dual<K>) -> Self {
        Self { x, y }
    }
    /// A constant point.
    #[inline]
    pub fn c(p: Vector2) -> Self {
        Self::new(Dual::c(p.x), Dual::c(p.y))
    }
    /// The value.
    #[inline]
    pub fn value(&self) -> Vector2 {
        Vector2::new(self.x.v, self.y.v)
    }
    #[inline]
    fn dot(self, o: Self) -> Dual<K> {
        self.x * o.x + self.y * o.y
    }
    #[inline]
    fn length(self) -> Dual<K> {
        self.dot(self).sqrt()
    }
}
impl<const K: usize> std::ops::Add for DVec<K> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y)
    }
}
impl<const K: usize> std::ops::Sub for DVec<K> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y)
    }
}
impl<const K: usize> std::ops::Mul<Dual<K>> for DVec<K> {
    type Output = Self;
    #[inline]
    fn mul(self, s: Dual<K>) -> Self {
        Self::new(self.x * s, self.y * s)
    }
}
impl<const K: usize> std::ops::Mul<f64> for DVec<K> {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        Self::new(self.x * s, self.y * s)
    }
}
impl<const K: usize> std::ops::Div<Dual<K>> for DVec<K> {
    type Output = Self;
    #[inline]
    fn div(self, s: Dual<K>) -> Self {
        Self::new(self.x / s, self.y / s)
    }
}

fn area<const K: usize>(poly: &[DVec<K>]) -> Dual<K> {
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
fn inside_length<const K: usize>(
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
fn inside_length_rect<const K: usize>(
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
fn contour_fringe_d<const K: usize>(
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
    let (mut lo, mut hi) = (Vector2::splat(f64::MAX), Vector2::splat(f64::MIN));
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
            (Vector2::splat(f64::MAX), Vector2::splat(f64::MIN)),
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
fn contour_fringe(poly: &[Vector2; 4], other: &[Vector2], reach: [f64; 4], y0: f64) -> f64 {
    let p: [DVec<0>; 4] = poly.map(DVec::c);
    let o: Vec<DVec<0>> = other.iter().map(|&q| DVec::c(q)).collect();
    contour_fringe_d(&p, &o, reach, y0, None, &Cell::new(false)).v
}

/// [`inside_length`] of plain points.
#[cfg(test)]
fn inside_length_f(p0: Vector2, p1: Vector2, poly: &[Vector2]) -> f64 {
    let o: Vec<DVec<0>> = poly.iter().map(|&q| DVec::c(q)).collect();
    inside_length(DVec::c(p0), DVec::c(p1), &o, &Cell::new(false)).v
}

/// The part of the convex polygon `q` inside the rectangle |x| ≤ a, |y| ≤ b (Sutherland–Hodgman
/// against the rectangle's four sides): up to 8 vertices and their count.
fn clip_to_rect<const K: usize>(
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

fn rect(a: f64, b: f64) -> [Vector2; 4] {
    [
        Vector2::new(-a, -b),
        Vector2::new(a, -b),
        Vector2::new(a, b),
        Vector2::new(-a, b),
    ]
}

impl GapModel {
    /// The model of a geometry.
    pub fn new(geo: &Geometry) -> Self {
        let rg = geo.gap_mid_radius_m();
        let half_t = 0.5 * geo.magnet_thickness_m;
        let pole = StatorFace {
            offset_rad: 0.0,
            a: 0.5 * rg * geo.pole_face_span_rad,
            b: rg * (0.5 * geo.pole_height_m / geo.pole_face_radius_m).min(1.0),
            reach: [
                geo.pole_radial_length_m,
                POLE_SIDE_REACH * half_t,
                geo.pole_radial_length_m,
                POLE_SIDE_REACH * half_t,
            ],
        };
        let mut faces = vec![pole];
        {
            let slot = geo.pitch_rad - geo.pole_face_span_rad;
            let b = rg * (0.5 * geo.magnet_height_m / geo.pole_face_radius_m).min(1.0);
            let m = MAGNET_STRIPS as f64;
            // side fringes of a strip reach its own width (t/M): with them each face's
            // permeance stays C¹ when a limb edge crosses a face boundary (module doc, 2g)
            let side = geo.magnet_thickness_m / m;
            for j in 0..MAGNET_STRIPS {
                faces.push(StatorFace {
                    offset_rad: 0.5 * geo.pole_face_span_rad + (j as f64 + 0.5) / m * slot,
                    a: 0.5 / m * rg * slot,
                    b,
                    reach: [
                        geo.magnet_radial_length_m,
                        side,
                        geo.magnet_radial_length_m,
                        side,
                    ],
                });
            }
        }
        Self {
            rg,
            gap: geo.air_gap_m,
            limb_half_span: 0.5 * geo.limb_span_rad,
            limb_nz: (0.5 * geo.limb_height_m / geo.sphere_radius_m).min(1.0),
            s_max_pole: geo.limb_flank_m(),
            faces,
        }
    }

    /// The limb tip's corners in the chart of the pole at azimuth `pole_rad` (R1), for the limb
    /// at azimuth `limb_rad` (R3) and the relative rotation `rel` = R1ᵀ·R3; `None` when the limb
    /// is centred opposite the pole (the chart's seam).
    pub fn limb_quad(
        &self,
        rel: &Rotation3<f64>,
        pole_rad: f64,
        limb_rad: f64,
    ) -> Option<[Vector2; 4]> {
        let c1 = rel * Vector3::new(limb_rad.cos(), limb_rad.sin(), 0.0);
        let az_c = c1.y.atan2(c1.x);
        let d = wrap_pi(az_c - pole_rad);
        // Only a limb centred opposite the pole is dropped (the chart's seam, where u jumps by
        // 2π·R_g): its near edge is then π − h from the pole centre, beyond the pole face and the
        // fringe reach for any valid geometry, so the permeance is zero on both sides of the cut.
        if d.abs() > std::f64::consts::PI - 1e-9 {
            return None;
        }
        let nz = self.limb_nz;
        let cz = (1.0 - nz * nz).sqrt();
        let corner = |da: f64, z: f64| {
            let ang = limb_rad + da;
            let p = rel * Vector3::new(ang.cos() * cz, ang.sin() * cz, z);
            let u = d + wrap_pi(p.y.atan2(p.x) - az_c);
            Vector2::new(self.rg * u, self.rg * p.z)
        };
        let h = self.limb_half_span;
        Some([
            corner(-h, -nz),
            corner(h, -nz),
            corner(h, nz),
            corner(-h, nz),
        ])
    }

    /// Permeance of the element between pole k's face (pole centre at azimuth `pole_rad`) and
    /// the limb at `limb_rad` (module doc); zero and `far` for a limb centred opposite the pole (see
    /// [`GapModel::limb_quad`]).
    pub fn permeance(
        &self,
        rel: &Rotation3<f64>,
        pole_rad: f64,
        limb_rad: f64,
        buf: &mut Vec<Vector2>,
    ) -> TubePermeance {
        self.face_permeance(0, rel, pole_rad, limb_rad, buf)
    }

    /// Permeance between stator face `face` of the pitch whose pole is centred at `pole_rad` and
    /// the limb at `limb_rad`.
    pub fn face_permeance(
        &self,
        face: usize,
        rel: &Rotation3<f64>,
        pole_rad: f64,
        limb_rad: f64,
        buf: &mut Vec<Vector2>,
    ) -> TubePermeance {
        let f = &self.faces[face];
        let Some(q) = self.limb_quad(rel, pole_rad + f.offset_rad, limb_rad) else {
            return TubePermeance {
                far: true,
                ..Default::default()
            };
        };
        self.quad_permeance(f, &q, buf)
    }

    /// Permeance of the element for a limb quad already in the face's chart.
    pub fn quad_permeance(
        &self,
        f: &StatorFace,
        q: &[Vector2; 4],
        buf: &mut Vec<Vector2>,
    ) -> TubePermeance {
        let qd: [DVec<0>; 4] = q.map(DVec::c);
        let (t, clipped, n) = self.quad_permeance_d(f, &qd);
        buf.clear();
        buf.extend(clipped[..n].iter().map(|p| p.value()));
        t_plain(&t)
    }

    /// [`GapModel::quad_permeance`] of a quad whose corners carry derivatives: the permeance
    /// with its derivatives along the same directions, and the overlap polygon.
    pub fn quad_permeance_d<const K: usize>(
        &self,
        f: &StatorFace,
        q: &[DVec<K>; 4],
    ) -> (TubeDual<K>, [DVec<K>; 8], usize) {
        let (a, b, g) = (f.a, f.b, self.gap);
        // reach of the fringes across the face's sides (u) and ends (v)
        let ru = f.reach[1].max(f.reach[3]).max(self.s_max_pole);
        let rv = f.reach[0].max(f.reach[2]).max(self.s_max_pole);
        let (mut umin, mut umax, mut vmin, mut vmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in q {
            umin = umin.min(p.x.v);
            umax = umax.max(p.x.v);
            vmin = vmin.min(p.y.v);
            vmax = vmax.max(p.y.v);
        }
        if umin > a + ru || umax < -a - ru || vmin > b + rv || vmax < -b - rv {
            let m = 1e-3 * self.rg;
            let (ru, rv) = (ru + m, rv + m);
            let far = umin > a + ru || umax < -a - ru || vmin > b + rv || vmax < -b - rv;
            return (
                TubeDual {
                    permeance: Dual::c(0.0),
                    overlap_m2: 0.0,
                    far,
                    degenerate: false,
                },
                [DVec::ZERO; 8],
                0,
            );
        }
        let p = rect(a, b).map(DVec::c);
        let degenerate = Cell::new(false);
        let (clipped, n) = clip_to_rect(q, a, b, &degenerate);
        let a0 = area(&clipped[..n]);
        // limb-tip contours over the pole face, pole-face contours over the limb tip
        let fringe = contour_fringe_d(
            q,
            &p,
            [self.s_max_pole; 4],
            2.0 * g,
            Some((a, b)),
            &degenerate,
        ) + contour_fringe_d(&p, q, f.reach, 2.0 * g, None, &degenerate);
        (
            TubeDual {
                permeance: MU0 * (a0 / g + fringe),
                overlap_m2: a0.v,
                far: false,
                degenerate: degenerate.get(),
            },
            clipped,
            n,
        )
    }

    /// [`GapModel::limb_quad`] with the corners' derivatives along `K` directions: `axes[k]`
    /// `None` is the motor angle θm (every azimuth of the carrier's chart moves by −1, so
    /// ∂u/∂θm = −R_g), `Some(a)` a rotation of the propeller about the axis `a` of its own frame
    /// R3 (θh: z3; α: R_z(−θh)·y0), for which a corner p = rel·w moves by rel·(a × w) and its
    /// chart coordinates by R_g·∂atan2(p_y, p_x) and R_g·∂p_z.
    pub fn limb_quad_d<const K: usize>(
        &self,
        rel: &Rotation3<f64>,
        axes: &[Option<Vector3<f64>>; K],
        pole_rad: f64,
        limb_rad: f64,
    ) -> Option<[DVec<K>; 4]> {
        self.limb_corners_d(rel, axes, limb_rad)
            .in_chart(self.rg, pole_rad)
    }

    /// The part of [`GapModel::limb_quad_d`] that does not depend on the pole: the limb's
    /// corners seen from the carrier frame, once per limb for all the poles.
    pub fn limb_corners_d<const K: usize>(
        &self,
        rel: &Rotation3<f64>,
        axes: &[Option<Vector3<f64>>; K],
        limb_rad: f64,
    ) -> LimbCorners<K> {
        let c1 = rel * Vector3::new(limb_rad.cos(), limb_rad.sin(), 0.0);
        let az_c = c1.y.atan2(c1.x);
        let nz = self.limb_nz;
        let cz = (1.0 - nz * nz).sqrt();
        let rg = self.rg;
        let corner = |da: f64, z: f64| {
            let ang = limb_rad + da;
            let w = Vector3::new(ang.cos() * cz, ang.sin() * cz, z);
            let p = rel * w;
            let du_az = wrap_pi(p.y.atan2(p.x) - az_c);
            let r2 = p.x * p.x + p.y * p.y;
            let (mut du, mut dv) = ([0.0; K], [0.0; K]);
            for (k, axis) in axes.iter().enumerate() {
                match axis {
                    None => du[k] = -rg,
                    Some(a) => {
                        let dp = rel * a.cross(&w);
                        du[k] = rg * (p.x * dp.y - p.y * dp.x) / r2;
                        dv[k] = rg * dp.z;
                    }
                }
            }
            (
                du_az,
                du,
                Dual {
                    v: self.rg * p.z,
                    d: dv,
                },
            )
        };
        let h = self.limb_half_span;
        LimbCorners {
            az_c,
            corners: [
                corner(-h, -nz),
                corner(h, -nz),
                corner(h, nz),
                corner(-h, nz),
            ],
        }
    }
}

/// A limb's tip corners seen from the carrier frame ([`GapModel::limb_corners_d`]): the
/// azimuth of its centre, and per corner its azimuth from the centre, ∂u along the `K`
/// directions, and v with its derivatives.
#[derive(Debug, Clone, Copy)]
pub struct LimbCorners<const K: usize> {
    az_c: f64,
    corners: [(f64, [f64; K], Dual<K>); 4],
}

impl<const K: usize> LimbCorners<K> {
    /// The corners in the chart of the pole at azimuth `pole_rad` (R1), as
    /// [`GapModel::limb_quad_d`]; `None` when the limb is centred opposite the pole.
    pub fn in_chart(&self, rg: f64, pole_rad: f64) -> Option<[DVec<K>; 4]> {
        let d = wrap_pi(self.az_c - pole_rad);
        if d.abs() > std::f64::consts::PI - 1e-9 {
            return None;
        }
        Some(self.corners.map(|(w, du, v)| {
            DVec::new(
                Dual {
                    v: rg * (d + w),
                    d: du,
                },
                v,
            )
        }))
    }
}

/// [`TubePermeance`] with the permeance's derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TubeDual<const K: usize> {
    /// Permeance [Wb/A] and its derivatives.
    pub permeance: Dual<K>,
    /// Overlap area A₀ [m²].
    pub overlap_m2: f64,
    /// As [`TubePermeance::far`].
    pub far: bool,
    /// Two fringe breakpoints coincide while moving differently (a symmetric pose, e.g. an
    /// edge parallel to a side of the other face): the derivatives are then not reliable and the
    /// caller differentiates the permeance by central differences instead.
    pub degenerate: bool,
}

fn t_plain<const K: usize>(t: &TubeDual<K>) -> TubePermeance {
    TubePermeance {
        permeance: t.permeance.v,
        overlap_m2: t.overlap_m2,
        far: t.far,
    }
}

#[cfg(test)]
mod tests {
    //! Chart geometry: exact overlap for aligned rectangles; a straight edge inside the other face
    //! gives Roters' quarter hollow cylinder; fringing gives stiffness where the overlap is flat.
    use super::*;
    use rmct_core::design::Design;

    fn model() -> GapModel {
        let d = Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml")).unwrap();
        GapModel::new(&Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap())
    }

    fn rel(tm: f64, th: f64, al: f64) -> Rotation3<f64> {
        rmct_core::frames::motor_rotation(tm).inverse()
            * rmct_core::frames::propeller_rotation(th, al)
    }

    #[test]
    fn aligned_overlap_is_the_limb_tip_area() {
        let m = model();
        let mut buf = Vec::new();
        let t = m.permeance(&rel(0.0, 0.0, 0.0), 0.0, 0.0, &mut buf);
        // the limb tip (narrower and lower than the pole face) in the equal-area chart:
        // R_g·β_l × 2·R_g·n_z
        let expect = m.rg * 2.0 * m.limb_half_span * 2.0 * m.rg * m.limb_nz;
        assert!(
            (t.overlap_m2 - expect).abs() < 1e-12 * expect,
            "{} {expect}",
            t.overlap_m2
        );
    }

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
            Vector2::new(-5.0, -5.0),
            Vector2::new(0.3, -5.0),
            Vector2::new(0.2, 3.0),
        ];
        let sq = [
            Vector2::new(-0.2, -0.4),
            Vector2::new(0.5, -0.4),
            Vector2::new(0.5, 0.3),
            Vector2::new(-0.2, 0.3),
        ];
        let exact = contour_fringe(&sq, &tri, [s; 4], g);
        let n = 100_000;
        let mut q = 0.0;
        for i in 0..n {
            let si = (i as f64 + 0.5) * s / n as f64;
            let o = [
                sq[0] + Vector2::new(-si, -si),
                sq[1] + Vector2::new(si, -si),
                sq[2] + Vector2::new(si, si),
                sq[3] + Vector2::new(-si, si),
            ];
            let li: f64 = (0..4)
                .map(|k| inside_length_f(o[k], o[(k + 1) % 4], &tri))
                .sum();
            q += li * (1.0 - si / s) / (g + pi * si / 2.0) * s / n as f64;
        }
        assert!((exact - q).abs() < 1e-6 * q, "{exact} vs {q}");
    }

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
                DVec::c(Vector2::new(next(), next())),
                DVec::c(Vector2::new(next(), next())),
            );
            let f = Cell::new(false);
            let g = inside_length(p0, p1, &r, &f).v;
            let h = inside_length_rect(p0, p1, a, b, &f).v;
            assert!((g - h).abs() < 1e-12, "{g} vs {h}");
        }
    }

    #[test]
    fn fringing_changes_permeance_where_overlap_is_flat() {
        let m = model();
        let mut buf = Vec::new();
        let t0 = m.permeance(&rel(0.0, 0.0, 0.0), 0.0, 0.0, &mut buf);
        let mut prev = t0.permeance;
        for deg in [1.0f64, 2.0, 3.0, 4.0, 5.0] {
            let t1 = m.permeance(&rel(deg.to_radians(), 0.0, 0.0), 0.0, 0.0, &mut buf);
            assert!((t1.overlap_m2 - t0.overlap_m2).abs() < 1e-12 * t0.overlap_m2);
            assert!(t1.permeance < prev, "{deg}: {} !< {prev}", t1.permeance);
            prev = t1.permeance;
        }
    }
}
