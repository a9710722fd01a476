//! Study runner benches: a 1000-point sweep with the static metrics (stiffness, pull-out,
//! ripple, natural frequency) through the full runner (evaluation, ordered writer, CSV/JSONL,
//! summary, plots) at 1 and 2 threads; the 2-thread speedup is the ratio of the two.
//!
//! - `fem_fit_1000`: FEM-fit law, 1000 points (10 × 10 × 10 grid over amplitude, exponent, I_z3).
//! - `reluctance_100`: the reluctance network (torque map per point + magnet health), 10 gaps ×
//!   10 limb spans at α = 30°.
//! - `gap_limb_magnet_1000_jobs2`: `studies/gap_limb_magnet_1000.toml` (the 1 000-design
//!   reluctance sweep; `cargo bench --bench study -- gap_limb`
//!   takes minutes); `magnet_count_jobs2`: `studies/magnet_count.toml` (12 rows).
use criterion::{criterion_group, criterion_main, Criterion};
use rmct_study::{Runner, Study};
use std::path::PathBuf;

fn study(dir: &std::path::Path, name: &str, body: &str) -> Study {
    let geometry = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("geometry/chocron2014.toml");
    let text = format!(
        "name = \"{name}\"\nbase_design = \"{}\"\n{body}",
        geometry.display()
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    Study::load(&p).unwrap()
}

fn bench(c: &mut Criterion) {
    let tmp = tempfile::tempdir().unwrap();
    let fem = study(
        tmp.path(),
        "bench_fem",
        "[sweep]\n\"fem_fit.amplitude_nm\" = { start = 0.09, stop = 0.14, steps = 10 }\n\"fem_fit.alpha_exponent\" = { start = 0.3, stop = 0.7, steps = 10 }\n\"propeller.inertia_z_kg_m2\" = { start = 1.5e-5, stop = 3.0e-5, steps = 10 }\n[metrics]\nalpha_deg = [30]\ncompute = [\"stiffness_nm_per_rad\", \"slip_torque_nm\", \"pullout_twist_deg\", \"torque_ripple_pct\", \"natural_freq_hz\"]\n",
    );
    assert_eq!(fem.point_count(), 1000);
    let rel = study(
        tmp.path(),
        "bench_rel",
        "[models]\ncoupling = \"reluctance\"\n[sweep]\n\"magnetics.air_gap_mm\" = { start = 0.8, stop = 2.2, steps = 10 }\n\"magnetics.limb_span_deg\" = { start = 45.0, stop = 63.0, steps = 10 }\n[metrics]\nalpha_deg = [30]\n",
    );
    assert_eq!(rel.point_count(), 100);
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    for jobs in [1, 2] {
        let out = tmp.path().join(format!("fem{jobs}"));
        g.bench_function(format!("fem_fit_1000_jobs{jobs}"), |b| {
            b.iter(|| {
                let s = Runner::new(&fem, &out).jobs(jobs).run().unwrap();
                assert!(s.complete() && s.failed == 0);
            })
        });
    }
    for jobs in [1, 2] {
        let out = tmp.path().join(format!("rel{jobs}"));
        g.bench_function(format!("reluctance_100_jobs{jobs}"), |b| {
            b.iter(|| {
                let s = Runner::new(&rel, &out).jobs(jobs).run().unwrap();
                assert!(s.complete() && s.failed == 0);
            })
        });
    }
    g.finish();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies");
    let mut g = c.benchmark_group("study_files");
    g.sample_size(10);
    for name in ["magnet_count", "gap_limb_magnet_1000"] {
        let s = Study::load(&root.join(format!("{name}.toml"))).unwrap();
        let out = tmp.path().join(name);
        g.bench_function(format!("{name}_jobs2"), |b| {
            b.iter(|| {
                let r = Runner::new(&s, &out).jobs(2).run().unwrap();
                assert!(r.complete() && r.failed == 0);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
