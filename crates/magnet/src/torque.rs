//! The reluctance network of one coupling evaluated at (θm, θh, α): fluxes, co-energy, torques.
//!
//! Torque from co-energy. With the magnets as fixed sources the co-energy is
//! W′ = Σ_air ½·G·u² + Σ_magnets ½·G_m·(F_c − Δψ)² + Σ_steel V·w′(B), u the MMF across a branch,
//! F_c = Φ_r/G_m. Its derivative with respect to a body's angle at fixed sources involves only
//! the elements whose permeance depends on that angle (the node potentials are stationary,
//! Tellegen), the air gaps: T_m = ∂W′/∂θm = ½·Σ u²·∂G/∂θm and T_h = ∂W′/∂θh = ½·Σ u²·∂G/∂θh,
//! valid with saturating steel too. ∂G/∂θm, ∂G/∂θh and ∂G/∂α are exact derivatives
//! (forward-mode differentiation, [`crate::dual::Dual`]) of the geometric permeance of
//! [`crate::flux_tube`], one evaluation per element instead of five; at the measure-zero poses
//! where a branch of the construction is decided on a tie (a corner on a side, two fringe
//! breakpoints coinciding: symmetric poses, which grid nodes hit) the exact derivative is
//! one-sided, and those elements use central differences (step 10⁻⁶ rad) as before. These are
//! derivatives of the flux-tube geometry, not of the
//! network (at α = 0, ∂G/∂θh = −∂G/∂θm exactly, since G then depends on θm − θh only). Tests check the torques against the central difference of W′ itself.
//!
//! Sign convention (rmct-core): δ = θm − θh; the aligned position δ = 0 maximises the gap
//! permeances, so for δ > 0 ∂G/∂θm < 0 and the motor torque is negative, the propeller's
//! positive. The energy of [`rmct_core::CouplingLaw::energy_j`] is U = −W′.

use crate::dual::DVec;
use crate::dual::Point2;
use crate::error::Error;
use crate::flux_tube::GapModel;
use crate::geometry::Geometry;
use crate::material::MU0;
use crate::network::{BranchKind, FixedNetwork, Nodes};
use crate::solve::{solve_network, SolveOptions};
use nalgebra::{Rotation3, Vector3};
use rmct_core::design::{Design, MagneticsDesign};
use rmct_core::frames::{motor_rotation, propeller_rotation};
use rmct_core::units::wrap_pi;
use rmct_core::{AngleState, CouplingTorques};

/// Flux and flux density of one branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchFlux {
    /// Which branch.
    pub kind: BranchKind,
    /// Flux from its first to its second node [Wb] (magnets: through the magnet, S → N inside).
    pub flux_wb: f64,
    /// Flux density [T] (air gaps: μ0·u/g; others: flux over the element's section).
    pub flux_density_t: f64,
}

/// One air-gap element of the solved network ([`ReluctanceNetwork::gap_contributions`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapContribution {
    /// Pole k of the pitch the stator face belongs to.
    pub pole: usize,
    /// Limb j.
    pub limb: usize,
    /// Stator face of the pitch: 0 the pole face, 1.. the strips of magnet k's inner face.
    pub face: usize,
    /// Azimuth of that face's centre from pole k's centre [rad].
    pub face_offset_rad: f64,
    /// Permeance G [Wb/A].
    pub permeance: f64,
    /// Flux from the stator face to the limb tip [Wb].
    pub flux_wb: f64,
    /// Its share ½·u²·∂G/∂θh of the propeller torque [N·m].
    pub propeller_torque_nm: f64,
}

/// The solved network at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkSolution {
    /// Torques on the motor (about z1) and the propeller (about z3) [N·m].
    pub torques: CouplingTorques,
    /// Co-energy W′ [J].
    pub coenergy_j: f64,
    /// Lowest flux density in any magnet [T] (demagnetisation margin).
    pub magnet_min_b_t: f64,
    /// Highest flux density in any steel element [T] (saturation).
    pub steel_max_b_t: f64,
    /// Every branch's flux.
    pub branches: Vec<BranchFlux>,
    /// Largest flux imbalance at any node [Wb] (Kirchhoff check).
    pub max_node_flux_residual_wb: f64,
    /// Total magnet source flux Σ Φ_r [Wb], the scale of the residual.
    pub source_flux_wb: f64,
    /// Linear solves used by the saturation iteration.
    pub iterations: usize,
}

/// A reluctance network built from a geometry, evaluated by [`ReluctanceNetwork::evaluate`].
#[derive(Debug, Clone)]
pub struct ReluctanceNetwork {
    geometry: Geometry,
    gap: GapModel,
    fixed: FixedNetwork,
    /// Saturation-iteration options.
    pub options: SolveOptions,
}

/// One air-gap element at a state.
#[derive(Debug, Clone, Copy)]
struct GapElement {
    face: usize,
    pole: usize,
    limb: usize,
    g: f64,
    dg_m: f64,
    dg_h: f64,
    dg_a: f64,
}

impl GapElement {
    /// The MMF u = ψ(stator face) − ψ(limb tip) across the element [A].
    fn mmf(&self, nodes: Nodes, psi: &[f64]) -> f64 {
        let [(a, wa), (b, wb)] = nodes.stator_face(self.face, self.pole);
        wa * psi[a] + wb * psi[b] - psi[nodes.tip(self.limb)]
    }
}

/// Step of the central differences at degenerate poses [rad].
const H_THETA: f64 = 1e-6;

fn relative(tm: f64, th: f64, al: f64) -> Rotation3<f64> {
    motor_rotation(tm).inverse() * propeller_rotation(th, al)
}

/// Why the fast network cannot represent geometry `g`, if it cannot: a limb tip wider than the
/// pole face (β_l > β_p). Each limb tip is one flux tube to one pole face and the magnet strips
/// beside it (module doc); a tip wider than the face reaches over the magnets towards the
/// neighbouring poles of opposite polarity, which that topology has no path for, and the
/// network's stiffness at alignment then falls and turns negative. The design itself is valid
/// (limbs narrower than the pitch) and the mesh level represents it.
pub fn network_limit(g: &Geometry) -> Option<Error> {
    (g.limb_span_rad > g.pole_face_span_rad * (1.0 + 1e-12)).then(|| Error::OutsideNetwork {
        key: "magnetics.limb_span_deg".into(),
        reason: format!(
            "limb span {:.3} deg exceeds the pole-face span {:.3} deg (pitch 360/N minus the \
             angle the magnet thickness subtends at the pole-face radius): the limb tip reaches \
             over the magnets, which the network's flux tubes do not model",
            g.limb_span_rad.to_degrees(),
            g.pole_face_span_rad.to_degrees()
        ),
    })
}

impl ReluctanceNetwork {
    /// Network of a `[magnetics]` section (validated); [`Error::OutsideNetwork`] for a limb tip
    /// wider than the pole face ([`network_limit`]).
    pub fn new(m: &MagneticsDesign) -> Result<Self, Error> {
        let g = Geometry::from_design(m)?;
        if let Some(e) = network_limit(&g) {
            return Err(e);
        }
        Ok(Self::from_geometry(g))
    }

    /// Network of a design; [`Error::NoMagnetics`] without a `[magnetics]` section.
    pub fn from_design(d: &Design) -> Result<Self, Error> {
        Self::new(d.magnetics.as_ref().ok_or(Error::NoMagnetics)?)
    }

    /// Network of an SI geometry (not re-validated).
    pub fn from_geometry(geometry: Geometry) -> Self {
        Self {
            gap: GapModel::new(&geometry),
            fixed: FixedNetwork::new(&geometry),
            geometry,
            options: SolveOptions::default(),
        }
    }

    /// The geometry.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// Number of poles N.
    pub fn pole_count(&self) -> usize {
        self.geometry.pole_count
    }

    /// The air-gap elements at `s` with their permeance derivatives ∂G/∂θm, ∂G/∂θh, ∂G/∂α,
    /// exact (forward-mode differentiation of the geometric permeance, [`crate::dual::Dual`]); the limb quad
    /// of each pole–limb pair is computed once and shifted in u for the other faces of the pitch
    /// (a face at azimuth offset Δ sees it shifted by −R_g·Δ).
    ///
    #[cfg(test)]
    fn gap_elements(&self, s: &AngleState, out: &mut Vec<GapElement>) {
        self.gap_elements_for(s, false, out)
    }

    /// [`Self::gap_elements`]; with `propeller_only`, only ∂G/∂θh is computed (the others are left 0): one derivative
    /// direction instead of three at α ≠ 0. Its value is the same as with all three, except at a
    /// tie that only the other directions see, where it keeps the exact derivative instead of
    /// falling back to central differences (the tie does not make it one-sided).
    fn gap_elements_for(&self, s: &AngleState, propeller_only: bool, out: &mut Vec<GapElement>) {
        out.clear();
        if s.alpha_rad == 0.0 {
            self.gap_elements_k(s, &[None], out);
        } else if propeller_only {
            self.gap_elements_k(s, &[Some(Vector3::z())], out);
        } else {
            let (sh, ch) = s.theta_h_rad.sin_cos();
            // θm; θh about z3; α about y0, which is R_z(−θh)·y0 in R3
            let axes = [None, Some(Vector3::z()), Some(Vector3::new(sh, ch, 0.0))];
            self.gap_elements_k(s, &axes, out);
        }
    }

    fn gap_elements_k<const K: usize>(
        &self,
        s: &AngleState,
        axes: &[Option<Vector3<f64>>; K],
        out: &mut Vec<GapElement>,
    ) {
        let n = self.geometry.pole_count;
        let p = self.geometry.pitch_rad;
        let rg = self.geometry.gap_mid_radius_m();
        let rel = relative(s.theta_m_rad, s.theta_h_rad, s.alpha_rad);
        let limbs: Vec<_> = (0..n)
            .map(|limb| self.gap.limb_corners_d(&rel, axes, limb as f64 * p))
            .collect();
        for pole in 0..n {
            for (limb, corners) in limbs.iter().enumerate() {
                let (pa, la) = (pole as f64 * p, limb as f64 * p);
                let Some(q0) = corners.in_chart(rg, pa) else {
                    continue;
                };
                // azimuth of the limb centre in the pole's chart
                let dc = 0.25 * q0.iter().map(|v| v.x.v).sum::<f64>() / rg;
                for (face, f) in self.gap.faces.iter().enumerate() {
                    // into the face's chart, wrapped to (−π, π] about its centre
                    let df = wrap_pi(dc - f.offset_rad);
                    if df.abs() > std::f64::consts::PI - 1e-9 {
                        continue; // centred opposite the face: far (see GapModel::limb_quad)
                    }
                    let d0 = rg * (df - dc);
                    let qc = q0.map(|v| DVec {
                        x: v.x + d0,
                        y: v.y,
                    });
                    let (t, _, _) = self.gap.quad_permeance_d(f, &qc);
                    if t.far {
                        continue;
                    }
                    let g = t.permeance;
                    let (dg_m, dg_h, dg_a) = if t.degenerate {
                        // a symmetric pose where the exact derivative is one-sided: central
                        // differences (step 10⁻⁶ rad), as the earlier all-finite-difference network did everywhere
                        let buf = std::cell::RefCell::new(Vec::with_capacity(8));
                        let perm = |q: &[Point2; 4], du: f64| {
                            let q = q.map(|v| Point2::new(v.x + du, v.y));
                            self.gap
                                .quad_permeance(f, &q, &mut buf.borrow_mut())
                                .permeance
                        };
                        let (tm, th, al) = (s.theta_m_rad, s.theta_h_rad, s.alpha_rad);
                        let at = |dth: f64, dal: f64| {
                            self.gap
                                .limb_quad(&relative(tm, th + dth, al + dal), pa, la)
                                .map_or(0.0, |q| perm(&q, d0))
                        };
                        let dg_h = || (at(H_THETA, 0.0) - at(-H_THETA, 0.0)) / (2.0 * H_THETA);
                        if K == 1 && axes[0].is_some() {
                            (0.0, dg_h(), 0.0)
                        } else {
                            let qv = qc.map(|v| v.value());
                            let dg_m = (perm(&qv, -rg * H_THETA) - perm(&qv, rg * H_THETA))
                                / (2.0 * H_THETA);
                            if K == 3 {
                                let dg_a = (at(0.0, H_THETA) - at(0.0, -H_THETA)) / (2.0 * H_THETA);
                                (dg_m, dg_h(), dg_a)
                            } else {
                                (dg_m, -dg_m, 0.0)
                            }
                        }
                    } else if K == 3 {
                        (g.d[0], g.d[1], g.d[2])
                    } else if axes[0].is_some() {
                        // propeller only (θh about z3)
                        (0.0, g.d[0], 0.0)
                    } else {
                        // at α = 0 the permeance depends on θm − θh only (∂G/∂θh = −∂G/∂θm) and
                        // is even in α (mirror z → −z of faces symmetric in z): ∂G/∂α = 0
                        (g.d[0], -g.d[0], 0.0)
                    };
                    if g.v > 0.0 || dg_m != 0.0 || dg_h != 0.0 || dg_a != 0.0 {
                        out.push(GapElement {
                            face,
                            pole,
                            limb,
                            g: g.v,
                            dg_m,
                            dg_h,
                            dg_a,
                        });
                    }
                }
            }
        }
    }

    /// The propeller torque T_h = ½·Σ u²·∂G/∂θh alone [N·m] (module doc): the same network
    /// solve as [`Self::evaluate`], but only ∂G/∂θh of the gap elements and no fluxes, for the
    /// callers that need nothing else (static metrics). Equal to `evaluate`'s
    /// `torques.propeller_nm` bit for bit, except at a tie pose seen only by ∂/∂θm or ∂/∂α,
    /// where this keeps the exact derivative (`tests::propeller_only_matches_evaluate`).
    pub fn propeller_torque_nm(&self, s: &AngleState) -> Result<f64, Error> {
        let (gaps, _, sol) = self.solve_at(s, true)?;
        let (nodes, psi) = (self.fixed.nodes, &sol.psi);
        let mut th = 0.0;
        for e in &gaps {
            let u = e.mmf(nodes, psi);
            th += 0.5 * u * u * e.dg_h;
        }
        if th.is_finite() {
            Ok(th)
        } else {
            Err(Error::NonFinite { what: "torque" })
        }
    }

    /// Every air-gap element at `s`, with its flux and its share of the propeller torque
    /// ½·u²·∂G/∂θh (their sum is [`Self::propeller_torque_nm`]): the branches to set beside the
    /// mesh level's field on the gap ([`crate::MeshModel::gap_field`]).
    pub fn gap_contributions(&self, s: &AngleState) -> Result<Vec<GapContribution>, Error> {
        let (gaps, _, sol) = self.solve_at(s, true)?;
        let (nodes, psi) = (self.fixed.nodes, &sol.psi);
        Ok(gaps
            .iter()
            .map(|e| {
                let u = e.mmf(nodes, psi);
                GapContribution {
                    pole: e.pole,
                    limb: e.limb,
                    face: e.face,
                    face_offset_rad: self.gap.faces[e.face].offset_rad,
                    permeance: e.g,
                    flux_wb: e.g * u,
                    propeller_torque_nm: 0.5 * u * u * e.dg_h,
                }
            })
            .collect())
    }

    /// The gap elements at `s` (see [`Self::gap_elements`] for `propeller_only`), the number of
    /// linear branches, and the solved network.
    fn solve_at(
        &self,
        s: &AngleState,
        propeller_only: bool,
    ) -> Result<(Vec<GapElement>, usize, crate::solve::Solved), Error> {
        if !(s.theta_m_rad.is_finite() && s.theta_h_rad.is_finite() && s.alpha_rad.is_finite()) {
            return Err(Error::NonFinite {
                what: "angle state",
            });
        }
        let fixed = &self.fixed;
        let nodes = fixed.nodes;
        let mut gaps = Vec::with_capacity(4 * nodes.n * self.gap.faces.len());
        self.gap_elements_for(s, propeller_only, &mut gaps);
        let mut linear: Vec<(usize, usize, f64)> =
            Vec::with_capacity(fixed.linear.len() + gaps.len() + nodes.n);
        linear.extend(fixed.linear.iter().map(|b| (b.from, b.to, b.permeance)));
        linear.extend(
            fixed
                .magnet_segments
                .iter()
                .map(|m| (m.north, m.south, m.permeance)),
        );
        for e in &gaps {
            let [(a, wa), (b, wb)] = nodes.stator_face(e.face, e.pole);
            let tip = nodes.tip(e.limb);
            if wb == 0.0 {
                linear.push((a, tip, e.g));
            } else {
                // ½·G·(wa·ψa + wb·ψb − ψtip)², wa + wb = 1, as three branches (one negative)
                linear.push((a, tip, e.g * wa));
                linear.push((b, tip, e.g * wb));
                linear.push((a, b, -e.g * wa * wb));
            }
        }
        let inj = fixed.injections();
        let sol = solve_network(
            nodes.count(),
            &linear,
            &fixed.steel,
            &self.geometry.steel,
            &inj,
            &self.options,
            None,
        )?;
        Ok((gaps, linear.len(), sol))
    }
    /// Solves the network at `s`: torques, co-energy, fluxes. Errors (never NaN) for a singular
    /// network or a saturation iteration that does not converge.
    pub fn evaluate(&self, s: &AngleState) -> Result<NetworkSolution, Error> {
        let (gaps, linear_len, sol) = self.solve_at(s, false)?;
        let fixed = &self.fixed;
        let nodes = fixed.nodes;
        let psi = &sol.psi;
        let steel = &self.geometry.steel;
        let mut branches = Vec::with_capacity(linear_len + fixed.steel.len());
        let mut node_flux = vec![0.0; nodes.count()];
        let mut coenergy = 0.0;
        let flow = |a: usize, b: usize, f: f64, node_flux: &mut Vec<f64>| {
            node_flux[a] -= f;
            node_flux[b] += f;
        };
        for b in &fixed.linear {
            let u = psi[b.from] - psi[b.to];
            let f = b.permeance * u;
            coenergy += 0.5 * b.permeance * u * u;
            flow(b.from, b.to, f, &mut node_flux);
            branches.push(BranchFlux {
                kind: b.kind,
                flux_wb: f,
                flux_density_t: f / b.area_m2,
            });
        }
        let mut magnet_min_b_t = f64::INFINITY;
        for seg in &fixed.magnet_segments {
            let dpsi = psi[seg.north] - psi[seg.south];
            let through = fixed.magnet_source_wb - seg.permeance * dpsi;
            let f_c = fixed.magnet_source_wb / seg.permeance;
            coenergy += 0.5 * seg.permeance * (f_c - dpsi).powi(2);
            // flux leaves the segment's north side
            flow(seg.south, seg.north, through, &mut node_flux);
            let b = through / fixed.magnet_area_m2;
            magnet_min_b_t = magnet_min_b_t.min(b);
            branches.push(BranchFlux {
                kind: BranchKind::Magnet(seg.magnet),
                flux_wb: through,
                flux_density_t: b,
            });
        }
        let mut steel_max_b_t = 0.0f64;
        for (b, mu) in fixed.steel.iter().zip(&sol.mu_r) {
            let u = psi[b.from] - psi[b.to];
            let f = b.element.permeance(*mu) * u;
            let bt = f / b.element.area_m2;
            coenergy +=
                b.element.area_m2 * b.element.length_m * steel.coenergy_density_j_per_m3(bt);
            flow(b.from, b.to, f, &mut node_flux);
            steel_max_b_t = steel_max_b_t.max(bt.abs());
            branches.push(BranchFlux {
                kind: b.kind,
                flux_wb: f,
                flux_density_t: bt,
            });
        }
        let (mut tm, mut th, mut ta) = (0.0, 0.0, 0.0);
        for e in &gaps {
            let [(a, wa), (b, wb)] = nodes.stator_face(e.face, e.pole);
            let u = wa * psi[a] + wb * psi[b] - psi[nodes.tip(e.limb)];
            let f = e.g * u;
            coenergy += 0.5 * e.g * u * u;
            tm += 0.5 * u * u * e.dg_m;
            th += 0.5 * u * u * e.dg_h;
            ta += 0.5 * u * u * e.dg_a;
            node_flux[a] -= wa * f;
            node_flux[b] -= wb * f;
            node_flux[nodes.tip(e.limb)] += f;
            branches.push(BranchFlux {
                kind: BranchKind::Gap {
                    pole: e.pole,
                    limb: e.limb,
                },
                flux_wb: f,
                flux_density_t: MU0 * u / self.geometry.air_gap_m,
            });
        }
        // the hub is the reference: its balance is implied, but checked too
        let max_res = node_flux.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !(tm.is_finite() && th.is_finite() && ta.is_finite() && coenergy.is_finite()) {
            return Err(Error::NonFinite {
                what: "torque or co-energy",
            });
        }
        Ok(NetworkSolution {
            torques: CouplingTorques {
                motor_nm: tm,
                propeller_nm: th,
                fork_nm: ta,
                // N-fold symmetry of a concentric coupling: the pulls of the N pole–limb pairs
                // cancel (module doc)
                rotor_force_n: [0.0; 3],
            },
            coenergy_j: coenergy,
            magnet_min_b_t,
            steel_max_b_t,
            branches,
            max_node_flux_residual_wb: max_res,
            source_flux_wb: fixed.magnet_source_wb * nodes.n as f64,
            iterations: sol.iterations,
        })
    }
}
#[cfg(test)]
mod tests {
    //! The exact permeance derivatives (forward-mode) against central differences of the
    //! geometric permeance, over random poses of three geometries.
    use super::*;

    /// ∂G/∂θm, ∂G/∂θh, ∂G/∂α of one element by central differences (step 10⁻⁶ rad), the
    /// method of the earlier finite-difference network.
    fn central(net: &ReluctanceNetwork, s: &AngleState, e: &GapElement) -> [f64; 3] {
        let h = 1e-6;
        let (tm, th, al) = (s.theta_m_rad, s.theta_h_rad, s.alpha_rad);
        let p = net.geometry.pitch_rad;
        let rg = net.geometry.gap_mid_radius_m();
        let f = &net.gap.faces[e.face];
        let (pa, la) = (e.pole as f64 * p, e.limb as f64 * p);
        // the face's chart shift, from the unperturbed limb centre
        let q0 = net.gap.limb_quad(&relative(tm, th, al), pa, la).unwrap();
        let dc = 0.25 * q0.iter().map(|v| v.x).sum::<f64>() / rg;
        let d0 = rg * (wrap_pi(dc - f.offset_rad) - dc);
        let mut buf = Vec::new();
        let mut g = |tm: f64, th: f64, al: f64| {
            net.gap
                .limb_quad(&relative(tm, th, al), pa, la)
                .map_or(0.0, |q| {
                    let q = q.map(|v| Point2::new(v.x + d0, v.y));
                    net.gap.quad_permeance(f, &q, &mut buf).permeance
                })
        };
        [
            (g(tm + h, th, al) - g(tm - h, th, al)) / (2.0 * h),
            (g(tm, th + h, al) - g(tm, th - h, al)) / (2.0 * h),
            (g(tm, th, al + h) - g(tm, th, al - h)) / (2.0 * h),
        ]
    }

    /// The prototype, the FEM geometry and an N = 12 variant of the prototype.
    fn three_geometries() -> [MagneticsDesign; 3] {
        let proto = Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml"))
            .unwrap()
            .magnetics
            .unwrap();
        let fem = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml"))
            .unwrap()
            .magnetics
            .unwrap();
        let mut twelve = proto.clone();
        twelve.pole_count = 12;
        twelve.magnet_thickness_mm.value = 4.0;
        twelve.limb_span_deg.value = 18.0;
        [proto, fem, twelve]
    }

    /// Uniform numbers in [0, 1) from a xorshift generator (fixed seed: the same states every run).
    fn xorshift(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn exact_permeance_derivatives_match_central_differences() {
        let [proto, fem, twelve] = three_geometries();
        let mut next = xorshift(0x9e37_79b9_7f4a_7c15);
        let mut checked = 0;
        for m in [proto, fem, twelve] {
            let net = ReluctanceNetwork::new(&m).unwrap();
            for _ in 0..150 {
                let s = AngleState::from_twist(
                    (next() - 0.5) * 4.0 * std::f64::consts::PI,
                    (next() - 0.5) * 4.0 * std::f64::consts::PI,
                    (next() - 0.5) * 80f64.to_radians(),
                );
                let mut els = Vec::new();
                net.gap_elements(&s, &mut els);
                let scale = els
                    .iter()
                    .map(|e| e.dg_m.abs().max(e.dg_h.abs()).max(e.dg_a.abs()))
                    .fold(0.0f64, f64::max);
                for e in &els {
                    let c = central(&net, &s, e);
                    for (got, want) in [e.dg_m, e.dg_h, e.dg_a].iter().zip(c) {
                        assert!(
                            (got - want).abs() <= 1e-6 * scale,
                            "{s:?} {e:?}: {got:e} vs central {want:e}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 3000, "{checked}");
    }

    /// The symmetric poses a torque map's grid hits (twist and θh on the grid, α on its nodes)
    /// are where the construction decides branches on ties: there the exact derivatives fall back
    /// to central differences (`TubeDual::degenerate`); everywhere on the default grid they must
    /// agree with central differences as at random poses.
    #[test]
    fn derivatives_at_the_map_grid_nodes_match_central_differences() {
        for src in [
            include_str!("../../../geometry/chocron2014.toml"),
            include_str!("../../../geometry/fem_n4.toml"),
        ] {
            let net = ReluctanceNetwork::from_design(&Design::from_toml_str(src).unwrap()).unwrap();
            let pitch = net.geometry.pitch_rad;
            let mut els = Vec::new();
            for m in 0..10 {
                for k in 0..8 {
                    for i in 0..72 {
                        let s = AngleState::from_twist(
                            pitch * i as f64 / 72.0,
                            pitch * k as f64 / 8.0,
                            45f64.to_radians() * m as f64 / 9.0,
                        );
                        net.gap_elements(&s, &mut els);
                        let scale = els
                            .iter()
                            .map(|e| e.dg_m.abs().max(e.dg_h.abs()).max(e.dg_a.abs()))
                            .fold(0.0f64, f64::max);
                        for e in &els {
                            let c = central(&net, &s, e);
                            // at α = 0, ∂G/∂α = 0 by the z-mirror symmetry
                            let n = if m == 0 { 2 } else { 3 };
                            for (got, want) in [e.dg_m, e.dg_h, e.dg_a].iter().zip(c).take(n) {
                                assert!(
                                    (got - want).abs() <= 1e-6 * scale,
                                    "{s:?} {e:?}: {got:e} vs central {want:e}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    /// [`ReluctanceNetwork::propeller_torque_nm`] is `evaluate`'s propeller torque, bit for bit
    /// at random poses of three geometries (saturating steel), and at the map grid's tie poses
    /// to the central differences' error there.
    #[test]
    fn propeller_only_matches_evaluate() {
        let [proto, fem, twelve] = three_geometries();
        let mut next = xorshift(0x2545_f491_4f6c_dd1d);
        let (mut exact, mut ties) = (0, 0);
        for m in [proto, fem, twelve] {
            let net = ReluctanceNetwork::new(&m).unwrap();
            let pitch = net.geometry.pitch_rad;
            for i in 0..240 {
                let s = if i < 120 {
                    AngleState::from_twist(
                        pitch * (i % 12) as f64 / 12.0,
                        pitch * ((i / 12) % 4) as f64 / 4.0,
                        [0.0, 30f64.to_radians(), -15f64.to_radians()][i % 3],
                    )
                } else {
                    AngleState::from_twist(
                        (next() - 0.5) * 4.0 * std::f64::consts::PI,
                        (next() - 0.5) * 4.0 * std::f64::consts::PI,
                        (next() - 0.5) * 80f64.to_radians(),
                    )
                };
                let full = net.evaluate(&s).unwrap();
                let th = net.propeller_torque_nm(&s).unwrap();
                let want = full.torques.propeller_nm;
                if i >= 120 {
                    assert_eq!(th.to_bits(), want.to_bits(), "{s:?}");
                    exact += 1;
                } else {
                    let peak = 1e-3 + full.torques.motor_nm.abs().max(want.abs());
                    assert!((th - want).abs() <= 1e-6 * peak, "{s:?}: {th} vs {want}");
                    ties += 1;
                }
            }
        }
        assert_eq!((exact, ties), (360, 360));
    }
}
