//! The coupling's bodies at a pose and their material fractions in the grid's cells.
//!
//! Bodies (docs/models.md, "Mesh reluctance network"; the FEM geometry of tests/data/fem):
//! - rotor (frame R3 = Rot(y0, α)·Rot(z, θh)): the core sphere r ≤ r_c and N limbs, limb j the
//!   sector of span β_l centred at azimuth j·2π/N, |z3| ≤ h_l/2, r ≤ R_s;
//! - carrier (frame R1 = Rot(z, θm)): magnet k, a block centred at azimuth (k + ½)·2π/N, |t| ≤
//!   t_m/2 tangentially, R_i ≤ x ≤ R_i + l_m radially (flat inner face at the bore radius R_i),
//!   |z| ≤ h_m/2, magnetised along −t for even k and +t for odd k (pole k is a north pole for
//!   even k, as in [`crate::network::Nodes::magnet_north`]); pole pieces, the annulus between
//!   the spherical bore r ≥ R_i and the cylinder ρ ≤ R_i + l_p, |z| ≤ h_p/2, cut by N
//!   parallel-sided slots |t| ≤ t_m/2 (the magnets' slots; what the magnet does not fill is air).
//!
//! Fractions: each cell is cut by `samples × samples` lines of constant (r, θ) at the midpoints
//! of its sub-cells, and each line exactly along φ: every plane a body is bounded by meets a line
//! of latitude where A·cos φ + B·sin φ + C = 0, which gives all the breakpoints in closed form;
//! between two breakpoints the material is that of the midpoint. So the fractions are exact along
//! φ, the direction of the motion at α = 0 (θm, θh), and continuous in every angle (a breakpoint
//! moves continuously with the bodies); along r and θ they are sampled by the lines.

use super::grid::Grid;
use crate::geometry::Geometry;
use nalgebra::{Rotation3, Vector3};
use std::f64::consts::PI;

/// Material at a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Material {
    /// Air.
    Air,
    /// Steel of the rotor or of a pole piece.
    Steel,
    /// Magnet k.
    Magnet(usize),
}

/// The bodies at one pose, world frame.
#[derive(Debug, Clone)]
pub struct Bodies {
    rc: f64,
    rs: f64,
    ri: f64,
    rho_o: f64,
    half_hl: f64,
    half_hp: f64,
    half_hm: f64,
    half_t: f64,
    lm: f64,
    /// Rotor axis z3 in R0.
    z3: Vector3<f64>,
    /// Inward normals of the two side planes of each limb (inside: n·p ≥ 0), R0.
    limb_sides: Vec<[Vector3<f64>; 2]>,
    /// Per magnet: radial unit e_r and tangential unit e_t of its slot, R0.
    slots: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Magnetisation sign per magnet (along e_t).
    pub sign: Vec<f64>,
}

impl Bodies {
    /// Bodies of geometry `g` at carrier angle θm and rotor orientation `r3` (R3 in R0).
    pub fn new(g: &Geometry, theta_m_rad: f64, r3: &Rotation3<f64>) -> Self {
        let n = g.pole_count;
        let p = g.pitch_rad;
        let hb = 0.5 * g.limb_span_rad;
        let limb_sides = (0..n)
            .map(|j| {
                let c = j as f64 * p;
                let (a0, a1) = (c - hb, c + hb);
                [
                    r3 * Vector3::new(-a0.sin(), a0.cos(), 0.0),
                    r3 * Vector3::new(a1.sin(), -a1.cos(), 0.0),
                ]
            })
            .collect();
        let slots = (0..n)
            .map(|k| {
                let c = theta_m_rad + (k as f64 + 0.5) * p;
                (
                    Vector3::new(c.cos(), c.sin(), 0.0),
                    Vector3::new(-c.sin(), c.cos(), 0.0),
                )
            })
            .collect();
        Self {
            rc: g.core_radius_m,
            rs: g.sphere_radius_m,
            ri: g.pole_face_radius_m,
            rho_o: g.pole_face_radius_m + g.pole_radial_length_m,
            half_hl: 0.5 * g.limb_height_m,
            half_hp: 0.5 * g.pole_height_m,
            half_hm: 0.5 * g.magnet_height_m,
            half_t: 0.5 * g.magnet_thickness_m,
            lm: g.magnet_radial_length_m,
            z3: r3 * Vector3::z(),
            limb_sides,
            slots,
            sign: (0..n)
                .map(|k| if k % 2 == 0 { -1.0 } else { 1.0 })
                .collect(),
        }
    }

    /// Material at point `p` (R0).
    pub fn material(&self, p: &Vector3<f64>) -> Material {
        let r = p.norm();
        if r <= self.rc {
            return Material::Steel;
        }
        if r <= self.rs {
            if self.z3.dot(p).abs() <= self.half_hl
                && self
                    .limb_sides
                    .iter()
                    .any(|[a, b]| a.dot(p) >= 0.0 && b.dot(p) >= 0.0)
            {
                return Material::Steel;
            }
            return Material::Air;
        }
        for (k, (er, et)) in self.slots.iter().enumerate() {
            let x = er.dot(p);
            if x > 0.0 && et.dot(p).abs() <= self.half_t {
                if x >= self.ri && x <= self.ri + self.lm && p.z.abs() <= self.half_hm {
                    return Material::Magnet(k);
                }
                return Material::Air;
            }
        }
        let rho = p.x.hypot(p.y);
        if r >= self.ri && rho <= self.rho_o && p.z.abs() <= self.half_hp {
            Material::Steel
        } else {
            Material::Air
        }
    }

    /// Whether the whole line of latitude (ρ, z) is air: outside the core, beyond the limbs'
    /// height from the rotor's equator at every azimuth (|z3·p| ≥ |z3_z·z| − ρ·|z3_xy|), or
    /// beyond the carrier's height (conservative bounds: `false` when unsure).
    fn line_is_air(&self, rho: f64, z: f64) -> bool {
        let r2 = rho * rho + z * z;
        if r2 <= self.rc * self.rc {
            false
        } else if r2 <= self.rs * self.rs {
            (self.z3.z * z).abs() - rho * self.z3.x.hypot(self.z3.y) > self.half_hl * (1.0 + 1e-9)
        } else {
            z.abs() > self.half_hp.max(self.half_hm) * (1.0 + 1e-9)
        }
    }

    /// Azimuths in [0, 2π) where the line of latitude (ρ, z) crosses a plane bounding a body.
    fn breakpoints(&self, rho: f64, z: f64, out: &mut Vec<f64>) {
        // w·p + c = 0 with p = (ρ cos φ, ρ sin φ, z)
        let mut plane = |w: &Vector3<f64>, c: f64| {
            let (a, b, cc) = (w.x * rho, w.y * rho, w.z * z + c);
            let rr = a.hypot(b);
            if rr <= 1e-300 || cc.abs() > rr {
                return;
            }
            let phi0 = b.atan2(a);
            let d = (-cc / rr).acos();
            for x in [phi0 + d, phi0 - d] {
                out.push(x.rem_euclid(2.0 * PI));
            }
        };
        let r2 = rho * rho + z * z;
        if r2 > self.rc * self.rc && r2 <= self.rs * self.rs {
            plane(&self.z3, -self.half_hl);
            plane(&self.z3, self.half_hl);
            for [a, b] in &self.limb_sides {
                plane(a, 0.0);
                plane(b, 0.0);
            }
        } else if r2 > self.rs * self.rs {
            for (er, et) in &self.slots {
                plane(et, -self.half_t);
                plane(et, self.half_t);
                plane(er, -self.ri);
                plane(er, -(self.ri + self.lm));
                if rho <= self.half_t {
                    // the slot's half-plane er·p > 0 (matters only this close to the axis)
                    plane(er, 0.0);
                }
            }
        }
    }
}

/// Material fractions of every cell at one pose.
#[derive(Debug, Clone)]
pub struct Fractions {
    /// Steel fraction per cell.
    pub steel: Vec<f64>,
    /// Magnet fraction per cell.
    pub magnet: Vec<f64>,
    /// Mean remanence direction × fraction in the cell, R0 (B_r·Σ_k f_k·m̂_k / B_r).
    pub magnetisation: Vec<Vector3<f64>>,
}

/// Whether radial layer [r0, r1] needs sampling (else it is all steel or all air).
fn layer_kind(g: &Geometry, r_max: f64, r0: f64, r1: f64) -> Option<Material> {
    if r1 <= g.core_radius_m + 1e-15 {
        Some(Material::Steel)
    } else if (r0 >= g.sphere_radius_m - 1e-15 && r1 <= g.pole_face_radius_m + 1e-15) || r0 >= r_max
    {
        Some(Material::Air)
    } else {
        None
    }
}

/// Fractions of every cell of `grid` for the bodies `b`.
pub fn fractions(grid: &Grid, g: &Geometry, b: &Bodies, samples: usize) -> Fractions {
    let n = grid.cells();
    let mut fr = Fractions {
        steel: vec![0.0; n],
        magnet: vec![0.0; n],
        magnetisation: vec![Vector3::zeros(); n],
    };
    let r_max = super::grid::carrier_max_radius(g);
    let np = grid.n_phi;
    let dphi = grid.dphi();
    let k = samples.max(1);
    let mut bp = Vec::with_capacity(256);
    for ir in 0..grid.n_r() {
        let (r0, r1) = (grid.r[ir], grid.r[ir + 1]);
        match layer_kind(g, r_max, r0, r1) {
            Some(Material::Steel) => {
                for it in 0..grid.n_theta() {
                    for ip in 0..np {
                        fr.steel[grid.index(ir, it, ip)] = 1.0;
                    }
                }
                continue;
            }
            Some(_) => continue,
            None => {}
        }
        for it in 0..grid.n_theta() {
            let (t0, t1) = (grid.theta[it], grid.theta[it + 1]);
            // line weights ∝ r²·sin θ (volume element)
            let mut lines = Vec::with_capacity(k * k);
            let mut wsum = 0.0;
            for a in 0..k {
                let r = r0 + (r1 - r0) * (a as f64 + 0.5) / k as f64;
                for c in 0..k {
                    let th = t0 + (t1 - t0) * (c as f64 + 0.5) / k as f64;
                    let w = r * r * th.sin();
                    wsum += w;
                    lines.push((r, th, w));
                }
            }
            for (r, th, w) in lines {
                let w = w / wsum;
                let (rho, z) = (r * th.sin(), r * th.cos());
                if b.line_is_air(rho, z) {
                    continue;
                }
                bp.clear();
                b.breakpoints(rho, z, &mut bp);
                bp.push(0.0);
                bp.push(2.0 * PI);
                bp.sort_by(|x, y| x.total_cmp(y));
                // the material is constant between two breakpoints: one test per interval,
                // its length shared out over the cells it spans (the cells' faces are not
                // material boundaries)
                for s in bp.windows(2) {
                    let (pa, pb) = (s[0], s[1]);
                    if pb - pa <= 1e-15 {
                        continue;
                    }
                    let mid = 0.5 * (pa + pb);
                    let p = Vector3::new(rho * mid.cos(), rho * mid.sin(), z);
                    let m = b.material(&p);
                    if m == Material::Air {
                        continue;
                    }
                    let first = ((pa / dphi) as usize).min(np - 1);
                    let last = ((pb / dphi) as usize).min(np - 1);
                    for ip in first..=last {
                        let lo = pa.max(ip as f64 * dphi);
                        let hi = pb.min((ip + 1) as f64 * dphi);
                        if hi - lo <= 1e-15 {
                            continue;
                        }
                        let idx = grid.index(ir, it, ip);
                        let f = w * (hi - lo) / dphi;
                        match m {
                            Material::Steel => {
                                fr.steel[idx] += f;
                            }
                            Material::Magnet(km) => {
                                fr.magnet[idx] += f;
                                fr.magnetisation[idx] += b.slots[km].1 * (b.sign[km] * f);
                            }
                            Material::Air => {}
                        }
                    }
                }
            }
        }
    }
    for x in fr.steel.iter_mut().chain(fr.magnet.iter_mut()) {
        *x = x.clamp(0.0, 1.0);
    }
    fr
}
