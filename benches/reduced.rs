//! Criterion benches of the reduced model (issue 2, item 8): 20 s of simulated time at
//! α = 30°, 6.44 V step from rest, FEM-fit law with the paper's projection, output every 1 ms;
//! with the adaptive Dormand–Prince integrator (default tolerances, and rtol = atol = 1e-6 for
//! the comparison with scipy in `benches/scipy_reduced.py`) and with RK4 at dt = 1e-4.
use criterion::{criterion_group, criterion_main, Criterion};
use rmct_core::{Design, Scenario, Simulator};
use rmct_reduced::{Integrator, ReducedModel, ReducedOptions};

const PROTOTYPE: &str = include_str!("../geometry/chocron2014.toml");

fn reduced_20s_alpha30(c: &mut Criterion) {
    let design = Design::from_toml_str(PROTOTYPE).expect("bundled design");
    let law = design.fem_fit_law();
    let scenario = Scenario::step(6.44, 30f64.to_radians(), 20.0);
    let mut group = c.benchmark_group("reduced_20s_alpha30");
    group.sample_size(10);
    for (name, options) in [
        ("dormand_prince", ReducedOptions::default()),
        ("rk4_dt1e-4", ReducedOptions::rk4(1e-4)),
        // final-speed error ~5e-8 rad/s, below scipy LSODA at rtol 1e-7 (~2e-6 rad/s)
        (
            "dormand_prince_rtol1e-6",
            ReducedOptions::default().with_integrator(Integrator::DormandPrince {
                rtol: 1e-6,
                atol: 1e-6,
                h_max_s: 2e-3,
            }),
        ),
    ] {
        let model = ReducedModel::new(&design, options).expect("valid options");
        group.bench_function(name, |b| {
            b.iter(|| {
                let ts = model.simulate(&law, &scenario).expect("runs");
                std::hint::black_box(ts.last().map(|s| s.omega_m_rad_per_s))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, reduced_20s_alpha30);
criterion_main!(benches);
