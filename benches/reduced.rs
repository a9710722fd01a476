//! Criterion benches of the reduced model: 20 s of simulated time at α = 30°, 6.44 V step
//! from rest, FEM-fit law with the paper's projection, output every 1 ms.
//!
//! - `reduced_20s_alpha30`: the integration alone, with Dormand–Prince 5(4)
//!   (default tolerances 1e-8, and 1e-6), DOP853 as `studies simulate` runs it
//!   (`Integrator::DOP853_SIMULATE`: rtol 1e-7, steps ≤ 4 ms) and RK4 at dt = 1e-4.
//! - `simulate_20s_alpha30_csv`: integration and the 20 001-line CSV of `studies simulate`
//!   written to a buffer, Dormand–Prince 5(4) at 1e-8 and DOP853 side by side, and the whole
//!   request path of `studies simulate` (scenario, law, run, slip check, CSV), formatted after
//!   the run (`studies_simulate_request`) or while the model integrates (`…_pipelined`: samples
//!   and CSV on a second thread, what `studies simulate` runs). The scipy comparison is `benches/scipy_reduced.py`; the accuracy of
//!   each integrator against a tight reference is `cargo run --release -p rmct-reduced --example
//!   accuracy` (crates/reduced/README.md).
use criterion::{criterion_group, criterion_main, Criterion};
use rmct_core::{Design, Scenario, Simulator};
use rmct_reduced::{Integrator, ReducedModel, ReducedOptions};
use rmct_study::commands::csv_out::{write_timeseries, CsvStream};
use rmct_study::commands::simulate::{simulate, simulate_observed, SimulateRequest};

const PROTOTYPE: &str = include_str!("../geometry/chocron2014.toml");

fn reduced_20s_alpha30(c: &mut Criterion) {
    let design = Design::from_toml_str(PROTOTYPE).expect("bundled design");
    let law = design.fem_fit_law();
    let scenario = Scenario::step(6.44, 30f64.to_radians(), 20.0);
    let mut group = c.benchmark_group("reduced_20s_alpha30");
    group.sample_size(10);
    for (name, options) in [
        ("dormand_prince", ReducedOptions::default()),
        (
            "dop853_simulate",
            ReducedOptions::default().with_integrator(Integrator::DOP853_SIMULATE),
        ),
        ("rk4_dt1e-4", ReducedOptions::rk4(1e-4)),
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

fn simulate_20s_alpha30_csv(c: &mut Criterion) {
    let design = Design::from_toml_str(PROTOTYPE).expect("bundled design");
    let law = design.fem_fit_law();
    let scenario = Scenario::step(6.44, 30f64.to_radians(), 20.0);
    let mut group = c.benchmark_group("simulate_20s_alpha30_csv");
    group.sample_size(20);
    let mut buffer: Vec<u8> = Vec::with_capacity(4 << 20);
    for (name, integrator) in [
        ("dormand_prince_1e-8", Integrator::default()),
        ("dop853_simulate", Integrator::DOP853_SIMULATE),
    ] {
        let model = ReducedModel::new(
            &design,
            ReducedOptions::default().with_integrator(integrator),
        )
        .expect("valid options");
        group.bench_function(name, |b| {
            b.iter(|| {
                buffer.clear();
                let ts = model.simulate(&law, &scenario).expect("runs");
                write_timeseries(&mut buffer, &ts).expect("in memory");
                std::hint::black_box(buffer.len())
            })
        });
    }
    let request = SimulateRequest {
        alpha_deg: 30.0,
        duration_s: 20.0,
        ..SimulateRequest::default()
    };
    group.bench_function("studies_simulate_request", |b| {
        b.iter(|| {
            buffer.clear();
            let ts = simulate(&design, &request).expect("runs");
            write_timeseries(&mut buffer, &ts).expect("in memory");
            std::hint::black_box(buffer.len())
        })
    });
    // what `studies simulate` does now: the samples computed, the CSV formatted and written on
    // a second thread while the model integrates (run_observed, csv_out::CsvStream)
    group.bench_function("studies_simulate_request_pipelined", |b| {
        b.iter(|| {
            let mut csv = CsvStream::new(|| Ok(Vec::<u8>::with_capacity(4 << 20)));
            let ts =
                simulate_observed(&design, &request, &mut |block| csv.push(block)).expect("runs");
            let text = csv.finish().expect("in memory");
            std::hint::black_box((ts.samples.len(), text.len()))
        })
    });
    group.finish();
}

criterion_group!(benches, reduced_20s_alpha30, simulate_20s_alpha30_csv);
criterion_main!(benches);
