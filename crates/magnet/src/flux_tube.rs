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

use crate::clip::{area, clip_to_rect, rect};
use crate::dual::{DVec, Dual, Point2};
use crate::fringe::contour_fringe_d;
use crate::geometry::Geometry;
use crate::material::MU0;
use nalgebra::{Rotation3, Vector3};
use rmct_core::units::wrap_pi;
use std::cell::Cell;

/// Strips of each magnet's inner face, a global constant of the model (docs/models.md): one per
/// half-magnet, the lowest order. Not converged in it: 4 or 8 strips change the FEM geometry's
/// α = 0 stiffness by −30 to −36 %.
pub const MAGNET_STRIPS: usize = 2;
/// Reach of the pole face's side-edge fringes over a limb tip, in half magnet thicknesses (a
/// reach of t/2: beyond it the neighbouring face is nearer).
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
    ) -> Option<[Point2; 4]> {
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
            Point2::new(self.rg * u, self.rg * p.z)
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
        buf: &mut Vec<Point2>,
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
        buf: &mut Vec<Point2>,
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
        q: &[Point2; 4],
        buf: &mut Vec<Point2>,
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
