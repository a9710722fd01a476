//! Optimisation benches: evaluations per second of one generation's batch (the unit of work of
//! `studies optimize`), through `rmct_study::optimize::batch::evaluate_batch`, at 1 and 2 threads.
//!
//! - `gap_limb_magnet_batch40_jobs{1,2}`: generation 0 (40 designs) of
//!   studies/optimize_gap_limb_magnet.toml (reluctance network, static metrics and magnet
//!   health at α = 30°);
//! - `coupling_batch8_jobs2`: 8 designs of studies/optimize_coupling.toml (reluctance network
//!   plus the reduced model's α move for the servo's holding torque).
//!
//! Criterion reports the throughput in evaluations (designs) per second.
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rmct_study::optimize::batch::evaluate_batch;
use rmct_study::optimize::OptimizeStudy;
use rmct_study::LoadOptions;
use std::path::Path;

fn load(name: &str) -> OptimizeStudy {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies")
        .join(name);
    OptimizeStudy::load(&p, &LoadOptions::default()).unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("optimize");
    g.sample_size(10);
    let small = load("optimize_gap_limb_magnet.toml");
    let xs = small.optimizer().initial();
    assert_eq!(xs.len(), 40);
    g.throughput(Throughput::Elements(xs.len() as u64));
    for jobs in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs)
            .build()
            .unwrap();
        g.bench_function(format!("gap_limb_magnet_batch40_jobs{jobs}"), |b| {
            b.iter(|| {
                let rows = evaluate_batch(&small, &xs, 0, &pool);
                assert!(rows.iter().all(|r| r[0].error.is_none()));
            })
        });
    }
    let full = load("optimize_coupling.toml");
    let xs: Vec<Vec<f64>> = full.optimizer().initial().into_iter().take(8).collect();
    g.throughput(Throughput::Elements(xs.len() as u64));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    g.bench_function("coupling_batch8_jobs2", |b| {
        b.iter(|| evaluate_batch(&full, &xs, 0, &pool))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
