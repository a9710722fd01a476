//! The bushing's radial load from Newton–Euler on the propeller against the analytic joint
//! moment M_⊥ = I_z3·ω_h·α̇·x2 + I_x3·α̈·y2 − (c·x2 + T_α·y2), with c, T_α the coupling's
//! components across z3 (gyroscopic and tilting terms only while α moves); and the load-friction switch.
use crate::common::{design as prototype, from_steady, lever_arm, ForkPull};
use rmct_core::{AlphaProfile, CouplingLaw};
use rmct_rigid::bodies::DVec3;
use rmct_rigid::{RigidModel, RigidOptions, RigidRun};

/// The lever-arm bushing (the prototype without its journal keys).
fn design() -> rmct_core::Design {
    lever_arm(prototype())
}

fn run(alpha: AlphaProfile, duration_s: f64, load_friction: bool) -> RigidRun {
    run_with(&design().fem_fit_law(), alpha, duration_s, load_friction)
}

fn run_with(
    law: &dyn CouplingLaw,
    alpha: AlphaProfile,
    duration_s: f64,
    load_friction: bool,
) -> RigidRun {
    run_design(&design(), law, alpha, duration_s, load_friction)
}

fn run_design(
    d: &rmct_core::Design,
    law: &dyn CouplingLaw,
    alpha: AlphaProfile,
    duration_s: f64,
    load_friction: bool,
) -> RigidRun {
    let mut sc = from_steady(0.0, duration_s);
    sc.alpha = alpha;
    sc.sample_interval_s = 1e-4;
    RigidModel::new(
        d,
        RigidOptions {
            bushing_load_friction: load_friction,
            ..RigidOptions::default()
        },
    )
    .unwrap()
    .simulate_detailed(law, &sc)
    .unwrap()
}

/// Largest |M_⊥(Newton–Euler) − M_⊥(analytic)| relative to the largest |M_⊥|.
fn worst_moment_error(run: &RigidRun, d: &rmct_core::Design) -> f64 {
    let (ix, iz) = (
        d.propeller.inertia_x_kg_m2.value,
        d.propeller.inertia_z_kg_m2.value,
    );
    let (mut worst, mut peak): (f64, f64) = (0.0, 0.0);
    for (s, g) in run.series.samples.iter().zip(&run.diagnostics).skip(1) {
        let a = s.alpha_rad;
        let x2 = DVec3::new(a.cos(), 0.0, -a.sin());
        let expect = x2
            * (iz * s.omega_h_rad_per_s * g.alpha_rate_rad_per_s - g.coupling_transverse_nm)
            + DVec3::Y * (ix * g.alpha_accel_rad_per_s2 - g.coupling_fork_moment_nm);
        let got = DVec3::from_array(g.transverse_moment_nm);
        worst = worst.max((got - expect).length());
        peak = peak.max(expect.length());
    }
    worst / peak
}

#[test]
fn newton_euler_load_matches_coupling_and_gyroscopic_moments() {
    let d = design();
    // constant 30 deg: the joint carries the coupling's transverse component only
    let steady = run(
        AlphaProfile::Constant {
            alpha_rad: 30f64.to_radians(),
        },
        0.2,
        true,
    );
    let e = worst_moment_error(&steady, &d);
    assert!(e < 0.01, "{e}");
    let g = steady.diagnostics.last().unwrap();
    let s = steady.series.last().unwrap();
    let ix = d.propeller.inertia_x_kg_m2.value;
    let radial = |g: &rmct_rigid::Diagnostics| {
        g.coupling_transverse_nm
            .hypot(ix * g.alpha_accel_rad_per_s2 - g.coupling_fork_moment_nm)
            / d.bushing.lever_arm_m.value
    };
    let f = radial(g);
    // the sample's load is the previous step's reaction (a one-step lag under the ripple)
    assert!(
        (s.bushing_radial_load_n.unwrap() - f).abs() < 0.02 * f,
        "{} vs {f}",
        s.bushing_radial_load_n.unwrap()
    );
    // a FEM-sized fork torque (0.108 N.m at 30 deg) is carried by the joint and loads the
    // bushing: the same balance, now dominated by T_alpha (> 5 N over the 20 mm lever arm)
    let pulled = run_with(
        &ForkPull {
            inner: d.fem_fit_law(),
            k_nm: 0.25,
        },
        AlphaProfile::Constant {
            alpha_rad: 30f64.to_radians(),
        },
        0.2,
        false,
    );
    let e = worst_moment_error(&pulled, &d);
    assert!(e < 0.01, "{e}");
    let (g, s) = (
        pulled.diagnostics.last().unwrap(),
        pulled.series.last().unwrap(),
    );
    assert!((s.bushing_radial_load_n.unwrap() - radial(g)).abs() < 0.01 * radial(g));
    assert!(s.bushing_radial_load_n.unwrap() > 5.0);
    // a servo move at full speed with the propeller spinning adds I_z3.w_h.alpha_rate
    let mv = run(
        AlphaProfile::Move {
            from_rad: 0.0,
            to_rad: 30f64.to_radians(),
            start_s: 0.02,
            max_rate_rad_per_s: d.servo.max_speed_deg_per_s.value.to_radians(),
            max_accel_rad_per_s2: d.servo.max_accel_deg_per_s2.value.to_radians(),
        },
        0.15,
        true,
    );
    assert!(
        worst_moment_error(&mv, &d) < 0.02,
        "{}",
        worst_moment_error(&mv, &d)
    );
}

#[test]
fn load_friction_switch_and_alpha_zero() {
    let d = design();
    let alpha = AlphaProfile::Constant {
        alpha_rad: 30f64.to_radians(),
    };
    let off = run(alpha.clone(), 0.05, false);
    let on = run(alpha, 0.05, true);
    let (so, sn) = (off.series.last().unwrap(), on.series.last().unwrap());
    assert_eq!(so.bushing_friction_nm, Some(0.0));
    assert!(so.bushing_radial_load_n.unwrap() > 0.1);
    let expect = d.bushing.friction_coefficient.value
        * d.bushing.radius_m.value
        * sn.bushing_radial_load_n.unwrap()
        * (sn.omega_h_rad_per_s / d.friction.velocity_scale_rad_per_s.value).tanh();
    assert!((sn.bushing_friction_nm.unwrap() - expect).abs() < 1e-12);
    // at alpha = 0 the coupling torque lies along z3: no radial load
    let zero = run(AlphaProfile::Constant { alpha_rad: 0.0 }, 0.05, true);
    let max_load = zero
        .series
        .samples
        .iter()
        .map(|s| s.bushing_radial_load_n.unwrap())
        .fold(0.0, f64::max);
    assert!(max_load < 1e-6, "{max_load}");
}

/// The journal's two edge loads (`[bushing] length_m`, the prototype's 10 mm sleeve) carry the
/// joint reaction exactly: at every step F₁ + F₂ equals the joint force across z3 and
/// s₁·z3 × F₁ + s₂·z3 × F₂ the joint moment across z3 (statics of the shaft, to 1e-9).
#[test]
fn journal_edge_loads_balance_the_joint_reaction() {
    let d = prototype();
    let j = d
        .bushing
        .journal()
        .expect("the prototype's design has a journal");
    let (s1, s2) = j.ends_m();
    let pulled = run_design(
        &d,
        &ForkPull {
            inner: d.fem_fit_law(),
            k_nm: 0.25,
        },
        AlphaProfile::Constant {
            alpha_rad: 30f64.to_radians(),
        },
        0.05,
        true,
    );
    let across = |v: DVec3, z: DVec3| v - z * v.dot(z);
    let mut checked = 0;
    for g in pulled.diagnostics.iter().skip(1) {
        let z = DVec3::from_array(g.bushing_axis);
        let [f1, f2] = g.edge_loads_n.map(DVec3::from_array);
        let force = across(DVec3::from_array(g.joint_force_n), z);
        let moment = across(DVec3::from_array(g.transverse_moment_nm), z);
        assert!((f1 + f2 - force).length() < 1e-9, "{f1} {f2} {force}");
        let m = (z * s1).cross(f1) + (z * s2).cross(f2);
        assert!((m - moment).length() < 1e-9, "{m} {moment}");
        checked += 1;
    }
    // the moment dominates: the contact load is about 2|M|/L_b, far above |M|/lever arm
    let g = pulled.diagnostics.last().unwrap();
    let m = DVec3::from_array(g.transverse_moment_nm).length();
    let contact = pulled.series.last().unwrap().bushing_radial_load_n.unwrap();
    assert!(contact > 1.5 * m / j.length_m, "{contact} {m}");
    assert!(checked > 100);
}
