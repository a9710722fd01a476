//! The reduced model driven from hand-written parameters, without a design file: at steady
//! state (İ = ω̇ = 0) it obeys eqs. 10, 12 and 13, and its speed is the root of the algebraic
//! balance those equations reduce to, found independently by bisection.
use rmct_core::drive::{ForkParams, Friction, MotorParams, PropellerParams};
use rmct_core::{DynamicModel, FemFit, Scenario};
use rmct_reduced::{ReducedModel, ReducedOptions, ReducedParams};

const VOLTAGE_V: f64 = 6.44;
const LOAD_NM: f64 = 0.02;

fn friction(dry_nm: f64, viscous_nm_s_per_rad: f64, quadratic_nm_s2_per_rad2: f64) -> Friction {
    Friction {
        dry_nm,
        viscous_nm_s_per_rad,
        quadratic_nm_s2_per_rad2,
        velocity_scale_rad_per_s: 0.05,
    }
}

/// A drive like the prototype's (geometry/chocron2014.toml, rounded), with a small fluid drag.
fn params() -> ReducedParams {
    ReducedParams {
        motor: MotorParams {
            resistance_ohm: 1.53,
            inductance_h: 1.0e-3,
            torque_constant_nm_per_a: 0.06,
            inertia_kg_m2: 8.7e-4,
            friction: friction(0.010, 1.2e-4, 0.0),
        },
        propeller: PropellerParams {
            inertia_z_kg_m2: 2.15e-5,
            inertia_x_kg_m2: 1.6e-5,
            friction: friction(0.006, 8.0e-5, 1.0e-7),
        },
        fork: ForkParams {
            inertia_y_kg_m2: 4.0e-5,
            friction: friction(0.005, 1.0e-4, 0.0),
        },
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn steady_state_from_hand_written_parameters_balances_eqs_10_12_13() {
    let p = params();
    let (m, h) = (&p.motor, &p.propeller);
    let mut sc = Scenario::step(VOLTAGE_V, 0.0, 8.0);
    sc.sample_interval_s = 1e-2;
    sc.load_torque_nm = LOAD_NM;
    let model = ReducedModel::from_params(p, ReducedOptions::default()).unwrap();
    let ts = model.run(&FemFit::default(), &sc).unwrap().series;
    let s = *ts.samples.last().unwrap();
    let (w_m, w_h, i) = (s.omega_m_rad_per_s, s.omega_h_rad_per_s, s.current_a);
    assert!(w_m > 50.0, "the motor runs: {w_m} rad/s");
    assert!(rel(w_h, w_m) < 1e-9, "synchronous: {w_h} vs {w_m}");
    // eq. 10 with İ = 0: U = R·I + λ·ω_m
    let u = m.resistance_ohm * i + m.torque_constant_nm_per_a * w_m;
    assert!(rel(u, VOLTAGE_V) < 1e-7, "U = {u}");
    // eq. 13 with ω̇_h = 0: the coupling carries the propeller's friction and the load
    let carried = h.friction_nm(w_h) + LOAD_NM;
    assert!(
        rel(s.propeller_coupling_torque_nm, carried) < 1e-7,
        "T_h = {} vs {carried}",
        s.propeller_coupling_torque_nm
    );
    // eq. 12 with ω̇_m = 0: λ·I = Γ_Fm(ω_m) − T_m
    let driving = m.friction_nm(w_m) - s.motor_coupling_torque_nm;
    assert!(
        rel(m.torque_nm(i), driving) < 1e-7,
        "λI {} vs {driving}",
        m.torque_nm(i)
    );
    // the speed is the root of λ(U − λω)/R = Γ_Fm(ω) + Γ_Fh(ω) + Γ_load (module doc)
    let f = |w: f64| {
        m.torque_constant_nm_per_a * (VOLTAGE_V - m.torque_constant_nm_per_a * w) / m.resistance_ohm
            - m.friction_nm(w)
            - h.friction_nm(w)
            - LOAD_NM
    };
    let (mut a, mut b) = (0.0, VOLTAGE_V / m.torque_constant_nm_per_a);
    for _ in 0..100 {
        let c = 0.5 * (a + b);
        if f(c) > 0.0 {
            a = c
        } else {
            b = c
        }
    }
    assert!(rel(w_m, 0.5 * (a + b)) < 1e-7, "{w_m} vs {}", 0.5 * (a + b));
}

#[test]
fn a_design_and_its_parameters_run_identically() {
    let d = rmct_core::Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml"))
        .unwrap();
    let sc = Scenario::step(VOLTAGE_V, 0.3, 0.5);
    let law = d.fem_fit_law();
    let from_design = ReducedModel::new(&d, ReducedOptions::default()).unwrap();
    let from_params =
        ReducedModel::from_params(ReducedParams::from_design(&d), ReducedOptions::default())
            .unwrap();
    assert_eq!(from_design, from_params);
    assert_eq!(
        from_design.run(&law, &sc).unwrap(),
        from_params.run(&law, &sc).unwrap()
    );
}

#[test]
fn hand_written_parameters_are_checked_and_named() {
    let mut p = params();
    p.motor.inductance_h = 0.0;
    let e = ReducedModel::from_params(p, ReducedOptions::default()).unwrap_err();
    assert!(e.to_string().contains("motor.inductance_h"), "{e}");
    let mut p = params();
    p.propeller.friction.viscous_nm_s_per_rad = f64::NAN;
    let e = ReducedModel::from_params(p, ReducedOptions::default()).unwrap_err();
    assert!(
        e.to_string()
            .contains("propeller.viscous_friction_nm_s_per_rad"),
        "{e}"
    );
}
