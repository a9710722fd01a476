//! Servo torque for an α step 0 → 30° at the servo's speed limit with the propeller spinning,
//! against eq. 11 evaluated on the same trajectory (α̈, α̇, ω_h of the rigid run).
//!
//! Newton about y0 for fork + propeller gives τ_s = I_y23·α̈ + Γ_Ff(α̇) − T_α (the field's fork
//! torque, the magnetic holding torque): a symmetric rotor's gyroscopic moment I_z3·ω_h·α̇ acts about x2 — the paper
//! says so itself after eq. 11 ("applied to the revolute joint bearing (along x2)") — so the
//! rigid servo torque lacks eq. 11's term α̇·ω_h·(I_x3 − I_z3) and the bushing carries it.
use crate::common::{design, from_steady};
use rmct_core::drive::DriveParams;
use rmct_core::AlphaProfile;
use rmct_rigid::{RigidModel, RigidOptions, RigidRun};

fn alpha_step_run() -> RigidRun {
    let d = design();
    let mut sc = from_steady(0.0, 0.5);
    sc.alpha = AlphaProfile::servo_move(0.0, 30f64.to_radians(), 0.1, &d.servo);
    sc.sample_interval_s = 1e-4;
    RigidModel::new(
        &d,
        RigidOptions {
            bushing_load_friction: false,
            ..RigidOptions::default()
        },
    )
    .unwrap()
    .simulate_detailed(&d.fem_fit_law(), &sc)
    .unwrap()
}

#[test]
fn servo_torque_is_newton_about_y0_and_eq11_minus_its_gyroscopic_term() {
    let d = design();
    let drive = DriveParams::from_design(&d);
    let run = alpha_step_run();
    let gyro_coeff = d.propeller.inertia_x_kg_m2.value - d.propeller.inertia_z_kg_m2.value;
    let mut peak_rigid: f64 = 0.0;
    let mut peak_eq11: f64 = 0.0;
    let mut peak_gyro: f64 = 0.0;
    for (s, g) in run.series.samples.iter().zip(&run.diagnostics) {
        let (acc, rate) = (g.alpha_accel_rad_per_s2, g.alpha_rate_rad_per_s);
        let newton = d.fork.inertia_y_kg_m2.value * acc + drive.fork.friction_nm(rate)
            - g.coupling_fork_moment_nm;
        let eq11 = drive.servo_torque_eq11_nm(acc, rate, s.omega_h_rad_per_s);
        assert_eq!(eq11, g.servo_eq11_nm);
        // rigid = eq. 11 without its gyroscopic term (to the joints' PGS residual, 1 % of peak)
        let gyro = rate * s.omega_h_rad_per_s * gyro_coeff;
        assert!((s.servo_torque_nm - newton).abs() < 2e-4, "t {}", s.t_s);
        assert!(
            (s.servo_torque_nm - (eq11 - gyro - g.coupling_fork_moment_nm)).abs() < 2e-4,
            "t {}",
            s.t_s
        );
        peak_rigid = peak_rigid.max(s.servo_torque_nm.abs());
        peak_eq11 = peak_eq11.max(eq11.abs());
        peak_gyro = peak_gyro.max(gyro.abs());
    }
    // eq. 11 has neither the holding torque nor the right gyroscopic axis: it reads lower
    assert!(
        peak_rigid > peak_eq11 + 0.5 * peak_gyro,
        "{peak_rigid} {peak_eq11}"
    );
    // Futaba S3003 at 6 V: 0.40 N.m, never saturated, with a margin of more than 10x
    assert!(
        peak_rigid < 0.1 * d.servo.max_torque_nm.value,
        "{peak_rigid}"
    );
}

#[test]
fn servo_reaches_and_holds_30_deg() {
    let run = alpha_step_run();
    let last = run.series.last().unwrap();
    // the position loop (10 Hz) settles within 0.5 deg against the field's pull, 0.29 s after
    // the 0.11 s move
    assert!((last.alpha_rad.to_degrees() - 30.0).abs() < 0.5);
    let before = &run.series.samples[900];
    assert!(before.alpha_rad.abs() < 1e-6);
}
