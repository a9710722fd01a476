//! Is `studies simulate`'s DOP853 stability-limited or accuracy-limited? The bench run of
//! `benches/reduced.rs` (20 s, α = 30°, 6.44 V step from rest, FEM fit, 1 ms samples) on the
//! prototype with its inductance scaled: L = 1 mH (the prototype: electrical pole −R/L =
//! −1529 s⁻¹, DOP853's explicit limit |h·λ| ≤ 6.39 gives h ≤ 4.2 ms), 10 mH (limit 42 ms: the
//! step is set by accuracy alone; the electrical mode is still 60× faster than the mechanical
//! one, so the run is the same physics) and 0.1 mH (limit 0.42 ms). Each run's error is the
//! largest |Δω| over the 20 001 samples against the same design at DOP853 rtol = atol = 1e-13,
//! in r/min. crates/reduced/README.md discusses the numbers.
//!
//! `cargo run --release -p rmct-reduced --example stiffness`
use rmct_core::{Design, Scenario};
use rmct_reduced::{Integrator, ReducedModel, ReducedOptions, Run};

const RPM: f64 = 60.0 / (2.0 * std::f64::consts::PI);

fn main() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../geometry/chocron2014.toml"
    ))
    .expect("bundled design");
    let scenario = Scenario::step(6.44, 30f64.to_radians(), 20.0);
    println!(
        "{:>9} {:>8} {:>8} {:>7} {:>6} {:>7} {:>11} {:>11}",
        "L_h", "h_max_s", "tol", "steps", "rej", "evals", "err_wm_rpm", "err_wh_rpm"
    );
    for inductance_h in [1e-3, 1e-2, 1e-4] {
        let mut design = Design::from_toml_str(&text).expect("valid design");
        design.motor.inductance_h.value = inductance_h;
        let law = design.fem_fit_law();
        let run = |rtol: f64, h_max_s: f64| -> Run {
            let options = ReducedOptions::default().with_integrator(Integrator::Dop853 {
                rtol,
                atol: rtol,
                h_max_s,
            });
            ReducedModel::new(&design, options)
                .expect("valid options")
                .run(&law, &scenario)
                .expect("runs")
        };
        let reference = run(1e-13, 1e-3);
        for h_max_s in [4e-3, 2e-2] {
            for tol in [1e-6, 1e-7, 1e-8, 1e-9] {
                let r = run(tol, h_max_s);
                let (mut em, mut eh) = (0.0f64, 0.0f64);
                for (a, b) in r.series.samples.iter().zip(&reference.series.samples) {
                    em = em.max((a.omega_m_rad_per_s - b.omega_m_rad_per_s).abs() * RPM);
                    eh = eh.max((a.omega_h_rad_per_s - b.omega_h_rad_per_s).abs() * RPM);
                }
                println!(
                    "{inductance_h:>9.0e} {h_max_s:>8.0e} {tol:>8.0e} {:>7} {:>6} {:>7} {em:>11.2e} {eh:>11.2e}",
                    r.stats.steps, r.stats.rejected, r.stats.rhs_evals
                );
            }
        }
    }
}
