use rmct_core::{Design, Scenario};
use rmct_reduced::{Integrator, ReducedModel, ReducedOptions};
const RPM: f64 = 60.0 / (2.0 * std::f64::consts::PI);
fn main() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../geometry/chocron2014.toml"
    ))
    .unwrap();
    let l: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1e-2);
    let text = text.replace(
        "inductance_h = { value = 1.0e-3",
        &format!("inductance_h = {{ value = {l:e}"),
    );
    let design = Design::from_toml_str(&text).unwrap();
    let law = design.fem_fit_law();
    let sc = Scenario::step(6.44, 30f64.to_radians(), 20.0);
    let run = |i| {
        ReducedModel::new(&design, ReducedOptions::default().with_integrator(i))
            .unwrap()
            .run(&law, &sc)
            .unwrap()
    };
    let r = run(Integrator::Dop853 {
        rtol: 1e-13,
        atol: 1e-13,
        h_max_s: 1e-3,
    });
    for hmax in [4e-3, 8e-3, 2e-2] {
        for tol in [1e-6, 1e-7, 1e-8, 1e-9] {
            let a = run(Integrator::Dop853 {
                rtol: tol,
                atol: tol,
                h_max_s: hmax,
            });
            let (mut em, mut eh) = (0.0f64, 0.0f64);
            for (x, y) in a.series.samples.iter().zip(&r.series.samples) {
                em = em.max((x.omega_m_rad_per_s - y.omega_m_rad_per_s).abs() * RPM);
                eh = eh.max((x.omega_h_rad_per_s - y.omega_h_rad_per_s).abs() * RPM);
            }
            println!(
                "L {l:e} hmax {hmax:e} tol {tol:e}: {:?} err {em:.2e} {eh:.2e}",
                a.stats
            );
        }
    }
}
