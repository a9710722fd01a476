//! [`TorqueMap`]: the reluctance network tabulated over (twist δ, θh, α) and interpolated, as a
//! [`CouplingLaw`] fast enough for the dynamic models.
//!
//! Symmetries used to keep the table small (all exact for the network):
//! - δ → δ + 2π/N at fixed θh (poles move one pitch; polarities flip, co-energy ∝ F² does not);
//! - θh → θh + 2π/N at fixed δ (both rotors move one pitch);
//! - α → −α (mirror images through the planes y = 0 and x = 0 combined), so only |α| is tabulated;
//! - at α = 0 nothing depends on θh: one θh column is evaluated and copied;
//! - the mirror image in the plane of the motor and servo axes maps (δ, θh, α) onto (−δ, −θh, α)
//!   and the coupling onto itself: the co-energy and the fork torque are even under it, the motor
//!   and propeller torques odd. On the grid the mirror of node (i, k) is
//!   ((n_δ − i) mod n_δ, (n_θ − k) mod n_θ), so about half the nodes are copies. The network
//!   holds the symmetry to rounding (4·10⁻¹³ of the peak) except on the θh = 0 column, whose
//!   nodes are symmetric "tie" poses where the exact permeance derivatives fall back to central
//!   differences (`crate::torque`): there to 3·10⁻⁹ of the peak (48 designs around the
//!   1 000-design sweep's, α = 0, 15°, 30°). Network solves: the default map 2 647 instead of
//!   5 256, a 3-α map of a study row 617 instead of 1 224, a 36 × 4 slice 74 instead of 144.
//!
//! Interpolation: tensor-product cubic convolution (Catmull–Rom), periodic in δ and θh, in α with
//! the even reflection at α = 0 and a quadratic extrapolation node beyond α_max. α is clamped to
//! [−α_max, α_max]. The fork torque T_α = ∂W′/∂α is tabulated at |α| and is odd in α (its
//! reflection below α = 0 changes sign). Torques and energy are interpolated separately, so
//! T = −∇U holds only to the interpolation error: the map declares itself not energy-consistent
//! ([`CouplingLaw::energy_consistent`] is false; a model that needs an exact energy balance uses
//! the direct network or the FEM fit). With the default grid (72 × 8 × 10 nodes over one pitch ×
//! one pitch × 0–45°) the prototype's interpolation error (any of the three torques) against
//! direct evaluation is RMS 0.43 % and worst 6.5 % of its peak over 1 000 random states (worst
//! < 3 % at the 200 states of the older test); the worst points sit at the steep onset of limb
//! bridging (twist ≈ 28°) and at the torque steps where a limb edge crosses a face boundary.
//! [`TorqueMap::slice`] (one α) at 36 × 4 nodes: RMS 1.3 %, worst 9.9 % at α = 30°. Tested in
//! `tests/acceptance.rs`; docs/models.md, "Reluctance network".

use crate::error::Error;
use crate::torque::ReluctanceNetwork;
use rmct_core::{AngleState, CouplingLaw, CouplingTorques, Design};

/// Grid of a [`TorqueMap`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueMapOptions {
    /// Twist nodes per pitch 2π/N (≥ 4).
    pub twist_points: usize,
    /// θh nodes per pitch (≥ 4).
    pub theta_h_points: usize,
    /// α nodes from 0 to `alpha_max_rad` (≥ 3), or 1: a single slice at |α| = `alpha_max_rad`
    /// (see [`TorqueMap::slice`]).
    pub alpha_points: usize,
    /// Largest |α| tabulated [rad] (< π/2; with one α node, the slice's |α|, which may be 0).
    pub alpha_max_rad: f64,
}

impl Default for TorqueMapOptions {
    /// 72 twist × 8 θh × 10 α nodes, α up to 45°.
    fn default() -> Self {
        Self {
            twist_points: 72,
            theta_h_points: 8,
            alpha_points: 10,
            alpha_max_rad: 45f64.to_radians(),
        }
    }
}

/// The tabulated network (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueMap {
    pole_count: u32,
    pitch_rad: f64,
    options: TorqueMapOptions,
    motor: Vec<f64>,
    propeller: Vec<f64>,
    fork: Vec<f64>,
    energy: Vec<f64>,
}

/// Catmull–Rom weights for t ∈ [0, 1] between nodes 1 and 2 of four.
fn weights(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

/// Reluctance coupling of a design with the default map grid.
pub fn reluctance_coupling(design: &Design) -> Result<TorqueMap, Error> {
    TorqueMap::build(
        &ReluctanceNetwork::from_design(design)?,
        &TorqueMapOptions::default(),
    )
}

impl TorqueMap {
    /// Evaluates `net` on the grid of `opts` (errors of any evaluation are returned).
    pub fn build(net: &ReluctanceNetwork, opts: &TorqueMapOptions) -> Result<Self, Error> {
        Self::build_with(net, opts, false)
    }

    /// [`TorqueMap::build`]; with `propeller_only` the nodes hold the propeller torque alone
    /// ([`ReluctanceNetwork::propeller_torque_nm`]), the other torques and the energy NaN.
    fn build_with(
        net: &ReluctanceNetwork,
        opts: &TorqueMapOptions,
        propeller_only: bool,
    ) -> Result<Self, Error> {
        let bad = |key: &str, message: &str| {
            Err(Error::InvalidOption {
                key: key.into(),
                message: message.into(),
            })
        };
        if opts.twist_points < 4 {
            return bad("twist_points", "must be >= 4");
        }
        if opts.theta_h_points < 4 {
            return bad("theta_h_points", "must be >= 4");
        }
        if opts.alpha_points < 3 && opts.alpha_points != 1 {
            return bad("alpha_points", "must be 1 (one slice) or >= 3");
        }
        let alpha_ok = if opts.alpha_points == 1 {
            opts.alpha_max_rad >= 0.0
        } else {
            opts.alpha_max_rad > 0.0
        };
        if !(alpha_ok && opts.alpha_max_rad < 0.5 * std::f64::consts::PI) {
            return bad(
                "alpha_max_rad",
                "must be in (0, pi/2) ([0, pi/2) for one slice)",
            );
        }
        let n = net.pole_count();
        let pitch = 2.0 * std::f64::consts::PI / n as f64;
        let (nd, nh, na) = (opts.twist_points, opts.theta_h_points, opts.alpha_points);
        let size = nd * nh * na;
        let (mut motor, mut propeller, mut fork, mut energy) = (
            vec![0.0; size],
            vec![0.0; size],
            vec![0.0; size],
            vec![0.0; size],
        );
        let reference = if propeller_only {
            f64::NAN
        } else {
            net.evaluate(&AngleState::default())?.coenergy_j
        };
        for m in 0..na {
            let alpha = if na == 1 {
                opts.alpha_max_rad
            } else {
                opts.alpha_max_rad * m as f64 / (na - 1) as f64
            };
            for k in 0..nh {
                let th = pitch * k as f64 / nh as f64;
                for i in 0..nd {
                    let idx = (m * nh + k) * nd + i;
                    if alpha == 0.0 && k > 0 {
                        let src = i;
                        motor[idx] = motor[src];
                        propeller[idx] = propeller[src];
                        fork[idx] = fork[src];
                        energy[idx] = energy[src];
                        continue;
                    }
                    // the mirror node (−δ, −θh), if already evaluated (module doc)
                    let (km, im) = ((nh - k) % nh, (nd - i) % nd);
                    if km < k || (km == k && im < i) {
                        let src = (m * nh + km) * nd + im;
                        motor[idx] = -motor[src];
                        propeller[idx] = -propeller[src];
                        fork[idx] = fork[src];
                        energy[idx] = energy[src];
                        continue;
                    }
                    let d = pitch * i as f64 / nd as f64;
                    let state = AngleState::from_twist(d, th, alpha);
                    if propeller_only {
                        propeller[idx] = net.propeller_torque_nm(&state)?;
                        motor[idx] = f64::NAN;
                        fork[idx] = f64::NAN;
                        energy[idx] = f64::NAN;
                        continue;
                    }
                    let s = net.evaluate(&state)?;
                    motor[idx] = s.torques.motor_nm;
                    propeller[idx] = s.torques.propeller_nm;
                    fork[idx] = s.torques.fork_nm;
                    energy[idx] = -(s.coenergy_j - reference);
                }
            }
        }
        Ok(Self {
            pole_count: n as u32,
            pitch_rad: pitch,
            options: *opts,
            motor,
            propeller,
            fork,
            energy,
        })
    }

    /// The grid.
    pub fn options(&self) -> &TorqueMapOptions {
        &self.options
    }

    /// Largest |α| covered [rad]; beyond it α is clamped.
    pub fn alpha_max_rad(&self) -> f64 {
        self.options.alpha_max_rad
    }

    /// A map of one α slice: `twist_points` × `theta_h_points` nodes at |α| = `alpha_rad`
    /// (one θh column at α = 0), interpolated in twist and θh only. It answers every α with its
    /// slice (the fork torque's sign follows α's), so it is for callers that evaluate the law at
    /// ±`alpha_rad` only: the static metrics of a study row at one α. Exact in α there, and
    /// `alpha_points`× cheaper than a map over an α range.
    pub fn slice(
        net: &ReluctanceNetwork,
        alpha_rad: f64,
        twist_points: usize,
        theta_h_points: usize,
    ) -> Result<Self, Error> {
        Self::build(
            net,
            &TorqueMapOptions {
                twist_points,
                theta_h_points,
                alpha_points: 1,
                alpha_max_rad: alpha_rad.abs(),
            },
        )
    }

    /// [`TorqueMap::slice`] of the propeller torque alone: its other torques and its energy
    /// are NaN. For callers that use `propeller_nm` only (a study row's static metrics find the
    /// pull-out peaks on it); one derivative direction per network solve instead of three.
    pub fn propeller_slice(
        net: &ReluctanceNetwork,
        alpha_rad: f64,
        twist_points: usize,
        theta_h_points: usize,
    ) -> Result<Self, Error> {
        Self::build_with(
            net,
            &TorqueMapOptions {
                twist_points,
                theta_h_points,
                alpha_points: 1,
                alpha_max_rad: alpha_rad.abs(),
            },
            true,
        )
    }

    /// Interpolated (motor, propeller, fork at |α|, energy) at `s`.
    fn interpolate(&self, s: &AngleState) -> [f64; 4] {
        let (nd, nh, na) = (
            self.options.twist_points,
            self.options.theta_h_points,
            self.options.alpha_points,
        );
        let locate = |x: f64, n: usize| {
            let u = (x / self.pitch_rad).rem_euclid(1.0) * n as f64;
            let i = (u.floor() as usize).min(n - 1);
            (i, u - i as f64)
        };
        let (id, td) = locate(s.twist_rad(), nd);
        let (ih, thh) = locate(s.theta_h_rad, nh);
        let (wd, wh) = (weights(td), weights(thh));
        if na == 1 {
            let mut out = [0.0; 4];
            for (jh, wh_j) in wh.iter().enumerate() {
                let k = (ih + nh + jh - 1) % nh;
                for (jd, wd_j) in wd.iter().enumerate() {
                    let idx = k * nd + (id + nd + jd - 1) % nd;
                    let w = wh_j * wd_j;
                    out[0] += w * self.motor[idx];
                    out[1] += w * self.propeller[idx];
                    out[2] += w * self.fork[idx];
                    out[3] += w * self.energy[idx];
                }
            }
            return out;
        }
        let a = s.alpha_rad.abs().min(self.options.alpha_max_rad);
        let ua = a / self.options.alpha_max_rad * (na - 1) as f64;
        let ia = (ua.floor() as usize).min(na - 2);
        let ta = ua - ia as f64;
        let wa = weights(ta);
        let mut out = [0.0; 4];
        for (ja, wa_j) in wa.iter().enumerate() {
            // α node index ia − 1 + ja: reflect below 0, extrapolate above the last
            let node = ia as isize - 1 + ja as isize;
            let mut acc = [0.0; 4];
            let add = |m: usize, w: f64, acc: &mut [f64; 4]| {
                for (jh, wh_j) in wh.iter().enumerate() {
                    let k = (ih + nh + jh - 1) % nh;
                    for (jd, wd_j) in wd.iter().enumerate() {
                        let i = (id + nd + jd - 1) % nd;
                        let idx = (m * nh + k) * nd + i;
                        let w3 = w * wh_j * wd_j;
                        acc[0] += w3 * self.motor[idx];
                        acc[1] += w3 * self.propeller[idx];
                        acc[2] += w3 * self.fork[idx];
                        acc[3] += w3 * self.energy[idx];
                    }
                }
            };
            if node < 0 {
                add((-node) as usize, 1.0, &mut acc);
            } else if node as usize >= na {
                // quadratic extrapolation: f_n = 3 f_{n-1} − 3 f_{n-2} + f_{n-3}
                add(na - 1, 3.0, &mut acc);
                add(na - 2, -3.0, &mut acc);
                add(na - 3, 1.0, &mut acc);
            } else {
                add(node as usize, 1.0, &mut acc);
            }
            // the fork torque is odd in α: its reflection below α = 0 changes sign
            let sign = [1.0, 1.0, if node < 0 { -1.0 } else { 1.0 }, 1.0];
            for c in 0..4 {
                out[c] += wa_j * sign[c] * acc[c];
            }
        }
        out
    }
}

impl CouplingLaw for TorqueMap {
    fn name(&self) -> &str {
        rmct_core::Named::name(&rmct_core::CouplingKind::Reluctance)
    }

    fn pole_count(&self) -> u32 {
        self.pole_count
    }

    fn torques(&self, s: &AngleState) -> CouplingTorques {
        let [m, p, f, _] = self.interpolate(s);
        CouplingTorques {
            motor_nm: m,
            propeller_nm: p,
            // tabulated at |α|: odd in α
            fork_nm: if s.alpha_rad < 0.0 { -f } else { f },
            // concentric, N-fold symmetric coupling: no net force (crate doc)
            rotor_force_n: [0.0; 3],
        }
    }

    fn energy_j(&self, s: &AngleState) -> f64 {
        self.interpolate(s)[3]
    }

    /// The network's torques are derivatives of its co-energy, but the map interpolates torques
    /// and energy separately (they disagree by up to a few per cent of the peak near kinks): not
    /// consistent to the accuracy an energy balance needs.
    fn energy_consistent(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every node, the copied ones (mirror and α = 0 columns, module doc) included, is the
    /// network's value there: maps of the prototype and of an N = 12 and an N = 2 variant at
    /// α = 0, 15°, 30°, each node against a direct evaluation, within 10⁻⁸ of the peak of each
    /// quantity (the θh = 0 column's tie poses hold the symmetry to 3·10⁻⁹; a copy with the wrong
    /// sign or node would be off by the torque itself).
    #[test]
    fn mirrored_nodes_are_the_network_s_values() {
        let d = Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml")).unwrap();
        let base = d.magnetics.unwrap();
        let mut twelve = base.clone();
        twelve.pole_count = 12;
        twelve.magnet_thickness_mm.value = 4.0;
        twelve.limb_span_deg.value = 18.0;
        let mut two = base.clone();
        two.pole_count = 2;
        for m in [base, twelve, two] {
            let net = ReluctanceNetwork::new(&m).unwrap();
            let (nd, nh, na) = (12, 6, 3);
            let opts = TorqueMapOptions {
                twist_points: nd,
                theta_h_points: nh,
                alpha_points: na,
                alpha_max_rad: 30f64.to_radians(),
            };
            let map = TorqueMap::build(&net, &opts).unwrap();
            let pitch = map.pitch_rad;
            let reference = net.evaluate(&AngleState::default()).unwrap().coenergy_j;
            let peak = |v: &[f64]| v.iter().fold(1e-12f64, |a, x| a.max(x.abs()));
            let peaks = [
                peak(&map.motor),
                peak(&map.propeller),
                peak(&map.fork),
                peak(&map.energy),
            ];
            for a in 0..na {
                let alpha = opts.alpha_max_rad * a as f64 / (na - 1) as f64;
                for k in 0..nh {
                    for i in 0..nd {
                        let idx = (a * nh + k) * nd + i;
                        let s = net
                            .evaluate(&AngleState::from_twist(
                                pitch * i as f64 / nd as f64,
                                pitch * k as f64 / nh as f64,
                                alpha,
                            ))
                            .unwrap();
                        let want = [
                            s.torques.motor_nm,
                            s.torques.propeller_nm,
                            s.torques.fork_nm,
                            -(s.coenergy_j - reference),
                        ];
                        let got = [
                            map.motor[idx],
                            map.propeller[idx],
                            map.fork[idx],
                            map.energy[idx],
                        ];
                        for c in 0..4 {
                            assert!(
                                (got[c] - want[c]).abs() <= 1e-8 * peaks[c],
                                "N = {} α {alpha} node ({i}, {k}) quantity {c}: {} vs {}",
                                m.pole_count,
                                got[c],
                                want[c]
                            );
                        }
                    }
                }
            }
        }
    }

    /// The propeller-only slice holds the full slice's propeller torque at every node (bit for
    /// bit away from the grid's tie poses, to the central differences' error at them; see
    /// `ReluctanceNetwork::propeller_torque_nm`), and NaN for what it does not compute.
    #[test]
    fn propeller_slice_is_the_slice_s_propeller_torque() {
        let d = Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml")).unwrap();
        let net = ReluctanceNetwork::from_design(&d).unwrap();
        for alpha in [0.0, 30f64.to_radians()] {
            let full = TorqueMap::slice(&net, alpha, 12, 4).unwrap();
            let prop = TorqueMap::propeller_slice(&net, alpha, 12, 4).unwrap();
            let peak = full.propeller.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(peak > 0.05, "{peak}");
            let mut same = 0;
            for (a, b) in full.propeller.iter().zip(&prop.propeller) {
                assert!((a - b).abs() <= 1e-9 * peak, "{a} vs {b}");
                same += (a == b) as usize;
            }
            assert!(same >= full.propeller.len() / 2, "{same}");
            let t = prop.torques(&AngleState::from_twist(0.1, 0.2, alpha));
            assert!(
                t.motor_nm.is_nan()
                    && t.fork_nm.is_nan()
                    && prop.energy_j(&AngleState::default()).is_nan()
            );
            let want = full
                .torques(&AngleState::from_twist(0.1, 0.2, alpha))
                .propeller_nm;
            assert!((t.propeller_nm - want).abs() <= 1e-9 * peak);
        }
    }
}
