//! Property: a valid design never yields a NaN (or infinite) metric without an error row. Designs
//! are generated across the whole validity range of the FEM-fit law's keys and the propeller
//! inertia (log-uniform over the decades `Design::validate` accepts), at any |α| < 90°, and
//! evaluated through rmct-study's evaluation API with every static metric. `RMCT_PROP_CASES`
//! sets the number of cases (default 64).

use proptest::prelude::*;
use rmct_study::evaluate::evaluate;
use rmct_study::Study;

const PROTO: &str = include_str!("../geometry/chocron2014.toml");

fn cases() -> u32 {
    std::env::var("RMCT_PROP_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(64)
}

/// log-uniform in [lo, hi].
fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

#[derive(Debug, Clone)]
struct Generated {
    amplitude_nm: f64,
    alpha_exponent: f64,
    pole_count: u32,
    energy: bool,
    inertia_z_kg_m2: f64,
    alpha_deg: f64,
}

fn generated() -> impl Strategy<Value = Generated> {
    (
        log_range(1e-9, 1e3),
        prop_oneof![Just(0.0), Just(10.0), 0.0..=10.0],
        (1u32..=12).prop_map(|k| 2 * k),
        any::<bool>(),
        log_range(1e-9, 10.0),
        prop_oneof![
            Just(0.0),
            Just(30.0),
            Just(-30.0),
            Just(60.0),
            Just(-60.0),
            -60.0..60.0
        ],
    )
        .prop_map(|(a, e, n, energy, iz, alpha)| Generated {
            amplitude_nm: a,
            alpha_exponent: e,
            pole_count: n,
            energy,
            inertia_z_kg_m2: iz,
            alpha_deg: alpha,
        })
}

/// A one-point study of the generated design, written next to it in `dir`.
fn study_of(g: &Generated, dir: &std::path::Path) -> Study {
    let design = PROTO
        .replace(
            "amplitude_nm = { value = 0.115,",
            &format!("amplitude_nm = {{ value = {:e},", g.amplitude_nm),
        )
        .replace(
            "alpha_exponent = { value = 0.5,",
            &format!("alpha_exponent = {{ value = {:e},", g.alpha_exponent),
        )
        .replacen(
            "pole_count = 4 ",
            &format!("pole_count = {} ", g.pole_count),
            1,
        )
        .replace(
            "projection = \"paper\"",
            if g.energy {
                "projection = \"energy\""
            } else {
                "projection = \"paper\""
            },
        )
        .replace(
            "inertia_z_kg_m2 = { value = 2.15296e-05,",
            &format!("inertia_z_kg_m2 = {{ value = {:e},", g.inertia_z_kg_m2),
        );
    std::fs::write(dir.join("design.toml"), &design).unwrap();
    let study = format!(
        r#"name = "prop"
base_design = "design.toml"

[models]
coupling = "fem-fit"
dynamic = "none"

[sweep]
mode = "grid"
"operating.alpha_deg" = [{:e}]

[metrics]
compute = ["stiffness_nm_per_rad", "slip_torque_nm", "pullout_twist_deg", "torque_ripple_pct", "natural_freq_hz"]
"#,
        g.alpha_deg
    );
    let path = dir.join("study.toml");
    std::fs::write(&path, &study).unwrap();
    Study::load(&path).unwrap_or_else(|e| panic!("generated study invalid: {e}\n{g:?}"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn valid_designs_give_finite_metrics_or_an_error_row(g in generated()) {
        let dir = tempfile::tempdir().unwrap();
        let study = study_of(&g, dir.path());
        prop_assert_eq!(study.point_count(), 1);
        let r = evaluate(&study, &study.point(0));
        // FEM-fit metrics of a valid design within the paper's reconfiguration range (|α| ≤ 30°)
        // need no error row at all (so the check below is never vacuous); beyond it the fit's
        // projection can move the equilibrium off zero twist (N = 16 at α = 60°: stiffness
        // −1.9 N·m/rad), and such a row must be an error row with the physical check's reason.
        if g.alpha_deg.abs() <= 30.0 {
            prop_assert!(r.error.is_none(), "error row for a valid design {:?}: {:?}", g, r.error);
        } else if let Some(e) = &r.error {
            prop_assert!(e.contains("unphysical static result"), "{:?}: {}", g, e);
        }
        prop_assert!(r.error.is_some() || r.metrics.iter().any(Option::is_some), "no metric for {:?}", g);
        if r.error.is_none() {
            for (m, v) in study.metrics.iter().zip(&r.metrics) {
                if let Some(v) = v {
                    prop_assert!(v.is_finite(), "{:?} = {} without an error row for {:?}", m, v, g);
                }
            }
        }
    }
}
