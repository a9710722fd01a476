//! The propeller in water: the open-water load in both dynamic models, the closed
//! form of the steady state, slip detection, and the thrust vector.
//!
//! Prototype design (geometry/chocron2014.toml, FEM-fit law eq. 15: pull-out 0.23 N·m at
//! δ_po = π/8 at α = 0) with a B4-70, P/D = 1.0 propeller of diameter D at bollard (V_a = 0).

use rmct_core::drive::DriveParams;
use rmct_core::slip::detect_slip;
use rmct_core::{Design, DynamicModel, Projection, PropellerLoad, Scenario, Simulator};
use rmct_hydro::operating::{max_speed_before_slip, steady_state};
use rmct_hydro::{BSeries, OpenWaterCurves, OpenWaterPropeller};
use rmct_reduced::{ReducedModel, ReducedOptions};
use rmct_rigid::{RigidModel, RigidOptions};
use std::f64::consts::PI;
use std::sync::Arc;

const DESIGN: &str = include_str!("../geometry/chocron2014.toml");

fn design() -> Design {
    Design::from_toml_str(DESIGN).unwrap()
}

fn b4_70(d_m: f64) -> Arc<OpenWaterPropeller> {
    Arc::new(OpenWaterPropeller::new(
        OpenWaterCurves::BSeries {
            series: BSeries::new(4, 1.0, 0.7),
            viscosity_m2_per_s: None,
        },
        d_m,
        1025.0,
        0.0,
    ))
}

/// Pull-out torque of the prototype's FEM fit at α = 0 [N·m] and its twist [rad].
const PULL_OUT_NM: f64 = 0.23;
const PULL_OUT_TWIST: f64 = PI / 8.0;

fn reduced(d: &Design, load: Arc<OpenWaterPropeller>) -> ReducedModel {
    ReducedModel::new(d, ReducedOptions::default())
        .unwrap()
        .with_propeller_load(load)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn steady_torque_balance_and_d5_response_match_the_closed_form() {
    let d = design();
    let law = d.fem_fit_law();
    let lam = d.motor.torque_constant_nm_per_a.value;
    let mut speeds = Vec::new();
    for d_mm in [40.0, 60.0, 80.0] {
        let p = b4_70(d_mm * 1e-3);
        let ts = reduced(&d, p.clone())
            .run(&law, &Scenario::step(6.44, 0.0, 6.0))
            .unwrap()
            .series;
        let s = *ts.last().unwrap();
        let w = s.omega_h_rad_per_s;
        let q = p.load_at(w).torque_nm;
        // λ·I = Γ_Fm + Γ_Fh + Q at the end of the run (eqs. 12–13 at steady state)
        let drive = DriveParams::from_design(&d);
        let rhs = drive.motor.friction_nm(s.omega_m_rad_per_s) + drive.propeller.friction_nm(w) + q;
        let balance = rel(lam * s.current_a, rhs);
        assert!(
            balance < 1e-6,
            "D {d_mm} mm: λI {} vs {rhs}: {balance:e}",
            lam * s.current_a
        );
        assert!((s.hydro_torque_nm - q).abs() < 1e-15);
        // speed and current as the closed form gives them for this D
        let cf = steady_state(&d, Some(p.as_ref()), 0.0, Projection::Paper, 0.0, 6.44).unwrap();
        let (ew, ei) = (rel(w, cf.omega_rad_per_s), rel(s.current_a, cf.current_a));
        eprintln!(
            "D {d_mm} mm: ω {w:.6} rad/s (closed form {:.6}), I {:.6} A ({:.6}), Q {q:.6} N·m, T {:.4} N, balance {balance:.1e}",
            cf.omega_rad_per_s, s.current_a, cf.current_a, s.thrust_n
        );
        assert!(ew < 1e-6 && ei < 1e-6, "D {d_mm}: {ew:e} {ei:e}");
        speeds.push(w);
    }
    // a bigger propeller (Q ∝ D⁵ at a given speed) turns slower
    assert!(speeds[0] > speeds[1] && speeds[1] > speeds[2], "{speeds:?}");
}

/// Diameter [m] at which the closed-form steady state at `voltage_v`, α = 0, puts
/// `torque_nm` on the coupling (bisection; the steady load grows with D).
fn diameter_for_coupling_torque(d: &Design, voltage_v: f64, torque_nm: f64) -> f64 {
    let (mut a, mut b) = (0.01, 0.5);
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        let s = steady_state(
            d,
            Some(b4_70(m).as_ref()),
            0.0,
            Projection::Paper,
            0.0,
            voltage_v,
        )
        .unwrap();
        if s.coupling_torque_nm < torque_nm {
            a = m
        } else {
            b = m
        }
    }
    0.5 * (a + b)
}

#[test]
fn a_load_above_pull_out_slips_and_one_10_percent_below_does_not() {
    let d = design();
    let law = d.fem_fit_law();
    // the coupling's small-signal period 2π·√(I_z3/K), K = A·N²/2 = 0.92 N·m/rad (30.4 ms)
    let period = 2.0 * PI * (d.propeller.inertia_z_kg_m2.value / 0.92).sqrt();
    let u = 9.0;
    let d_hi = diameter_for_coupling_torque(&d, u, 1.1 * PULL_OUT_NM);
    let d_lo = diameter_for_coupling_torque(&d, u, 0.9 * PULL_OUT_NM);
    let po = |_a: f64| PULL_OUT_TWIST;

    let ts = reduced(&d, b4_70(d_hi))
        .run(&law, &Scenario::step(u, 0.0, 5.0))
        .unwrap()
        .series;
    let e = detect_slip(&ts, 4, &po).expect("a load 10 % above pull-out slips");
    let delay = e.t_s - e.pull_out_crossed_s;
    eprintln!(
        "D_hi {:.2} mm: {} (delay {:.1} ms, coupling period {:.1} ms)",
        d_hi * 1e3,
        e.line(),
        delay * 1e3,
        period * 1e3
    );
    assert!(delay >= 0.0 && delay < period, "{delay} s");
    assert!(e.pole_skipped_s.is_some(), "{e:?}");

    let ts = reduced(&d, b4_70(d_lo))
        .run(&law, &Scenario::step(u, 0.0, 5.0))
        .unwrap()
        .series;
    let max_twist = ts
        .samples
        .iter()
        .map(|s| s.twist_rad().abs())
        .fold(0.0, f64::max);
    eprintln!(
        "D_lo {:.2} mm: max |twist| {:.2} deg over 5 s",
        d_lo * 1e3,
        max_twist.to_degrees()
    );
    assert!(
        detect_slip(&ts, 4, &po).is_none(),
        "{:?}",
        detect_slip(&ts, 4, &po)
    );
    assert!(max_twist < PULL_OUT_TWIST);

    // the closed-form speed limit: the propeller-axis load equals the pull-out torque there
    let w = max_speed_before_slip(&d, Some(b4_70(d_hi).as_ref()), 0.0, PULL_OUT_NM).unwrap();
    let load =
        DriveParams::from_design(&d).propeller.friction_nm(w) + b4_70(d_hi).load_at(w).torque_nm;
    assert!(rel(load, PULL_OUT_NM) < 1e-12, "{load}");
}

#[test]
fn reduced_and_rigid_agree_on_steady_speed_and_thrust_at_alpha_zero() {
    let d = design();
    let law = d.fem_fit_law();
    let p = b4_70(0.06);
    let sc = Scenario::step(6.44, 0.0, 3.0);
    let red = reduced(&d, p.clone()).run(&law, &sc).unwrap().series;
    let rig = RigidModel::new(&d, RigidOptions::default())
        .unwrap()
        .with_propeller_load(p)
        .simulate_detailed(&law, &sc)
        .unwrap()
        .series;
    let mean = |ts: &rmct_core::TimeSeries, f: fn(&rmct_core::Sample) -> f64| ts.mean(2.5, 3.0, f);
    let (wr, wg) = (
        mean(&red, |s| s.omega_h_rad_per_s),
        mean(&rig, |s| s.omega_h_rad_per_s),
    );
    let (tr, tg) = (mean(&red, |s| s.thrust_n), mean(&rig, |s| s.thrust_n));
    eprintln!(
        "α = 0, D 60 mm, 6.44 V: speed reduced {wr:.5} rigid {wg:.5} rad/s ({:.2e}); thrust {tr:.6} / {tg:.6} N ({:.2e})",
        rel(wg, wr),
        rel(tg, tr)
    );
    assert!(rel(wg, wr) < 5e-3 && rel(tg, tr) < 5e-3);
    // at α = 0 all the thrust is axial
    let last = rig.last().unwrap();
    assert!(last.thrust_lateral_n.abs() < 1e-6 * last.thrust_n);
}

#[test]
fn thrust_components_at_30_degrees_are_t_cos_and_t_sin_alpha() {
    let d = design();
    let law = d.fem_fit_law();
    let a = 30f64.to_radians();
    let p = b4_70(0.06);
    let sc = Scenario::step(6.44, a, 1.0);
    let red = reduced(&d, p.clone()).run(&law, &sc).unwrap().series;
    let mut worst = 0.0f64;
    for s in &red.samples {
        worst = worst
            .max((s.thrust_axial_n - s.thrust_n * a.cos()).abs())
            .max((s.thrust_lateral_n - s.thrust_n * a.sin()).abs());
    }
    let t_end = red.last().unwrap().thrust_n;
    assert!(t_end > 0.05, "{t_end}");
    assert!(worst <= 1e-9, "reduced: {worst:e}");
    // rigid: components of the actual z3 (its joint drifts by < 1e-3 rad), against the
    // measured α of the same sample
    let rig = RigidModel::new(&d, RigidOptions::default())
        .unwrap()
        .with_propeller_load(p)
        .simulate(&law, &sc)
        .unwrap();
    let mut worst_rigid = 0.0f64;
    for s in &rig.samples {
        let t = s.thrust_n;
        worst_rigid = worst_rigid
            .max((s.thrust_axial_n - t * s.alpha_rad.cos()).abs())
            .max((s.thrust_lateral_n - t * s.alpha_rad.sin()).abs());
    }
    eprintln!("α = 30°: reduced |ΔT| {worst:.1e} N; rigid {worst_rigid:.1e} N (T = {t_end:.4} N)");
    assert!(worst_rigid <= 1e-9, "{worst_rigid:e}");
}
