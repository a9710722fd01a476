//! The reduced state-space model of the paper, eq. 14 with eqs. 8–13.
//!
//! State y = [θm, δ, I_m, ω_m, ω_h] with the twist δ = θm − θh integrated instead of θh (both
//! angles grow to ~2000 rad in 20 s; the twist stays small and keeps its precision):
//! - θ̇m = ω_m, δ̇ = ω_m − ω_h;
//! - L·İ_m = U − R·I_m − λ·ω_m (eq. 10);
//! - I_z1·ω̇_m = λ·I_m + T_m − Γ_Fm(ω_m) (eq. 12);
//! - I_z3·ω̇_h = T_h − Γ_Fh(ω_h) − Γ_B − Γ_load − Q (eq. 13; Γ_B the journal bushing's friction, only
//!   with [`ReducedModel::with_bushing`]),
//!
//! where (T_m, T_h) are the coupling law's torques on the motor and the propeller (for the FEM
//! fit T_m = −Γ_C0 with the restoring sign and T_h = Γ_C0·cos α with the paper's projection —
//! the projection is a property of the law), Γ_F the regularised dry + viscous frictions of
//! eqs. 8–9, Γ_load the scenario's constant load torque, opposing positive propeller speed, and
//! Q the optional hydrodynamic torque of a [`PropellerLoad`] (rmct-hydro; zero without one).
//! α follows the scenario's profile exactly (perfect servo, as the paper assumes). Each sample
//! carries the torque the servo must deliver, τ_s = I_y23·α̈ + Γ_Ff(α̇) − T_α (the law's fork
//! torque T_α: the magnetic holding torque), and eq. 11 as printed as a separate column.

use crate::dop853::Dop853;
use crate::dopri::{DormandPrince, StepState, Tolerances};
use crate::error::Error;
use crate::ode::{Samples, SegmentIntegrator, SolverStats};
use crate::options::{Integrator, ReducedOptions};
use crate::rk4::{self, Rk4};
use rmct_core::drive::DriveParams;
use rmct_core::journal::{quasi_static_moment_nm, JournalParams};
use rmct_core::propeller_load::thrust_components_n;
use rmct_core::scenario::VoltageProfile;
use rmct_core::{
    AngleState, CouplingLaw, Design, DynamicModel, PropellerLoad, Sample, Scenario,
    SharedPropellerLoad, Simulator, TimeSeries,
};

/// Number of state components: [θm, δ, I_m, ω_m, ω_h].
pub const STATE_LEN: usize = 5;

/// The reduced model's state [θm rad, δ = θm − θh rad, I_m A, ω_m rad/s, ω_h rad/s].
pub type State = [f64; STATE_LEN];

/// The parameters of the reduced model: the drive train's motor, propeller and fork, in SI
/// (eq. 14 needs nothing else of a design; the coupling law and the scenario come separately).
pub type ReducedParams = DriveParams;

/// The paper's reduced model (eq. 14) of one design, ready to run scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedModel {
    params: ReducedParams,
    options: ReducedOptions,
    propeller_load: Option<SharedPropellerLoad>,
    bushing: Option<JournalParams>,
}

/// A simulation's samples and the integrator's work.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The uniformly sampled output.
    pub series: TimeSeries,
    /// Steps, rejections and right-hand-side evaluations.
    pub stats: SolverStats,
}

/// Built from plain parameters (checked by [`DriveParams::validate`]) and options (validated),
/// or from a design ([`DynamicModel::from_design`], [`ReducedModel::new`]). A propeller load
/// ([`DynamicModel::with_propeller_load`]) is subtracted in eq. 13 like Γ_load, and its torque
/// and thrust are sampled.
impl DynamicModel for ReducedModel {
    type Params = ReducedParams;
    type Options = ReducedOptions;
    type Error = Error;

    fn from_params(params: ReducedParams, options: ReducedOptions) -> Result<Self, Error> {
        params.validate()?;
        options.validate()?;
        Ok(Self {
            params,
            options,
            propeller_load: None,
            bushing: None,
        })
    }

    fn propeller_load_slot(&mut self) -> &mut Option<SharedPropellerLoad> {
        &mut self.propeller_load
    }
}

impl ReducedModel {
    /// Builds the model of `design` (validated) with `options` (validated):
    /// [`DynamicModel::from_design`].
    pub fn new(design: &Design, options: ReducedOptions) -> Result<Self, Error> {
        Self::from_design(design, options)
    }

    /// The same model with the journal bushing's friction, quasi-statically: at each instant the
    /// joint reaction on the propeller across z3 is the one the imposed fork motion needs,
    /// M = (I_z3·ω_h·α̇ − c, I_x3·α̈ − T_α) in the fork frame
    /// ([`rmct_core::journal::quasi_static_moment_nm`]) and F = −(the field's side force); the
    /// sleeve carries them as edge loads and Γ_B = μ·r_b·N·tanh(ω_h/ω_ε) joins eq. 13. Every
    /// right-hand side then evaluates the law's full torques (the fork torque too).
    pub fn with_bushing(mut self, journal: JournalParams) -> Self {
        self.bushing = Some(journal);
        self
    }

    /// The journal bushing's (contact load [N], friction torque [N·m]) at a state, if the model
    /// has one ([`ReducedModel::with_bushing`]).
    pub fn bushing_load(
        &self,
        torques: &rmct_core::CouplingTorques,
        alpha: &rmct_core::scenario::AlphaState,
        omega_h_rad_per_s: f64,
    ) -> Option<(f64, f64)> {
        let j = self.bushing.as_ref()?;
        let p = &self.params.propeller;
        let m = quasi_static_moment_nm(torques, alpha, omega_h_rad_per_s, p);
        let (s, c) = alpha.alpha_rad.sin_cos();
        // fork frame (x2, y2) to world: x2 = (cos α, 0, −sin α), y2 = y0
        let moment = [m[0] * c, m[1], -m[0] * s];
        let f = torques.rotor_force_n;
        let load = j.loads([-f[0], -f[1], -f[2]], moment, [s, 0.0, c]);
        let w_eps = p.friction.velocity_scale_rad_per_s;
        Some((
            load.contact_n,
            j.friction_nm(load.contact_n, omega_h_rad_per_s, w_eps),
        ))
    }

    /// The hydrodynamic load, if any.
    pub fn propeller_load(&self) -> Option<&dyn PropellerLoad> {
        self.propeller_load.as_deref()
    }

    /// The parameters simulated.
    pub fn params(&self) -> &ReducedParams {
        &self.params
    }

    /// The options in use.
    pub fn options(&self) -> &ReducedOptions {
        &self.options
    }

    /// Right-hand side of eq. 14 at time `t_s` and state `y`, for motor voltage `voltage_v`.
    pub fn derivatives(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
        voltage_v: f64,
        t_s: f64,
        y: &State,
    ) -> State {
        let (m, p) = (&self.params.motor, &self.params.propeller);
        let [theta_m, twist, current, w_m, w_h] = *y;
        let alpha_state = scenario.alpha.at(t_s);
        let angles = AngleState {
            theta_m_rad: theta_m,
            theta_h_rad: theta_m - twist,
            alpha_rad: alpha_state.alpha_rad,
        };
        // without a bushing, the drive torques only: the fork torque is sampled, not integrated
        let (motor_nm, propeller_nm, bushing_nm) = if self.bushing.is_some() {
            let t = coupling.torques(&angles);
            let b = self
                .bushing_load(&t, &alpha_state, w_h)
                .map_or(0.0, |b| b.1);
            (t.motor_nm, t.propeller_nm, b)
        } else {
            let [m, p] = coupling.drive_torques_nm(&angles);
            (m, p, 0.0)
        };
        let di = m.current_rate(voltage_v, current, w_m);
        let dw_m = if self.options.lock_motor {
            0.0
        } else {
            (m.torque_nm(current) + motor_nm - m.friction_nm(w_m)) / m.inertia_kg_m2
        };
        let hydro_nm = self
            .propeller_load
            .as_ref()
            .map_or(0.0, |l| l.load_at(w_h).torque_nm);
        let dw_h =
            (propeller_nm - p.friction_nm(w_h) - bushing_nm - scenario.load_torque_nm - hydro_nm)
                / p.inertia_z_kg_m2;
        [w_m, w_m - w_h, di, dw_m, dw_h]
    }

    /// The initial state of `scenario` (ω_m forced to 0 when the motor is locked).
    pub fn initial_state(&self, scenario: &Scenario) -> State {
        let i = &scenario.initial;
        let w_m = if self.options.lock_motor {
            0.0
        } else {
            i.omega_m_rad_per_s
        };
        [
            i.theta_h_rad + i.twist_rad,
            i.twist_rad,
            i.current_a,
            w_m,
            i.omega_h_rad_per_s,
        ]
    }

    /// The output sample at (t, y): angles, speeds, current, α, coupling torques, the servo
    /// torque τ_s = I_y23·α̈ + Γ_Ff(α̇) − T_α ([`DriveParams::servo_torque_nm`]) and eq. 11 as printed,
    /// τf = α̈·I_y23 + α̇·ω_h·(I_x3 − I_z3) + Γ_Ff(α̇). Bushing fields: the journal's contact load
    /// and friction with [`ReducedModel::with_bushing`], else `None`.
    pub fn sample(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
        t_s: f64,
        y: &State,
    ) -> Sample {
        let [theta_m, twist, current, w_m, w_h] = *y;
        let a = scenario.alpha.at(t_s);
        let s = AngleState {
            theta_m_rad: theta_m,
            theta_h_rad: theta_m - twist,
            alpha_rad: a.alpha_rad,
        };
        let tq = coupling.torques(&s);
        let hydro = self
            .propeller_load
            .as_ref()
            .map(|l| l.load_at(w_h))
            .unwrap_or_default();
        let (axial, lateral) = thrust_components_n(hydro.thrust_n, a.alpha_rad);
        let bushing = self.bushing_load(&tq, &a, w_h);
        Sample {
            t_s,
            theta_m_rad: theta_m,
            theta_h_rad: s.theta_h_rad,
            omega_m_rad_per_s: w_m,
            omega_h_rad_per_s: w_h,
            current_a: current,
            alpha_rad: a.alpha_rad,
            motor_coupling_torque_nm: tq.motor_nm,
            propeller_coupling_torque_nm: tq.propeller_nm,
            servo_torque_nm: self.params.servo_torque_nm(
                a.accel_rad_per_s2,
                a.rate_rad_per_s,
                tq.fork_nm,
            ),
            servo_torque_eq11_nm: self.params.servo_torque_eq11_nm(
                a.accel_rad_per_s2,
                a.rate_rad_per_s,
                w_h,
            ),
            bushing_radial_load_n: bushing.map(|b| b.0),
            bushing_friction_nm: bushing.map(|b| b.1),
            thrust_n: hydro.thrust_n,
            thrust_axial_n: axial,
            thrust_lateral_n: lateral,
            hydro_torque_nm: hydro.torque_nm,
        }
    }

    /// Runs `scenario` and also returns the integrator's statistics.
    pub fn run(&self, coupling: &dyn CouplingLaw, scenario: &Scenario) -> Result<Run, Error> {
        scenario.validate()?;
        let mut samples = Vec::with_capacity(sample_count(scenario));
        let stats = self.integrate(coupling, scenario, &mut |t, y| {
            samples.push(self.sample(coupling, scenario, t, y))
        })?;
        Ok(Run {
            series: TimeSeries { samples },
            stats,
        })
    }

    /// [`ReducedModel::run`], handing each block of `block_len` new samples to `on_block` as
    /// soon as it is complete (and the last, shorter block at the end), in time order: every
    /// sample exactly once, the same samples as the returned run's (bitwise: each sample is
    /// the same function of the same state). A caller can process the output (format it, on
    /// another thread) while the integration goes on. Samples already handed over stay valid
    /// if the run fails later.
    ///
    /// The samples (coupling torques, servo torques, hydro load: about a fifth of the work of
    /// a run) are computed from the integrated states on a second thread, which also calls
    /// `on_block`; if no thread can be started, on this one.
    pub fn run_observed(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
        block_len: usize,
        on_block: &mut (dyn FnMut(&[Sample]) + Send),
    ) -> Result<Run, Error> {
        let block_len = block_len.max(1);
        scenario.validate()?;
        let n = sample_count(scenario);
        let sink = &mut *on_block;
        let threaded = std::thread::scope(|scope| {
            let (to_sampler, states) = std::sync::mpsc::channel::<Vec<(f64, State)>>();
            let (recycle, recycled) = std::sync::mpsc::channel::<Vec<(f64, State)>>();
            let sampler = std::thread::Builder::new()
                .name("reduced-samples".into())
                .spawn_scoped(scope, move || {
                    let mut samples = Vec::with_capacity(n);
                    for mut block in states {
                        let start = samples.len();
                        samples.extend(
                            block
                                .iter()
                                .map(|(t, y)| self.sample(coupling, scenario, *t, y)),
                        );
                        sink(&samples[start..]);
                        block.clear();
                        // the integration may have ended: then the buffer is dropped
                        let _ = recycle.send(block);
                    }
                    samples
                });
            let Ok(sampler) = sampler else {
                return None;
            };
            let mut block = Vec::with_capacity(block_len.min(n));
            let stats = self.integrate(coupling, scenario, &mut |t, y| {
                block.push((t, *y));
                if block.len() >= block_len {
                    let next = recycled
                        .try_recv()
                        .unwrap_or_else(|_| Vec::with_capacity(block_len.min(n)));
                    // a sampler that stopped (it panicked) is reported at the join below
                    let _ = to_sampler.send(std::mem::replace(&mut block, next));
                }
            });
            if !block.is_empty() {
                let _ = to_sampler.send(block);
            }
            drop(to_sampler);
            let samples = match sampler.join() {
                Ok(samples) => samples,
                // a panic in the sampler is a bug: re-raise it here
                Err(panic) => std::panic::resume_unwind(panic),
            };
            Some(stats.map(|stats| Run {
                series: TimeSeries { samples },
                stats,
            }))
        });
        match threaded {
            Some(run) => run,
            None => self.run_observed_here(coupling, scenario, block_len, on_block),
        }
    }

    /// [`ReducedModel::run_observed`] on the calling thread alone.
    fn run_observed_here(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
        block_len: usize,
        on_block: &mut (dyn FnMut(&[Sample]) + Send),
    ) -> Result<Run, Error> {
        let mut samples = Vec::with_capacity(sample_count(scenario));
        let mut emitted = 0;
        let stats = self.integrate(coupling, scenario, &mut |t, y| {
            samples.push(self.sample(coupling, scenario, t, y));
            if samples.len() - emitted >= block_len {
                on_block(&samples[emitted..]);
                emitted = samples.len();
            }
        });
        if samples.len() > emitted {
            on_block(&samples[emitted..]);
        }
        Ok(Run {
            series: TimeSeries { samples },
            stats: stats?,
        })
    }

    /// Integrates `scenario`, calling `out(t, y)` at every sample time in order, t = 0 first;
    /// returns the integrator's statistics.
    fn integrate(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
        out: &mut dyn FnMut(f64, &State),
    ) -> Result<SolverStats, Error> {
        scenario.validate()?;
        if let Integrator::Rk4 { dt_s } = self.options.integrator {
            self.check_rk4_step(coupling, scenario, dt_s)?;
        }
        let n = sample_count(scenario) - 1;
        let times: Vec<f64> = (0..=n)
            .map(|k| k as f64 * scenario.sample_interval_s)
            .collect();
        let t_end = times[n];
        let y = self.initial_state(scenario);
        out(0.0, &y);
        if n == 0 {
            return Ok(SolverStats::default());
        }
        let mut samples = Samples::new(&times[1..], out);
        let step = StepState::new(1e-5).with_budget(crate::ode::step_budget(t_end));
        let tol = |rtol, atol, h_max| Tolerances {
            rtol,
            atol,
            h_max,
            absolute_only: [true, true, false, false, false],
        };
        match self.options.integrator {
            Integrator::Rk4 { dt_s } => self.integrate_segments(
                &mut Rk4 { dt_s },
                coupling,
                scenario,
                y,
                t_end,
                &mut samples,
            ),
            Integrator::DormandPrince {
                rtol,
                atol,
                h_max_s,
            } => self.integrate_segments(
                &mut DormandPrince {
                    tol: tol(rtol, atol, h_max_s),
                    step,
                },
                coupling,
                scenario,
                y,
                t_end,
                &mut samples,
            ),
            Integrator::Dop853 {
                rtol,
                atol,
                h_max_s,
            } => self.integrate_segments(
                &mut Dop853 {
                    tol: tol(rtol, atol, h_max_s),
                    step,
                },
                coupling,
                scenario,
                y,
                t_end,
                &mut samples,
            ),
        }?;
        debug_assert!(samples.cursor.done());
        Ok(samples.stats)
    }

    /// Integrates from the initial state `y` to `t_end` over the segments between the
    /// scenario's breakpoints (voltage steps, α-profile corners) with `integrator`, writing the
    /// samples.
    fn integrate_segments(
        &self,
        integrator: &mut impl SegmentIntegrator<STATE_LEN>,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
        mut y: State,
        t_end: f64,
        samples: &mut Samples<'_, '_, STATE_LEN>,
    ) -> Result<(), Error> {
        let mut t0 = 0.0;
        for &t1 in &breakpoints(scenario, t_end) {
            let u = scenario.voltage.at(0.5 * (t0 + t1));
            let f = |t: f64, y: &State| self.derivatives(coupling, scenario, u, t, y);
            y = integrator.integrate_segment(&f, t0, t1, y, samples)?;
            t0 = t1;
        }
        Ok(())
    }
}

impl ReducedModel {
    /// Refuses a fixed RK4 step above its stability limit ([`rk4::stable_step_s`]) on the
    /// linearised eq. 14: the electrical pole λ = −R/L (eq. 10) and the coupling mode
    /// ω² = K·(1/I_z1 + 1/I_z3) (K/I_z3 with the motor locked; K the law's stiffness at twist 0,
    /// the largest over the α the scenario visits). Beyond it the run diverges (to 10³⁰⁰ and
    /// more) instead of failing.
    fn check_rk4_step(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
        dt_s: f64,
    ) -> Result<(), Error> {
        let (m, p) = (&self.params.motor, &self.params.propeller);
        let tau_s = m.inductance_h / m.resistance_ohm;
        let mut times = vec![0.0, scenario.duration_s];
        times.extend(scenario.alpha.corner_times_s());
        let k = times
            .iter()
            .map(|&t| {
                let alpha_rad = scenario.alpha.at(t).alpha_rad;
                coupling.stiffness_nm_per_rad(&AngleState::from_twist(0.0, 0.0, alpha_rad))
            })
            .filter(|k| k.is_finite())
            .fold(0.0f64, f64::max);
        let inv_inertia = if self.options.lock_motor {
            1.0 / p.inertia_z_kg_m2
        } else {
            1.0 / m.inertia_kg_m2 + 1.0 / p.inertia_z_kg_m2
        };
        let omega = (k * inv_inertia).sqrt();
        let limit = rk4::stable_step_s(tau_s, omega);
        if dt_s <= limit {
            return Ok(());
        }
        Err(Error::InvalidOption {
            name: "rk4.dt_s",
            message: format!(
                "step {dt_s:e} s is above RK4's stability limit {limit:.3e} s for this design \
                 (electrical pole L/R = {tau_s:.3e} s: dt <= {:.3e} s; coupling mode \
                 sqrt(K/I) = {omega:.4} rad/s: dt <= {:.3e} s); use a step of at most {limit:.3e} s",
                rk4::RK4_REAL_LIMIT * tau_s,
                if omega > 0.0 { rk4::RK4_IMAGINARY_LIMIT / omega } else { f64::INFINITY },
            ),
        })
    }
}

/// Samples of a (validated) scenario: every `sample_interval_s` from 0 to `duration_s`.
fn sample_count(scenario: &Scenario) -> usize {
    (scenario.duration_s / scenario.sample_interval_s + 1e-9).floor() as usize + 1
}

impl Simulator for ReducedModel {
    type Error = Error;

    fn simulate(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
    ) -> Result<TimeSeries, Error> {
        self.run(coupling, scenario).map(|r| r.series)
    }
}

/// Segment ends in (0, t_end]: the voltage step, the corners of the α profile, and t_end.
/// The right-hand side is smooth between them, so the integrators never step across a kink.
pub fn breakpoints(scenario: &Scenario, t_end: f64) -> Vec<f64> {
    let mut b = Vec::new();
    if let VoltageProfile::Step { at_s, .. } = scenario.voltage {
        b.push(at_s);
    }
    b.extend(scenario.alpha.corner_times_s());
    let min_gap = 1e-9 * t_end.max(1.0);
    let mut b: Vec<f64> = b
        .into_iter()
        .filter(|&t| t.is_finite() && t > min_gap && t < t_end - min_gap)
        .collect();
    b.sort_by(f64::total_cmp);
    b.dedup_by(|a, p| *a - *p < min_gap);
    b.push(t_end);
    b
}
