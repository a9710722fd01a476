//! Air-gap flux tubes between one pole face and one limb tip, from their 3-D shapes.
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
//! Permeance (Roters' flux tubes, REFERENCE §2): straight tubes over the overlap, μ0·A₀/g, plus
//! fringe tubes whose length grows with the edge-to-edge distance s, a straight part g and a
//! quarter circle: dG = μ0·dA/(g + π·s/2), integrated over
//! - limb-tip points at distance s outside the pole face (to the pole's flank, s ≤ t_m/2), and
//! - pole-face points at distance s outside the limb tip (to the limb's flank, s ≤ R_s − r_c),
//!
//! with distances in the L∞ sense (faces dilated by squares). Writing A(s) for the area within s,
//! G_f = ∫₀^s_max A′(s)/(g + πs/2) ds = A(s_max)/y_max − A₀/g + ∫ A dz with y = g + πs/2,
//! z = 1/y, the last integral by 4-point Gauss–Legendre in z. The fringes make the stiffness
//! near alignment even when the overlap does not change (pole face wider than limb tip).
//! Overlap areas are computed with parry3d's convex-polygon intersection.

use crate::geometry::Geometry;
use crate::material::MU0;
use nalgebra::{Rotation3, Vector3};
use parry3d_f64::math::Vector2;
use parry3d_f64::transformation::convex_polygons_intersection_points;
use rmct_core::units::wrap_pi;

/// 4-point Gauss–Legendre on [−1, 1].
const GAUSS4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
];

/// Permeance of one pole–limb air-gap element and its derivative with respect to θm.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TubePermeance {
    /// Permeance [Wb/A].
    pub permeance: f64,
    /// ∂G/∂θm [Wb/A/rad], exact for the chart geometry (moving the pole rectangle along u:
    /// dA/du = chord at its right edge − chord at its left edge).
    pub d_dtheta_m: f64,
    /// Overlap area A₀ of the faces [m²].
    pub overlap_m2: f64,
}

/// The air-gap model of one geometry.
#[derive(Debug, Clone)]
pub struct GapModel {
    rg: f64,
    gap: f64,
    a: f64,
    b: f64,
    limb_half_span: f64,
    limb_nz: f64,
    s_max_limb: f64,
    s_max_pole: f64,
}

fn area(poly: &[Vector2]) -> f64 {
    let n = poly.len();
    if n < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        s += p.x * q.y - q.x * p.y;
    }
    0.5 * s.abs()
}

/// Length of the part of the vertical line u = c, lo ≤ v ≤ hi, inside the convex polygon.
fn chord(poly: &[Vector2], c: f64, lo: f64, hi: f64) -> f64 {
    let (mut vmin, mut vmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let n = poly.len();
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        if (p.x - c) * (q.x - c) <= 0.0 && p.x != q.x {
            let v = p.y + (c - p.x) / (q.x - p.x) * (q.y - p.y);
            vmin = vmin.min(v);
            vmax = vmax.max(v);
        }
    }
    (vmax.min(hi) - vmin.max(lo)).max(0.0)
}

fn rect(a: f64, b: f64) -> [Vector2; 4] {
    [
        Vector2::new(-a, -b),
        Vector2::new(a, -b),
        Vector2::new(a, b),
        Vector2::new(-a, b),
    ]
}

/// The convex quadrilateral `q` (counter-clockwise) with every edge moved outwards by `s`.
fn offset_quad(q: &[Vector2; 4], s: f64) -> [Vector2; 4] {
    let mut normal = [Vector2::ZERO; 4];
    let mut c = [0.0; 4];
    for k in 0..4 {
        let e = q[(k + 1) % 4] - q[k];
        let n = Vector2::new(e.y, -e.x) / e.length();
        normal[k] = n;
        c[k] = n.dot(q[k]) + s;
    }
    let mut out = [Vector2::ZERO; 4];
    for k in 0..4 {
        let (n0, n1) = (normal[(k + 3) % 4], normal[k]);
        let (c0, c1) = (c[(k + 3) % 4], c[k]);
        let det = n0.x * n1.y - n0.y * n1.x;
        out[k] = Vector2::new((c0 * n1.y - c1 * n0.y) / det, (n0.x * c1 - n1.x * c0) / det);
    }
    out
}

impl GapModel {
    /// The model of a geometry.
    pub fn new(geo: &Geometry) -> Self {
        let rg = geo.gap_mid_radius_m();
        Self {
            rg,
            gap: geo.air_gap_m,
            a: 0.5 * rg * geo.pole_face_span_rad,
            b: rg * (0.5 * geo.pole_height_m / geo.pole_face_radius_m).min(1.0),
            limb_half_span: 0.5 * geo.limb_span_rad,
            limb_nz: (0.5 * geo.limb_height_m / geo.sphere_radius_m).min(1.0),
            s_max_limb: 0.5 * geo.magnet_thickness_m,
            s_max_pole: geo.limb_flank_m(),
        }
    }

    /// The limb tip's corners in the chart of the pole at azimuth `pole_rad` (R1), for the limb
    /// at azimuth `limb_rad` (R3) and the relative rotation `rel` = R1ᵀ·R3; `None` when the limb
    /// is on the far side of the sphere.
    pub fn limb_quad(
        &self,
        rel: &Rotation3<f64>,
        pole_rad: f64,
        limb_rad: f64,
    ) -> Option<[Vector2; 4]> {
        let c1 = rel * Vector3::new(limb_rad.cos(), limb_rad.sin(), 0.0);
        let az_c = c1.y.atan2(c1.x);
        let d = wrap_pi(az_c - pole_rad);
        if d.abs() > 0.5 * std::f64::consts::PI + self.limb_half_span {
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

    /// Permeance of the pole–limb element (module doc) and ∂G/∂θm.
    pub fn permeance(
        &self,
        rel: &Rotation3<f64>,
        pole_rad: f64,
        limb_rad: f64,
        buf: &mut Vec<Vector2>,
    ) -> TubePermeance {
        let Some(q) = self.limb_quad(rel, pole_rad, limb_rad) else {
            return TubePermeance::default();
        };
        self.quad_permeance(&q, buf)
    }

    /// Permeance of the element for a limb quad already in the pole chart.
    pub fn quad_permeance(&self, q: &[Vector2; 4], buf: &mut Vec<Vector2>) -> TubePermeance {
        let (a, b, g, rg) = (self.a, self.b, self.gap, self.rg);
        let reach = self.s_max_limb.max(self.s_max_pole);
        let (mut umin, mut umax, mut vmin, mut vmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in q {
            umin = umin.min(p.x);
            umax = umax.max(p.x);
            vmin = vmin.min(p.y);
            vmax = vmax.max(p.y);
        }
        if umin > a + reach || umax < -a - reach || vmin > b + reach || vmax < -b - reach {
            return TubePermeance::default();
        }
        let mut clip = |p: &[Vector2], q: &[Vector2]| {
            buf.clear();
            convex_polygons_intersection_points(p, q, buf);
            area(buf)
        };
        // overlap
        let p0 = rect(a, b);
        let a0 = clip(&p0, q);
        let da0 = rg * (chord(q, a, -b, b) - chord(q, -a, -b, b));
        let mut g_total = a0 / g;
        let mut dg_total = da0 / g;
        // family 1: limb points outside the pole face, A1(s) = |dilate(P, s) ∩ Q|
        // family 2: pole points outside the limb tip, A2(s) = |P ∩ dilate(Q, s)|
        for family in 0..2 {
            let s_max = if family == 0 {
                self.s_max_limb
            } else {
                self.s_max_pole
            };
            if s_max <= 0.0 {
                continue;
            }
            let mut area_at = |s: f64| -> (f64, f64) {
                if family == 0 {
                    let p = rect(a + s, b + s);
                    let ar = clip(&p, q);
                    let d = rg * (chord(q, a + s, -b - s, b + s) - chord(q, -a - s, -b - s, b + s));
                    (ar, d)
                } else {
                    let qs = offset_quad(q, s);
                    let ar = clip(&p0, &qs);
                    let d = rg * (chord(&qs, a, -b, b) - chord(&qs, -a, -b, b));
                    (ar, d)
                }
            };
            let y_max = g + 0.5 * std::f64::consts::PI * s_max;
            let (a_max, da_max) = area_at(s_max);
            let mut f = a_max / y_max - a0 / g;
            let mut df = da_max / y_max - da0 / g;
            let (z_lo, z_hi) = (1.0 / y_max, 1.0 / g);
            let (zc, zh) = (0.5 * (z_lo + z_hi), 0.5 * (z_hi - z_lo));
            for &(x, w) in &GAUSS4 {
                let z = zc + zh * x;
                let s = (1.0 / z - g) * 2.0 / std::f64::consts::PI;
                let (ar, d) = area_at(s);
                f += zh * w * ar;
                df += zh * w * d;
            }
            g_total += f;
            dg_total += df;
        }
        TubePermeance {
            permeance: MU0 * g_total,
            d_dtheta_m: MU0 * dg_total,
            overlap_m2: a0,
        }
    }
}

#[cfg(test)]
mod tests {
    //! Chart geometry: exact overlap for aligned rectangles, fringing gives stiffness where the
    //! overlap is flat, ∂G/∂θm equals the finite difference of G.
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
        assert!(t.d_dtheta_m.abs() < 1e-15, "symmetric: {}", t.d_dtheta_m);
    }

    #[test]
    fn fringing_changes_permeance_where_overlap_is_flat() {
        let m = model();
        let mut buf = Vec::new();
        let d = 5f64.to_radians();
        let t0 = m.permeance(&rel(0.0, 0.0, 0.0), 0.0, 0.0, &mut buf);
        let t1 = m.permeance(&rel(d, 0.0, 0.0), 0.0, 0.0, &mut buf);
        assert!((t1.overlap_m2 - t0.overlap_m2).abs() < 1e-12 * t0.overlap_m2);
        assert!(t1.permeance < t0.permeance * (1.0 - 1e-4));
        assert!(t1.d_dtheta_m < 0.0);
    }

    #[test]
    fn analytic_derivative_matches_finite_difference() {
        let m = model();
        let mut buf = Vec::new();
        for &(tm, th, al) in &[
            (0.1, 0.0, 0.0),
            (0.3, 0.2, 0.4),
            (-0.5, 1.0, 0.5),
            (0.7, 0.3, 0.2),
        ] {
            let h = 1e-6;
            for (pole, limb) in [
                (0.0, 0.0),
                (std::f64::consts::FRAC_PI_2, 0.0),
                (0.0, -std::f64::consts::FRAC_PI_2),
            ] {
                let t = m.permeance(&rel(tm, th, al), pole, limb, &mut buf);
                let gp = m
                    .permeance(&rel(tm + h, th, al), pole, limb, &mut buf)
                    .permeance;
                let gm = m
                    .permeance(&rel(tm - h, th, al), pole, limb, &mut buf)
                    .permeance;
                let fd = (gp - gm) / (2.0 * h);
                assert!(
                    (fd - t.d_dtheta_m).abs() <= 1e-6 * t.permeance.max(1e-12),
                    "{tm} {th} {al} {pole} {limb}: fd {fd} vs {}",
                    t.d_dtheta_m
                );
            }
        }
    }
}
