//! The pose-budget estimator against known answers and against the fine estimator of
//! [`crate::model::metrics::static_metrics`] on the same laws.
use super::*;
use crate::model::metrics::{static_metrics, StaticOptions};
use rmct_core::FemFit;

fn fit(n: u32) -> FemFit {
    FemFit {
        pole_count: n,
        ..FemFit::default()
    }
}

#[test]
fn closed_forms_of_the_fem_fit_at_alpha_zero() {
    // T_h = (A·N/2)·sin(Nδ): K = A·N²/2 times sin(Nh)/(Nh) for the central difference, pull-out
    // A·N/2 at δ = 90°/N, no ripple
    for n in [2u32, 4, 8, 12] {
        let nf = n as f64;
        let s = budget_static_metrics(&fit(n), 0.0);
        let x = 2.0 * std::f64::consts::PI / STIFFNESS_STEPS;
        let k = 0.115 * nf * nf / 2.0 * x.sin() / x;
        assert!((s.stiffness_nm_per_rad - k).abs() < 1e-9 * k, "{n}: {s:?}");
        // 6 golden evaluations on a bracket of P/6 around the sample nearest the peak
        assert!(
            (s.slip_torque_nm - 0.115 * nf / 2.0).abs() < 1e-3 * 0.115 * nf / 2.0,
            "{n}: {s:?}"
        );
        assert!(
            (s.pullout_twist_deg - 90.0 / nf).abs() < 0.03 * 90.0 / nf,
            "{n}: {s:?}"
        );
        assert_eq!(s.torque_ripple_pct, 0.0);
    }
}

#[test]
fn the_budget_agrees_with_the_fine_estimator_at_thirty_degrees() {
    let a = 30f64.to_radians();
    for n in [4u32, 8] {
        let law = fit(n);
        let fine = static_metrics(&law, a, &StaticOptions::default());
        let b = budget_static_metrics(&law, a);
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        // T_h is sinusoidal in the twist: the budget's secant over ±P/18 is the tangent times
        // sin(Nh)/(Nh)
        let x = 2.0 * std::f64::consts::PI / STIFFNESS_STEPS;
        let k = fine.stiffness_nm_per_rad * x.sin() / x;
        assert!(rel(b.stiffness_nm_per_rad, k) < 0.01, "{n}: {b:?} {fine:?}");
        assert!(
            rel(b.slip_torque_nm, fine.slip_torque_nm) < 0.01,
            "{n}: {b:?} {fine:?}"
        );
        assert!(b.torque_ripple_pct > 0.0, "{n}: {b:?}");
        // the ripple is a difference of pull-out torques, each found to ~0.1 % of the peak by
        // both searches: within 0.1 percentage points
        assert!(
            (b.torque_ripple_pct - fine.torque_ripple_pct).abs() < 0.1,
            "{n}: {b:?} {fine:?}"
        );
    }
}

#[test]
fn the_budget_agrees_with_the_fine_estimator_on_the_reluctance_network() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../geometry/chocron2014.toml"
    ))
    .unwrap();
    let design = rmct_core::Design::from_toml_str_with(&text, &[]).unwrap();
    let law = crate::model::models::NetworkLaw::new(&design).unwrap();
    for alpha_deg in [0.0f64, 30.0] {
        let a = alpha_deg.to_radians();
        let fine = static_metrics(
            &law,
            a,
            &StaticOptions {
                theta_h_steps: 16,
                twist_steps: 64,
            },
        );
        let b = budget_static_metrics(&law, a);
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        // the budget's stiffness is a secant over ±P/18; its four θh per pitch (two by the
        // mirror) against the mean secant over 16 θh per pitch
        let p = law.twist_period_rad();
        let h = p / STIFFNESS_STEPS;
        let m = 16;
        let secant = (0..m)
            .map(|j| {
                let th = p * j as f64 / m as f64;
                let t = |d: f64| law.propeller_torque_nm(&AngleState::from_twist(d, th, a));
                (t(h) - t(-h)) / (2.0 * h)
            })
            .sum::<f64>()
            / m as f64;
        assert!(
            rel(b.stiffness_nm_per_rad, secant) < 0.01,
            "{alpha_deg}: {b:?} {secant}"
        );
        assert!(
            rel(b.slip_torque_nm, fine.slip_torque_nm) < 0.005,
            "{alpha_deg}: {b:?} {fine:?}"
        );
        assert!(
            (b.pullout_twist_deg - fine.pullout_twist_deg).abs() < 1.0,
            "{alpha_deg}: {b:?} {fine:?}"
        );
    }
}
