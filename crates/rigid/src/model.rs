//! [`RigidModel`]: the per-step loop tying Rapier, the coupling law, the motor, the frictions,
//! the bushing and the servo together.
//!
//! Each step of `dt_s`: read the bodies' orientations and angular velocities → the field's load
//! (`coupling`), motor torque λ·I, frictions (eqs. 8–9 and the bushing load term of the
//! previous step), servo torque (`servo`) → replace every user torque and force → one Rapier step → the
//! propeller's joint reaction by Newton–Euler (`bushing`) → the motor current (eq. 10).

use crate::bodies::{BodyState, DVec3, GroundJoints, RmctWorld};
use crate::bushing::{joint_moment, load_friction_nm, radial_load_n, transverse, BushingParams};
use crate::coupling::apply_coupling;
use crate::motor::MotorCircuit;
use crate::servo::ServoController;
use crate::Error;
use rmct_core::drive::{DriveParams, ServoParams};
use rmct_core::units::wrap_pi;
use rmct_core::{
    CouplingLaw, Design, DynamicModel, ModelParams, Sample, Scenario, SharedPropellerLoad,
    Simulator, TimeSeries,
};
use std::time::Instant;

/// Options of the rigid-body model.
///
/// `RigidOptions::default()`: `dt_s` 1e-4, `bushing_load_friction` true,
/// `internal_pgs_iterations` 1, `ground_joints` [`GroundJoints::LockedAxes`],
/// `motor_open_circuit` false, `profile` false.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidOptions {
    /// Rapier time step [s] (default 1e-4; the coupling mode at 33 Hz gets 300 steps a period).
    /// The scenario's sample interval must be a whole number of steps; the duration is rounded
    /// to one.
    pub dt_s: f64,
    /// Apply the bushing's radial-load Coulomb friction μ·F_radial·r (default `true`). With
    /// `false` the bushing only has the propeller's own friction of eq. 9, as in the reduced
    /// model; the radial load is still computed and reported.
    pub bushing_load_friction: bool,
    /// Rapier `num_internal_pgs_iterations`: joint-solver iterations per step (default 1; more
    /// tightens the joints' axes). Substeps stay at 1 (docs/references.md §3: substeps pump energy into
    /// the user-computed coupling spring).
    pub internal_pgs_iterations: usize,
    /// Joints of the motor shaft and the fork to the thruster body (default
    /// [`GroundJoints::LockedAxes`], exact; [`GroundJoints::Impulse`] for Rapier joints).
    pub ground_joints: GroundJoints,
    /// Open motor terminals: no armature current whatever the voltage (default `false`; used
    /// for conservative energy checks).
    pub motor_open_circuit: bool,
    /// Measure the wall time spent in Rapier's step and in this crate's per-step code
    /// (default `false`; two clock reads per step).
    pub profile: bool,
}

impl Default for RigidOptions {
    fn default() -> Self {
        Self {
            dt_s: 1e-4,
            bushing_load_friction: true,
            internal_pgs_iterations: 1,
            ground_joints: GroundJoints::LockedAxes,
            motor_open_circuit: false,
            profile: false,
        }
    }
}

/// Per-sample quantities that are not in [`Sample`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Diagnostics {
    /// Time [s].
    pub t_s: f64,
    /// Fork rate α̇ [rad/s].
    pub alpha_rate_rad_per_s: f64,
    /// Fork acceleration α̈ over the step following the sample [rad/s²].
    pub alpha_accel_rad_per_s2: f64,
    /// Kinetic energy of motor, fork and propeller [J].
    pub kinetic_energy_j: f64,
    /// Magnetic energy of the coupling law U(θm, θh, α) [J].
    pub magnetic_energy_j: f64,
    /// Joint moment on the propeller across z3 (Newton–Euler over the step following the
    /// sample; the last sample repeats the last step's), world axes [N·m].
    pub transverse_moment_nm: [f64; 3],
    /// Joint force on the propeller over the same step, −(field side force + thrust), world
    /// axes [N] (every centre of mass sits at O, which does not move).
    pub joint_force_n: [f64; 3],
    /// The propeller axis the step's reaction is split on (mean of z3 before and after) [-].
    pub bushing_axis: [f64; 3],
    /// The journal's edge loads on the shaft at its inner and outer end, world axes [N]
    /// (zero without a journal).
    pub edge_loads_n: [[f64; 3]; 2],
    /// The coupling's component across z3 (c in `coupling`) [N·m].
    pub coupling_transverse_nm: f64,
    /// The coupling's moment about the fork axis (b in `coupling`) [N·m].
    pub coupling_fork_moment_nm: f64,
    /// Eq. 11 evaluated on this run's trajectory (α̈, α̇, ω_h) [N·m].
    pub servo_eq11_nm: f64,
    /// Work done by the servo on the fork since t = 0, Σ τ_s·α̇(t + dt)·dt [J].
    pub servo_work_j: f64,
    /// Angle between the propeller axis z3 and the fork's z2: the drift of the propeller joint
    /// [rad].
    pub joint_axis_error_rad: f64,
}

/// Wall-time split of a run (zero unless [`RigidOptions::profile`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepTiming {
    /// Number of Rapier steps.
    pub steps: usize,
    /// Time in `PhysicsPipeline::step` [s].
    pub rapier_s: f64,
    /// Time in this crate's per-step code (state readback, torques, bushing, motor) [s].
    pub model_s: f64,
}

/// A rigid-body run: the common time series plus the rigid model's own diagnostics.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RigidRun {
    /// Samples (same columns as the reduced model, with the bushing fields filled).
    pub series: TimeSeries,
    /// One entry per sample.
    pub diagnostics: Vec<Diagnostics>,
    /// Wall-time split.
    pub timing: StepTiming,
}

/// The parameters of the rigid-body model, in SI: the drive train (motor, propeller, fork, as
/// in the reduced model), the servo that drives the fork, and the propeller's bushing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidParams {
    /// Motor, propeller and fork.
    pub drive: DriveParams,
    /// The servo's limits and loop bandwidth.
    pub servo: ServoParams,
    /// The bushing at A.
    pub bushing: BushingParams,
}

impl RigidParams {
    /// The parameters of a design (read once).
    pub fn from_design(d: &Design) -> Self {
        Self {
            drive: DriveParams::from_design(d),
            servo: ServoParams::from_design(d),
            bushing: BushingParams::from_design(d),
        }
    }

    /// Checks what the model needs of hand-written values (finite; positive where a law
    /// divides by the value; the error names the design key of the field). A design's own
    /// validation is stricter.
    pub fn validate(&self) -> Result<(), rmct_core::Error> {
        self.drive.validate()?;
        self.servo.validate()?;
        self.bushing.validate()
    }
}

/// The RMCT as a Rapier rigid-body model (see the crate doc).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidModel {
    params: RigidParams,
    options: RigidOptions,
    propeller_load: Option<SharedPropellerLoad>,
}

impl ModelParams for RigidParams {
    fn from_design(design: &Design) -> Self {
        Self::from_design(design)
    }
}

/// Built from plain parameters (checked by [`RigidParams::validate`]) and options (checked), or
/// from a design ([`DynamicModel::from_design`], [`RigidModel::new`]). A propeller load
/// ([`DynamicModel::with_propeller_load`]): each step its torque Q(ω_h) acts on the propeller
/// about −z3 (the water's reaction, not the fork's) and its thrust T(ω_h) as a force along z3
/// on the propeller's centre O, carried by the propeller joint into the fork and by the fork's
/// joint into the thruster body.
impl DynamicModel for RigidModel {
    type Params = RigidParams;
    type Options = RigidOptions;
    type Error = Error;

    fn from_params(params: RigidParams, options: RigidOptions) -> Result<Self, Error> {
        params.validate()?;
        if !(options.dt_s.is_finite() && options.dt_s > 0.0 && options.dt_s <= 1e-2) {
            return Err(Error::InvalidOption {
                name: "dt_s",
                value: options.dt_s,
                reason: "must be in (0, 1e-2] s",
            });
        }
        if options.internal_pgs_iterations == 0 || options.internal_pgs_iterations > 100 {
            return Err(Error::InvalidOption {
                name: "internal_pgs_iterations",
                value: options.internal_pgs_iterations as f64,
                reason: "must be between 1 and 100",
            });
        }
        Ok(Self {
            params,
            options,
            propeller_load: None,
        })
    }

    fn propeller_load_slot(&mut self) -> &mut Option<SharedPropellerLoad> {
        &mut self.propeller_load
    }
}

impl RigidModel {
    /// Model of `design` with `options`; checks both: [`DynamicModel::from_design`].
    pub fn new(design: &Design, options: RigidOptions) -> Result<Self, Error> {
        Self::from_design(design, options)
    }

    /// The parameters simulated.
    pub fn params(&self) -> &RigidParams {
        &self.params
    }

    /// The options.
    pub fn options(&self) -> &RigidOptions {
        &self.options
    }

    /// Runs `scenario` and returns samples, diagnostics and timing.
    pub fn simulate_detailed(
        &self,
        law: &dyn CouplingLaw,
        scenario: &Scenario,
    ) -> Result<RigidRun, Error> {
        scenario.validate().map_err(Error::Scenario)?;
        let d = &self.params.drive;
        let o = &self.options;
        let dt = o.dt_s;
        let n_steps = (scenario.duration_s / dt).round() as usize;
        let ratio = scenario.sample_interval_s / dt;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(Error::InvalidOption {
                name: "dt_s",
                value: dt,
                reason: "the scenario's sample interval must be a whole number of steps",
            });
        }
        let every = ratio.round() as usize;
        let a0 = scenario.alpha.at(0.0);
        let init = &scenario.initial;
        let mut w = RmctWorld::new(
            d,
            init,
            a0.alpha_rad,
            a0.rate_rad_per_s,
            dt,
            o.internal_pgs_iterations,
            o.ground_joints,
        );
        let mut servo = ServoController::new(&self.params.servo, d.fork.inertia_y_kg_m2);
        let mut motor = MotorCircuit {
            current_a: init.current_a,
            open: o.motor_open_circuit,
        };
        let inertia_h = DVec3::new(
            d.propeller.inertia_x_kg_m2,
            d.propeller.inertia_x_kg_m2,
            d.propeller.inertia_z_kg_m2,
        );
        let b = &self.params.bushing;
        let (mu, r_b, lever) = (b.friction_coefficient, b.radius_m, b.lever_arm_m);
        let w_eps = d.propeller.friction.velocity_scale_rad_per_s;

        let mut run = RigidRun::default();
        run.series.samples.reserve(n_steps / every + 1);
        run.diagnostics.reserve(n_steps / every + 1);
        let mut unwrap = Unwrapper::new(init.theta_h_rad + init.twist_rad, init.theta_h_rad);
        let mut radial_n = 0.0;
        let mut alpha_accel = 0.0;
        let mut servo_work_j = 0.0;
        let mut transverse_moment = DVec3::ZERO;
        let journal = b.journal;
        let (mut joint_force, mut bushing_axis) = (DVec3::ZERO, DVec3::Z);
        let mut edge_loads = [[0.0; 3]; 2];
        let mut clock = o.profile.then(Instant::now);
        // the bodies' states at the start of the step (read back once per step, after it)
        let (mut s1, mut s2, mut s3) = (w.state(w.motor), w.state(w.fork), w.state(w.propeller));

        for n in 0..=n_steps {
            let t = n as f64 * dt;
            let (z1, y2, z3) = (s1.axis(DVec3::Z), s2.axis(DVec3::Y), s3.axis(DVec3::Z));
            let omega_m = s1.angvel.dot(z1);
            let alpha_rate = s2.angvel.dot(y2);
            let omega_h = (s3.angvel - s2.angvel).dot(z3);
            check(t, "omega_m_rad_per_s", omega_m)?;
            check(t, "omega_h_rad_per_s", omega_h)?;
            let cpl = apply_coupling(law, &s1, &s2, &s3);
            let (theta_m, theta_h) = unwrap.update(cpl.angles.theta_m_rad, cpl.angles.theta_h_rad);
            let alpha = cpl.angles.alpha_rad;

            let reference = servo.reference(&scenario.alpha, t);
            let servo_nm = servo.torque_nm(&reference, alpha, alpha_rate, dt);
            let f_motor = d.motor.friction_nm(omega_m);
            let f_fork = d.fork.friction_nm(alpha_rate);
            let f_prop = d.propeller.friction_nm(omega_h);
            let f_bush = if o.bushing_load_friction {
                // μ·r_b·N: N the lever-arm load or the journal's contact load
                load_friction_nm(mu, r_b, radial_n, omega_h, w_eps)
            } else {
                0.0
            };
            let bearing = f_prop + f_bush;
            let hydro = self
                .propeller_load
                .as_ref()
                .map(|l| l.load_at(omega_h))
                .unwrap_or_default();
            let tau_motor = -cpl.propeller_torque + z1 * (motor.torque_nm(&d.motor) - f_motor);
            let tau_prop =
                cpl.propeller_torque - z3 * (bearing + scenario.load_torque_nm + hydro.torque_nm);
            let tau_fork = y2 * (servo_nm - f_fork) + z3 * bearing;

            let record = n % every == 0;
            let current_now = motor.current_a;
            let kinetic_j = if record { w.kinetic_energy_j() } else { 0.0 };
            let axis_error_rad = if record {
                z3.angle_between(s2.axis(DVec3::Z))
            } else {
                0.0
            };
            let radial_used = radial_n;
            let mut rate_next = alpha_rate;
            if n < n_steps {
                w.set_load(w.motor, tau_motor, -cpl.propeller_force);
                w.set_torque(w.fork, tau_fork);
                // the field's side force and the thrust along z3, both at O
                w.set_load(
                    w.propeller,
                    tau_prop,
                    cpl.propeller_force + z3 * hydro.thrust_n,
                );
                if let Some(c) = clock.as_mut() {
                    run.timing.model_s += c.elapsed().as_secs_f64();
                    *c = Instant::now();
                }
                w.step();
                if let Some(c) = clock.as_mut() {
                    run.timing.rapier_s += c.elapsed().as_secs_f64();
                    *c = Instant::now();
                }
                run.timing.steps += 1;
                let s3n: BodyState = w.state(w.propeller);
                let axis = (z3 + s3n.axis(DVec3::Z)).normalize();
                transverse_moment =
                    transverse(joint_moment(&s3, &s3n, inertia_h, tau_prop, dt), axis);
                joint_force = -(cpl.propeller_force + z3 * hydro.thrust_n);
                bushing_axis = axis;
                radial_n = match &journal {
                    Some(j) => {
                        let l = j.loads(
                            joint_force.to_array(),
                            transverse_moment.to_array(),
                            axis.to_array(),
                        );
                        edge_loads = [l.inner_n, l.outer_n];
                        l.contact_n
                    }
                    None => radial_load_n(transverse_moment, lever),
                };
                let s1n = w.state(w.motor);
                let s2n = w.state(w.fork);
                rate_next = s2n.angvel.dot(s2n.axis(DVec3::Y));
                alpha_accel = (rate_next - alpha_rate) / dt;
                motor.advance(
                    scenario.voltage.at(t + dt),
                    s1n.angvel.dot(s1n.axis(DVec3::Z)),
                    dt,
                    &d.motor,
                );
                (s1, s2, s3) = (s1n, s2n, s3n);
            }
            if record {
                run.series.samples.push(Sample {
                    t_s: t,
                    theta_m_rad: theta_m,
                    theta_h_rad: theta_h,
                    omega_m_rad_per_s: omega_m,
                    omega_h_rad_per_s: omega_h,
                    current_a: current_now,
                    alpha_rad: alpha,
                    motor_coupling_torque_nm: cpl.torques.motor_nm,
                    propeller_coupling_torque_nm: cpl.torques.propeller_nm,
                    servo_torque_nm: servo_nm,
                    servo_torque_eq11_nm: d.servo_torque_eq11_nm(alpha_accel, alpha_rate, omega_h),
                    bushing_radial_load_n: Some(radial_used),
                    bushing_friction_nm: Some(f_bush),
                    thrust_n: hydro.thrust_n,
                    thrust_axial_n: hydro.thrust_n * z3.z,
                    thrust_lateral_n: hydro.thrust_n * z3.x,
                    hydro_torque_nm: hydro.torque_nm,
                });
                run.diagnostics.push(Diagnostics {
                    t_s: t,
                    alpha_rate_rad_per_s: alpha_rate,
                    alpha_accel_rad_per_s2: alpha_accel,
                    kinetic_energy_j: kinetic_j,
                    magnetic_energy_j: law.energy_j(&cpl.angles),
                    transverse_moment_nm: transverse_moment.to_array(),
                    joint_force_n: joint_force.to_array(),
                    bushing_axis: bushing_axis.to_array(),
                    edge_loads_n: edge_loads,
                    coupling_transverse_nm: cpl.transverse_nm,
                    coupling_fork_moment_nm: cpl.fork_moment_nm,
                    servo_eq11_nm: d.servo_torque_eq11_nm(alpha_accel, alpha_rate, omega_h),
                    servo_work_j,
                    joint_axis_error_rad: axis_error_rad,
                });
            }
            if n < n_steps {
                servo_work_j += servo_nm * rate_next * dt;
            }
        }
        Ok(run)
    }
}

/// Unwraps the (−π, π] angles read from orientations into continuous angles.
struct Unwrapper {
    theta_m: f64,
    theta_h: f64,
    last: Option<(f64, f64)>,
}

impl Unwrapper {
    fn new(theta_m0: f64, theta_h0: f64) -> Self {
        Self {
            theta_m: theta_m0,
            theta_h: theta_h0,
            last: None,
        }
    }

    fn update(&mut self, wrapped_m: f64, wrapped_h: f64) -> (f64, f64) {
        if let Some((pm, ph)) = self.last {
            self.theta_m += wrap_pi(wrapped_m - pm);
            self.theta_h += wrap_pi(wrapped_h - ph);
        }
        self.last = Some((wrapped_m, wrapped_h));
        (self.theta_m, self.theta_h)
    }
}

fn check(t_s: f64, quantity: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value.abs() < 1e5 {
        Ok(())
    } else {
        Err(Error::Diverged {
            t_s,
            quantity,
            value,
        })
    }
}

impl Simulator for RigidModel {
    type Error = Error;

    fn simulate(
        &self,
        coupling: &dyn CouplingLaw,
        scenario: &Scenario,
    ) -> Result<TimeSeries, Error> {
        Ok(self.simulate_detailed(coupling, scenario)?.series)
    }
}
