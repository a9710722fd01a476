//! Thrust reversal (`studies/manoeuvre.toml`): the fixed thruster's reversal against the closed
//! form of a first-order motor with the propeller's quadratic load, the two dynamic models
//! against each other, the study's output, and a bad backing ratio.

mod common;

use assert_cmd::Command;
use rmct_core::Design;
use rmct_study::commands::manoeuvre::{run_manoeuvre, Manoeuvre, ManoeuvreKind};
use rmct_study::model::models::{build_coupling, CouplingKind, DynamicKind};

const DESIGN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/geometry/chocron2014_underwater.toml"
);

fn design(backing: f64) -> Design {
    let text = std::fs::read_to_string(DESIGN).unwrap().replace(
        "advance_speed_m_per_s = { value = 0.0,",
        &format!(
            "reverse_thrust_ratio = {backing}\nreverse_torque_ratio = {backing}\n\
             advance_speed_m_per_s = {{ value = 0.0,"
        ),
    );
    let mut d = Design::from_toml_str(&text).unwrap();
    d.propeller.hydro.as_mut().unwrap().diameter_mm.value = 60.0;
    d
}

fn reverse(voltage_v: f64, duration_s: f64) -> Manoeuvre {
    Manoeuvre {
        kind: ManoeuvreKind::Reverse,
        voltage_v,
        alpha_rad: 30f64.to_radians(),
        settle_s: 2.0,
        duration_s,
        sample_interval_s: 1e-3,
    }
}

/// Time for J·u̇ = A − b·u − k·u² to go from 0 to `u` [s]: with the roots u_f > 0 > u₂ of
/// k·u² + b·u − A, t = J/(k(u_f − u₂))·ln((u − u₂)·u_f / ((u_f − u)·(−u₂))).
fn spin_up_s(j: f64, a: f64, b: f64, k: f64, u: f64) -> f64 {
    let s = (b * b + 4.0 * k * a).sqrt();
    let (uf, u2) = ((-b + s) / (2.0 * k), (-b - s) / (2.0 * k));
    j / (k * (uf - u2)) * ((u - u2) * uf / ((uf - u) * (-u2))).ln()
}

/// Time for J·ω̇ = −A − b·ω − k·ω² to brake from ω0 to 0 [s]: J∫₀^ω0 dω/(kω² + bω + A).
fn brake_s(j: f64, a: f64, b: f64, k: f64, w0: f64) -> f64 {
    let disc = b * b - 4.0 * k * a;
    let integral = if disc < 0.0 {
        let q = (-disc).sqrt();
        2.0 / q * (((2.0 * k * w0 + b) / q).atan() - (b / q).atan())
    } else {
        let s = disc.sqrt();
        (((2.0 * k * w0 + b - s) * (b + s)) / ((2.0 * k * w0 + b + s) * (b - s))).ln() / s
    };
    j * integral
}

/// With no friction and a stiff coupling the drive is one inertia J = I_m + I_h with the motor's
/// torque λ(U − λω)/R (L/R = 0.65 ms is negligible) and the load k·ω|ω|, k = Q/ω²: the voltage
/// reversal brakes it from ω0 to 0 and spins it up backwards; the thrust reaches 90 % of its
/// reversed value at u = √0.9·u_f. Both phases have closed forms.
#[test]
fn fixed_thruster_reversal_matches_the_closed_form_first_order_response() {
    for backing in [1.0, 0.7] {
        let mut d = design(backing);
        for p in [
            &mut d.motor.dry_friction_nm,
            &mut d.motor.viscous_friction_nm_s_per_rad,
            &mut d.propeller.dry_friction_nm,
            &mut d.propeller.viscous_friction_nm_s_per_rad,
            &mut d.propeller.quadratic_drag_nm_s2_per_rad2,
        ] {
            p.value = 0.0;
        }
        let law = build_coupling(&d, CouplingKind::FemFit).unwrap();
        let load = rmct_study::model::hydro::propeller_load(&d, None)
            .unwrap()
            .unwrap();
        let m = reverse(6.44, 3.0);
        let (metrics, _) = run_manoeuvre(
            &d,
            law.as_ref(),
            Some(load.clone()),
            DynamicKind::Reduced,
            &m,
        )
        .unwrap();
        let (lambda, r) = (
            d.motor.torque_constant_nm_per_a.value,
            d.motor.resistance_ohm.value,
        );
        let j = d.motor.inertia_kg_m2.value + d.propeller.inertia_z_kg_m2.value;
        let (a, b) = (lambda * 6.44 / r, lambda * lambda / r);
        let k = load.load_at(100.0).torque_nm / 1e4;
        let k_rev = -load.load_at(-100.0).torque_nm / 1e4;
        assert!((k_rev / k - backing).abs() < 1e-12);
        let w0 = (-b + (b * b + 4.0 * k * a).sqrt()) / (2.0 * k);
        let uf = (-b + (b * b + 4.0 * k_rev * a).sqrt()) / (2.0 * k_rev);
        let closed = brake_s(j, a, b, k, w0) + spin_up_s(j, a, b, k_rev, 0.9f64.sqrt() * uf);
        let got = metrics.reversal_time_s;
        eprintln!("backing {backing}: model {got:.4} s, closed form {closed:.4} s");
        assert!(
            ((got - closed) / closed).abs() < 0.03,
            "backing {backing}: model {got} s, closed form {closed} s"
        );
        // the final reversed thrust is the closed form's too
        let t_f = load.load_at(-uf).thrust_n;
        assert!(
            ((metrics.force_after_n - t_f) / t_f).abs() < 0.01,
            "{} {t_f}",
            metrics.force_after_n
        );
    }
}

/// The reduced and rigid models give the fixed thruster's reversal time within 5 %.
#[test]
fn both_dynamic_models_agree_on_the_reversal() {
    let d = design(0.7);
    let law = build_coupling(&d, CouplingKind::Reluctance).unwrap();
    let load = rmct_study::model::hydro::propeller_load(&d, None).unwrap();
    let t = |model| {
        run_manoeuvre(&d, law.as_ref(), load.clone(), model, &reverse(12.0, 1.5))
            .unwrap()
            .0
    };
    let (a, b) = (t(DynamicKind::Reduced), t(DynamicKind::Rigid));
    let rel = (a.reversal_time_s - b.reversal_time_s) / a.reversal_time_s;
    assert!(
        rel.abs() < 0.05,
        "{} vs {}",
        a.reversal_time_s,
        b.reversal_time_s
    );
    assert!(!a.slips && !b.slips);
}

#[test]
fn the_manoeuvre_study_runs_and_states_the_ratio() {
    let out = tempfile::tempdir().unwrap();
    let st = Command::cargo_bin("studies")
        .unwrap()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", "manoeuvre.toml", "--quiet", "--out"])
        .arg(out.path())
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    for f in [
        "manoeuvres.csv",
        "manoeuvre.svg",
        "summary.md",
        "timeseries_tilt_6.44v.csv",
        "timeseries_reverse_12v.csv",
    ] {
        assert!(out.path().join(f).is_file(), "{f}");
    }
    let summary = std::fs::read_to_string(out.path().join("summary.md")).unwrap();
    assert!(summary.contains("times as long"), "{summary}");
    let csv = std::fs::read_to_string(out.path().join("manoeuvres.csv")).unwrap();
    // 2 voltages x 2 models x (1 tilt + 3 backing ratios)
    assert_eq!(csv.lines().count(), 1 + 16);
    // the tilt is the faster reversal in every row pair
    let rows: Vec<Vec<String>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    for tilt in rows.iter().filter(|r| r[2] == "tilt") {
        for rev in rows
            .iter()
            .filter(|r| r[2] == "reverse" && r[0] == tilt[0] && r[1] == tilt[1])
        {
            let (a, b): (f64, f64) = (tilt[4].parse().unwrap(), rev[4].parse().unwrap());
            assert!(a > 0.0 && b > 2.0 * a, "{tilt:?} {rev:?}");
        }
    }
}

#[test]
fn a_backing_ratio_of_the_wrong_sign_is_refused() {
    let text = std::fs::read_to_string(DESIGN).unwrap().replace(
        "advance_speed_m_per_s = { value = 0.0,",
        "reverse_thrust_ratio = -0.7\nadvance_speed_m_per_s = { value = 0.0,",
    );
    common::check_refuses(
        &text,
        "reverse_thrust_ratio",
        "propeller.hydro.reverse_thrust_ratio",
    );
}
