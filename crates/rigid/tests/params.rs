//! The rigid model driven from hand-written parameters, without a design file: at steady state
//! at constant α (İ = 0 and constant speeds, averaged over one second) it obeys eq. 10, and the
//! motor's torque balances every friction on the drive train plus the load.
use rmct_core::drive::{
    DriveParams, ForkParams, Friction, MotorParams, PropellerParams, ServoParams,
};
use rmct_core::{DynamicModel, FemFit, Scenario};
use rmct_rigid::{BushingParams, RigidModel, RigidOptions, RigidParams};

const VOLTAGE_V: f64 = 6.44;
const LOAD_NM: f64 = 0.02;

fn friction(dry_nm: f64, viscous_nm_s_per_rad: f64) -> Friction {
    Friction {
        dry_nm,
        viscous_nm_s_per_rad,
        quadratic_nm_s2_per_rad2: 0.0,
        velocity_scale_rad_per_s: 0.05,
    }
}

/// A thruster like the prototype (geometry/chocron2014.toml, rounded), with a dry-contact
/// bushing coefficient.
fn params() -> RigidParams {
    RigidParams {
        drive: DriveParams {
            motor: MotorParams {
                resistance_ohm: 1.53,
                inductance_h: 1.0e-3,
                torque_constant_nm_per_a: 0.06,
                inertia_kg_m2: 8.7e-4,
                friction: friction(0.010, 1.2e-4),
            },
            propeller: PropellerParams {
                inertia_z_kg_m2: 2.15e-5,
                inertia_x_kg_m2: 1.6e-5,
                friction: friction(0.006, 8.0e-5),
            },
            fork: ForkParams {
                inertia_y_kg_m2: 4.0e-5,
                friction: friction(0.005, 1.0e-4),
            },
        },
        servo: ServoParams {
            max_torque_nm: 0.40,
            max_speed_rad_per_s: 316f64.to_radians(),
            bandwidth_hz: 10.0,
        },
        bushing: BushingParams {
            radius_m: 3.0e-3,
            lever_arm_m: 0.020,
            friction_coefficient: 0.3,
            journal: None,
        },
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn steady_state_from_hand_written_parameters_balances_the_drive() {
    for alpha_deg in [0.0f64, 20.0] {
        steady_balance(alpha_deg.to_radians());
    }
}

/// At α the FEM fit's paper projection gives T_h = −T_m·cos α (eq. 13), so the motor carries
/// λ·I = Γ_Fm + (Γ_Fh + Γ_B + Γ_load)/cos α; the bushing's load friction Γ_B is not zero
/// there (the field's moment across z3 loads the bushing).
fn steady_balance(alpha_rad: f64) {
    let p = params();
    let (m, h) = (&p.drive.motor, &p.drive.propeller);
    // start near the steady state so that 2 s settle it (τ0 ≈ 0.35 s)
    let mut sc = Scenario::step(VOLTAGE_V, alpha_rad, 3.0);
    sc.load_torque_nm = LOAD_NM;
    sc.initial.omega_m_rad_per_s = 85.0;
    sc.initial.omega_h_rad_per_s = 85.0;
    sc.initial.current_a = (VOLTAGE_V - m.torque_constant_nm_per_a * 85.0) / m.resistance_ohm;
    let model = RigidModel::from_params(p, RigidOptions::default()).unwrap();
    let ts = model
        .simulate_detailed(&FemFit::default(), &sc)
        .unwrap()
        .series;
    let (t0, t1) = (2.0, 3.0);
    let w_m = ts.mean(t0, t1, |s| s.omega_m_rad_per_s);
    let w_h = ts.mean(t0, t1, |s| s.omega_h_rad_per_s);
    let i = ts.mean(t0, t1, |s| s.current_a);
    let bushing = ts.mean(t0, t1, |s| s.bushing_friction_nm.unwrap());
    assert!(w_m > 50.0, "the motor runs: {w_m} rad/s");
    assert!(rel(w_h, w_m) < 1e-5, "synchronous: {w_h} vs {w_m}");
    // eq. 10 with İ = 0: U = R·I + λ·ω_m
    let u = m.resistance_ohm * i + m.torque_constant_nm_per_a * w_m;
    assert!(rel(u, VOLTAGE_V) < 1e-6, "U = {u}");
    assert_eq!(bushing > 1e-6, alpha_rad > 0.0, "Γ_B = {bushing}");
    // eqs. 12 + 13 with constant speeds. To 1e-4: the coupling torque follows the
    // orientations, the frictions the angular velocities, and the two agree to ~1e-5 of the
    // speed at this step (the reduced model balances to 1e-7)
    let propeller_side = h.friction_nm(w_h) + bushing + LOAD_NM;
    let motor_side = m.friction_nm(w_m) + propeller_side / alpha_rad.cos();
    assert!(
        rel(m.torque_nm(i), motor_side) < 1e-4,
        "α {alpha_rad}: λI {} vs {motor_side}",
        m.torque_nm(i)
    );
    // the coupling carries the propeller side: T_h = Γ_Fh + Γ_B + Γ_load (measured: 1.1e-4)
    let t_h = ts.mean(t0, t1, |s| s.propeller_coupling_torque_nm);
    assert!(
        rel(t_h, propeller_side) < 1e-3,
        "α {alpha_rad}: T_h {t_h} vs {propeller_side} (bushing {bushing})"
    );
}

#[test]
fn hand_written_parameters_are_checked_and_named() {
    let mut p = params();
    p.bushing.lever_arm_m = -0.02;
    let e = RigidModel::from_params(p, RigidOptions::default()).unwrap_err();
    assert!(e.to_string().contains("bushing.lever_arm_m"), "{e}");
    let mut p = params();
    p.servo.bandwidth_hz = f64::INFINITY;
    let e = RigidModel::from_params(p, RigidOptions::default()).unwrap_err();
    assert!(e.to_string().contains("servo.bandwidth_hz"), "{e}");
}
