//! The one-α torque map behind a study row without a dynamic run ([`StaticSlice`]): the grid
//! and interpolation of `rmct_magnet::TorqueMap::slice`, built with fewer network solves by the
//! network's mirror symmetry, and the magnet health read off the nodes it shares.
//!
//! **Mirror symmetry.** Reflecting the coupling in the plane that contains the motor axis and
//! the servo axis maps the pose (δ, θh, α) onto (−δ, −θh, α) (δ = θm − θh the twist): every
//! part of the geometry (poles, limbs, magnets, faces) is symmetric under it. So the co-energy
//! is even, U(δ, θh) = U(−δ, −θh), and its derivatives follow: the motor and propeller torques
//! are odd, T(δ, θh) = −T(−δ, −θh), the fork torque −∂U/∂α is even. On the map's grid
//! (twist nodes δ_i = P·i/n_δ, θh columns θ_k = P·k/n_θ, P = 2π/N the pitch, periodic) the
//! mirror of node (i, k) is node ((n_δ − i) mod n_δ, (n_θ − k) mod n_θ), so only about half the
//! nodes need a solve.
//!
//! It holds for the network to rounding at every column but θh = 0: over the 1 000 designs of
//! `studies/gap_limb_magnet_1000.toml` (36 × 4 nodes at α = 30°) the mirrored propeller torque
//! matches the solved one within 3.7·10⁻¹³ of the row's peak at θh = P/4, P/2, 3P/4, but only
//! within 1.8·10⁻⁵ at θh = 0, where the network's exact permeance derivatives fall back to
//! central differences at the symmetric "tie" poses (`rmct_magnet`'s torque module) and the two
//! sides of the mirror are not evaluated alike. So column 0 is solved in full and the mirror is
//! used for the other columns only: with the default 36 × 4 grid, 36 + 36 + 19 = 91 solves
//! (column P/4 gives 3P/4, the self-mirror column P/2 needs nodes 0..=18) and the co-energy
//! reference, instead of 145. Tested against `TorqueMap::slice` in
//! `crates/study/tests/map_accuracy.rs`.
//!
//! **Magnet health.** The four states of [`crate::model::health`] (twist 0 and P/4, θh 0 and
//! P/2) are grid nodes when n_δ is a multiple of 4 and n_θ of 2; their solutions' flux
//! densities are kept, so the health columns cost no further solve (same states bit for bit,
//! so the same numbers).

use crate::model::health::MagnetHealth;
use rmct_core::{AngleState, CouplingLaw, CouplingTorques};
use rmct_magnet::ReluctanceNetwork;

/// A one-α slice of the reluctance torque map: `twist_points` × `theta_h_points` nodes at
/// |α| = `alpha_rad` (one θh column at α = 0), Catmull–Rom in twist and θh, periodic in both;
/// the same values as `TorqueMap::slice` (module doc: to rounding), fewer solves.
#[derive(Debug, Clone)]
pub struct StaticSlice {
    pole_count: u32,
    pitch_rad: f64,
    twist_points: usize,
    theta_h_points: usize,
    motor: Vec<f64>,
    propeller: Vec<f64>,
    fork: Vec<f64>,
    energy: Vec<f64>,
    health: Option<MagnetHealth>,
    solves: usize,
}

/// Catmull–Rom weights for t ∈ [0, 1] between nodes 1 and 2 of four (as `TorqueMap`).
fn weights(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

impl StaticSlice {
    /// Evaluates `net` on the grid (errors of any evaluation are returned). `twist_points` and
    /// `theta_h_points` at least 4.
    pub fn build(
        net: &ReluctanceNetwork,
        alpha_rad: f64,
        twist_points: usize,
        theta_h_points: usize,
    ) -> Result<Self, rmct_magnet::Error> {
        let bad = |key: &str| {
            Err(rmct_magnet::Error::InvalidOption {
                key: key.into(),
                message: "must be >= 4".into(),
            })
        };
        if twist_points < 4 {
            return bad("twist_points");
        }
        if theta_h_points < 4 {
            return bad("theta_h_points");
        }
        let alpha = alpha_rad.abs();
        let n = net.pole_count();
        let pitch = 2.0 * std::f64::consts::PI / n as f64;
        let (nd, nh) = (twist_points, theta_h_points);
        let size = nd * nh;
        let (mut motor, mut propeller, mut fork, mut energy) = (
            vec![0.0; size],
            vec![0.0; size],
            vec![0.0; size],
            vec![0.0; size],
        );
        let reference = net.evaluate(&AngleState::default())?.coenergy_j;
        let mut solves = 1;
        // the health states (crate::model::health), matched bit for bit against the nodes
        let health_states: Vec<AngleState> = [0.0, 0.25 * pitch]
            .into_iter()
            .flat_map(|twist| {
                [0.0, 0.5 * pitch].map(|theta_h| AngleState::from_twist(twist, theta_h, alpha_rad))
            })
            .collect();
        let mut health_found = vec![None; health_states.len()];
        for k in 0..nh {
            let th = pitch * k as f64 / nh as f64;
            let km = (nh - k) % nh;
            for i in 0..nd {
                let idx = k * nd + i;
                let src = if alpha == 0.0 && k > 0 {
                    // at α = 0 the network does not depend on θh: one column
                    Some((i, 1.0))
                } else {
                    // the mirror node, if already solved (never for column 0: module doc)
                    let im = (nd - i) % nd;
                    (k > 0 && (km < k || (km == k && im < i))).then_some((km * nd + im, -1.0))
                };
                if let Some((s, sign)) = src {
                    motor[idx] = sign * motor[s];
                    propeller[idx] = sign * propeller[s];
                    fork[idx] = fork[s];
                    energy[idx] = energy[s];
                    continue;
                }
                let d = pitch * i as f64 / nd as f64;
                let state = AngleState::from_twist(d, th, alpha);
                let s = net.evaluate(&state)?;
                solves += 1;
                for (h, hs) in health_found.iter_mut().zip(&health_states) {
                    if state == *hs {
                        *h = Some((s.magnet_min_b_t, s.steel_max_b_t));
                    }
                }
                motor[idx] = s.torques.motor_nm;
                propeller[idx] = s.torques.propeller_nm;
                fork[idx] = s.torques.fork_nm;
                energy[idx] = -(s.coenergy_j - reference);
            }
        }
        // all four are nodes unless α < 0 (the grid is at |α|) or α = 0 (one column)
        let health = health_found.iter().all(Option::is_some).then(|| {
            let mut h = MagnetHealth {
                magnet_min_b_t: f64::INFINITY,
                steel_max_b_t: f64::NEG_INFINITY,
            };
            for (m, s) in health_found.into_iter().flatten() {
                h.magnet_min_b_t = h.magnet_min_b_t.min(m);
                h.steel_max_b_t = h.steel_max_b_t.max(s);
            }
            h
        });
        Ok(Self {
            pole_count: n as u32,
            pitch_rad: pitch,
            twist_points: nd,
            theta_h_points: nh,
            motor,
            propeller,
            fork,
            energy,
            health,
            solves,
        })
    }

    /// Magnet health at the row's α from the nodes ([`crate::model::health`]'s four states),
    /// when they are all on the grid (module doc).
    pub fn magnet_health(&self) -> Option<MagnetHealth> {
        self.health
    }

    /// Network solves the build took (the co-energy reference included).
    pub fn solves(&self) -> usize {
        self.solves
    }

    /// Interpolated (motor, propeller, fork at |α|, energy) at `s` (as `TorqueMap`).
    fn interpolate(&self, s: &AngleState) -> [f64; 4] {
        let (nd, nh) = (self.twist_points, self.theta_h_points);
        let locate = |x: f64, n: usize| {
            let u = (x / self.pitch_rad).rem_euclid(1.0) * n as f64;
            let i = (u.floor() as usize).min(n - 1);
            (i, u - i as f64)
        };
        let (id, td) = locate(s.twist_rad(), nd);
        let (ih, thh) = locate(s.theta_h_rad, nh);
        let (wd, wh) = (weights(td), weights(thh));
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
        out
    }
}

impl CouplingLaw for StaticSlice {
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
            // concentric, N-fold symmetric coupling: no net force
            rotor_force_n: [0.0; 3],
        }
    }

    fn energy_j(&self, s: &AngleState) -> f64 {
        self.interpolate(s)[3]
    }

    /// Torques and energy are interpolated separately (as `TorqueMap`): not consistent to the
    /// accuracy an energy balance needs.
    fn energy_consistent(&self) -> bool {
        false
    }
}
