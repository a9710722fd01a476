//! Accuracy and work of the integrators on the bench scenario of `benches/reduced.rs` (20 s,
//! α = 30°, 6.44 V step from rest, FEM-fit law with the paper's projection, 1 ms samples),
//! against a reference at DOP853 rtol = atol = 1e-13 (checked against Dormand–Prince 5(4) at
//! 1e-12: two methods agreeing). The error is the largest |Δω| over all 20 001 samples of the
//! motor and propeller speeds, in r/min.
//!
//! `cargo run --release -p rmct-reduced --example accuracy [FILE.csv …]`: each FILE is a run of
//! another solver on the same scenario (`t_s,omega_m,omega_h` in rad/s per line, no header, as
//! `benches/scipy_reduced.py --save` writes), compared the same way.
use rmct_core::{Design, Scenario, TimeSeries};
use rmct_reduced::{Integrator, ReducedModel, ReducedOptions, SolverStats};
use std::time::Instant;

const RPM: f64 = 60.0 / (2.0 * std::f64::consts::PI);

fn run(
    design: &Design,
    options: ReducedOptions,
    scenario: &Scenario,
) -> (TimeSeries, SolverStats, f64) {
    let law = design.fem_fit_law();
    let model = ReducedModel::new(design, options).expect("valid options");
    let mut best = f64::INFINITY;
    let mut result = None;
    for _ in 0..5 {
        let t0 = Instant::now();
        let r = model.run(&law, scenario).expect("runs");
        best = best.min(t0.elapsed().as_secs_f64());
        result = Some(r);
    }
    let r = result.expect("ran");
    (r.series, r.stats, best)
}

/// Largest |Δω_m|, |Δω_h| over the samples [r/min].
fn max_error(a: &[(f64, f64, f64)], reference: &TimeSeries) -> (f64, f64) {
    assert_eq!(a.len(), reference.samples.len(), "sample count");
    a.iter()
        .zip(&reference.samples)
        .fold((0.0f64, 0.0f64), |(em, eh), (&(t, wm, wh), r)| {
            assert!(
                (t - r.t_s).abs() < 1e-9,
                "sample times differ: {t} vs {}",
                r.t_s
            );
            (
                em.max((wm - r.omega_m_rad_per_s).abs() * RPM),
                eh.max((wh - r.omega_h_rad_per_s).abs() * RPM),
            )
        })
}

fn triples(ts: &TimeSeries) -> Vec<(f64, f64, f64)> {
    ts.samples
        .iter()
        .map(|s| (s.t_s, s.omega_m_rad_per_s, s.omega_h_rad_per_s))
        .collect()
}

fn main() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../geometry/chocron2014.toml"
    ))
    .expect("bundled design");
    let design = Design::from_toml_str(&text).expect("valid design");
    let scenario = Scenario::step(6.44, 30f64.to_radians(), 20.0);
    let dp = |tol: f64| Integrator::DormandPrince {
        rtol: tol,
        atol: tol,
        h_max_s: 2e-3,
    };
    let d8 = |tol: f64, h_max_s: f64| Integrator::Dop853 {
        rtol: tol,
        atol: tol,
        h_max_s,
    };
    let opts = |i| ReducedOptions::default().with_integrator(i);
    let (reference, rs, _) = run(&design, opts(d8(1e-13, 1e-3)), &scenario);
    let (check, cs, _) = run(&design, opts(dp(1e-12)), &scenario);
    let (em, eh) = max_error(&triples(&check), &reference);
    println!("reference DOP853 1e-13: {rs:?}");
    println!("DP5 1e-12 vs reference: {cs:?}, max |d omega_m| {em:.3e} r/min, |d omega_h| {eh:.3e} r/min");
    println!(
        "{:<28} {:>7} {:>6} {:>7} {:>9} {:>12} {:>12}",
        "integrator", "steps", "rej", "evals", "time_ms", "err_wm_rpm", "err_wh_rpm"
    );
    let mut configs: Vec<(String, Integrator)> = Vec::new();
    for tol in [1e-6, 1e-7, 1e-8, 1e-9, 1e-10] {
        configs.push((format!("dormand_prince {tol:e}"), dp(tol)));
    }
    for tol in [1e-6, 1e-7, 1e-8, 1e-9, 1e-10] {
        configs.push((format!("dop853 {tol:e} h_max 4e-3"), d8(tol, 4e-3)));
    }
    for tol in [1e-7, 1e-8, 1e-9] {
        configs.push((format!("dop853 {tol:e} h_max 1e-2"), d8(tol, 1e-2)));
    }
    configs.push(("rk4 1e-4".into(), Integrator::Rk4 { dt_s: 1e-4 }));
    for (name, integrator) in configs {
        let (ts, st, secs) = run(&design, opts(integrator), &scenario);
        let (em, eh) = max_error(&triples(&ts), &reference);
        println!(
            "{name:<28} {:>7} {:>6} {:>7} {:>9.2} {em:>12.3e} {eh:>12.3e}",
            st.steps,
            st.rejected,
            st.rhs_evals,
            secs * 1e3
        );
    }
    for path in std::env::args().skip(1) {
        let text = std::fs::read_to_string(&path).expect("readable file");
        let rows: Vec<(f64, f64, f64)> = text
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                let v: Vec<f64> = l
                    .split(',')
                    .map(|x| x.trim().parse().expect("number"))
                    .collect();
                (v[0], v[1], v[2])
            })
            .collect();
        let (em, eh) = max_error(&rows, &reference);
        println!("{path}: max |d omega_m| {em:.3e} r/min, |d omega_h| {eh:.3e} r/min");
    }
}
