//! The field's whole load in the rigid model: the servo holds the fork torque T_α,
//! the bushing carries the field's moment and the gyroscopic moment, and the rigid servo torque
//! agrees with the reduced model's τ_s = I_y23·α̈ + Γ_Ff − T_α.
use crate::common::{
    design, frictionless, from_steady, lever_arm, servo_move, ForkPull, NoField, RPM,
};
use rmct_core::{AlphaProfile, CouplingLaw, FemFit, Scenario, Simulator};
use rmct_reduced::{ReducedModel, ReducedOptions};
use rmct_rigid::{RigidModel, RigidOptions, RigidRun};

fn fem_sized() -> ForkPull<FemFit> {
    ForkPull {
        inner: design().fem_fit_law(),
        k_nm: 0.25,
    }
}

/// Rigid run without the bushing's load friction (the reduced model has none: the two then
/// run the same physics; with μ·F friction the propeller would slow and the twist change T_α).
fn rigid_run(law: &dyn CouplingLaw, sc: &Scenario) -> RigidRun {
    rigid_run_of(&design(), law, sc)
}

fn rigid_run_of(d: &rmct_core::Design, law: &dyn CouplingLaw, sc: &Scenario) -> RigidRun {
    RigidModel::new(
        d,
        RigidOptions {
            bushing_load_friction: false,
            ..RigidOptions::default()
        },
    )
    .unwrap()
    .simulate_detailed(law, sc)
    .unwrap()
}

/// Mean of the servo torque and of the law's T_α (as applied) over [t0, t1].
fn hold_means(run: &RigidRun, t0: f64, t1: f64) -> (f64, f64) {
    let servo = run.series.mean(t0, t1, |s| s.servo_torque_nm);
    let (mut sum, mut n) = (0.0, 0);
    for g in run
        .diagnostics
        .iter()
        .filter(|g| g.t_s >= t0 && g.t_s <= t1)
    {
        sum += g.coupling_fork_moment_nm;
        n += 1;
    }
    (servo, sum / n as f64)
}

#[test]
fn at_constant_30_deg_the_servo_holds_the_fork_torque() {
    for (name, law) in [
        (
            "fem-fit",
            Box::new(design().fem_fit_law()) as Box<dyn CouplingLaw>,
        ),
        ("fem-sized", Box::new(fem_sized())),
    ] {
        let run = rigid_run(law.as_ref(), &from_steady(30.0, 1.0));
        let (servo, t_alpha) = hold_means(&run, 0.5, 1.0);
        eprintln!("{name}: servo {servo:.5} N.m, -T_alpha {:.5} N.m", -t_alpha);
        assert!(t_alpha < 0.0, "{name}: the field pulls toward alpha = 0");
        assert!(
            ((servo + t_alpha) / t_alpha).abs() < 0.02,
            "{name}: servo {servo} vs T_alpha {t_alpha}"
        );
        // the fork stays at 30 deg (the integral action rejects the pull)
        let a = run.series.last().unwrap().alpha_rad.to_degrees();
        assert!((a - 30.0).abs() < 0.05, "{name}: {a}");
    }
}

#[test]
fn at_alpha_0_the_servo_torque_is_zero() {
    let run = rigid_run(&fem_sized(), &from_steady(0.0, 0.5));
    let worst = run
        .series
        .samples
        .iter()
        .map(|s| s.servo_torque_nm.abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
}

/// The α move 0 → 30° at 316 °/s with the propeller at 885 r/min: rigid (PID servo, actual
/// trajectory) and reduced (perfect servo on the profile) servo torques. With a FEM-sized fork
/// torque the holding torque dominates and the peaks agree within 10 %. With the FEM fit's own,
/// small T_α (mean −0.024 N·m at 30°) a ±35 % ripple of T_α at N·ω_h (59 Hz) dominates the peak:
/// the perfect servo delivers it, the 10 Hz position loop cannot and the fork's inertia absorbs
/// it, so the rigid peak reads ≈ 10 % lower (bound 12 %); the holds agree either way.
#[test]
fn alpha_move_servo_torque_agrees_with_the_reduced_model() {
    let d = design();
    for (name, law, peak_bound) in [
        (
            "fem-fit",
            Box::new(d.fem_fit_law()) as Box<dyn CouplingLaw>,
            0.12,
        ),
        ("fem-sized", Box::new(fem_sized()), 0.10),
    ] {
        let mut sc = from_steady(0.0, 0.6);
        sc.alpha = servo_move(&d, 0.0, 30.0, 0.1);
        sc.sample_interval_s = 1e-4;
        let rigid = rigid_run(law.as_ref(), &sc);
        let reduced = ReducedModel::new(&d, ReducedOptions::default())
            .unwrap()
            .simulate(law.as_ref(), &sc)
            .unwrap();
        let peak = |ts: &rmct_core::TimeSeries| {
            ts.samples
                .iter()
                .map(|s| s.servo_torque_nm.abs())
                .fold(0.0, f64::max)
        };
        let (pr, pm) = (peak(&rigid.series), peak(&reduced));
        let hold_r = rigid.series.mean(0.4, 0.6, |s| s.servo_torque_nm);
        let hold_m = reduced.mean(0.4, 0.6, |s| s.servo_torque_nm);
        eprintln!(
            "{name}: peak rigid {pr:.5} reduced {pm:.5} N.m ({:+.3}); hold rigid {hold_r:.5} \
             reduced {hold_m:.5} N.m ({:+.4})",
            (pr - pm) / pm,
            (hold_r - hold_m) / hold_m
        );
        assert!(
            ((pr - pm) / pm).abs() < peak_bound,
            "{name}: peak {pr} vs {pm}"
        );
        assert!(
            ((hold_r - hold_m) / hold_m).abs() < 0.02,
            "{name}: hold {hold_r} vs {hold_m}"
        );
        let w = reduced.mean(0.4, 0.6, |s| s.omega_h_rad_per_s) * RPM;
        assert!(w > 800.0, "{name}: propeller at {w} r/min");
    }
}

/// Field off, no friction, propeller spinning at ω_h: during the constant-rate part of a move
/// the joint must turn the propeller's angular momentum, M = I_z3·ω_h·α̇ about x2, so the bushing
/// load is I_z3·ω_h·α̇ / lever arm.
#[test]
fn gyroscopic_moment_is_in_the_bushing_load() {
    let d = lever_arm(frictionless(design()));
    let mut sc = Scenario::step(0.0, 0.0, 0.4);
    sc.initial.omega_m_rad_per_s = 0.0;
    sc.initial.omega_h_rad_per_s = 885.0 / RPM;
    sc.alpha = AlphaProfile::Move {
        from_rad: (-40f64).to_radians(),
        to_rad: 40f64.to_radians(),
        start_s: 0.05,
        max_rate_rad_per_s: d.servo.max_speed_deg_per_s.value.to_radians(),
        max_accel_rad_per_s2: d.servo.max_accel_deg_per_s2.value.to_radians(),
    };
    sc.initial.theta_h_rad = 0.0;
    sc.sample_interval_s = 1e-4;
    let run = RigidModel::new(
        &d,
        RigidOptions {
            motor_open_circuit: true,
            ..RigidOptions::default()
        },
    )
    .unwrap()
    .simulate_detailed(&NoField, &sc)
    .unwrap();
    let (i_z3, lever) = (
        d.propeller.inertia_z_kg_m2.value,
        d.bushing.lever_arm_m.value,
    );
    let rate = d.servo.max_speed_deg_per_s.value.to_radians();
    let mut checked = 0;
    for (s, g) in run.series.samples.iter().zip(&run.diagnostics) {
        // the cruise at full rate, away from its ends (PID settling on the rate)
        if (g.alpha_rate_rad_per_s - rate).abs() > 1e-3 * rate
            || g.alpha_accel_rad_per_s2.abs() > 1.0
        {
            continue;
        }
        let closed = i_z3 * s.omega_h_rad_per_s * g.alpha_rate_rad_per_s / lever;
        let f = s.bushing_radial_load_n.unwrap();
        assert!(
            ((f - closed) / closed).abs() < 0.01,
            "t {}: {f} vs {closed}",
            s.t_s
        );
        checked += 1;
    }
    assert!(checked > 500, "{checked}");
}

/// A law with a side force on the rotor (as an eccentric coupling would have).
#[derive(Debug)]
struct SidePull(FemFit, [f64; 3]);

impl CouplingLaw for SidePull {
    fn name(&self) -> &str {
        "side-pull"
    }
    fn pole_count(&self) -> u32 {
        self.0.pole_count()
    }
    fn torques(&self, s: &rmct_core::AngleState) -> rmct_core::CouplingTorques {
        rmct_core::CouplingTorques {
            rotor_force_n: self.1,
            ..self.0.torques(s)
        }
    }
    fn energy_j(&self, s: &rmct_core::AngleState) -> f64 {
        self.0.energy_j(s)
    }
    fn energy_consistent(&self) -> bool {
        self.0.energy_consistent()
    }
}

/// The side force is applied at the rotor's centre O (reaction on the motor, also at O): the
/// joints hold it, it has no moment about O, so the rotation, the servo torque and the bushing
/// load of the lever-arm bushing (a moment over the lever arm) are those without it. (The
/// journal, the shaft's only transverse support, carries the force as F/2 at each edge:
/// `bushing::journal_edge_loads_balance_the_joint_reaction`.) (That the force reaches the bodies
/// is the unit test `coupling::tests::the_rotor_force_is_applied_in_world_axes`.)
#[test]
fn side_force_at_the_rotor_centre_is_held_by_the_joints_without_moment() {
    let d = lever_arm(design());
    let sc = from_steady(30.0, 0.5);
    let plain = rigid_run_of(&d, &d.fem_fit_law(), &sc);
    let pulled = rigid_run_of(&d, &SidePull(d.fem_fit_law(), [3.0, -2.0, 4.0]), &sc);
    let w = |r: &RigidRun| r.series.mean(0.25, 0.5, |s| s.omega_h_rad_per_s);
    let f = |r: &RigidRun| {
        r.series
            .mean(0.25, 0.5, |s| s.bushing_radial_load_n.unwrap())
    };
    let servo = |r: &RigidRun| r.series.mean(0.25, 0.5, |s| s.servo_torque_nm);
    assert!(((w(&pulled) - w(&plain)) / w(&plain)).abs() < 1e-6);
    assert!(
        ((f(&pulled) - f(&plain)) / f(&plain)).abs() < 0.01,
        "{} vs {}",
        f(&pulled),
        f(&plain)
    );
    assert!(((servo(&pulled) - servo(&plain)) / servo(&plain)).abs() < 0.01);
}
