//! Criterion bench of the rigid-body model: 2 s of simulated time at dt = 1e-4 s,
//! α = 30°, FEM-fit coupling, 6.44 V from the steady state, bushing load friction on.
//! Prints the real-time factor and the split between Rapier's step and the model's own
//! per-step code (from one profiled run).
use criterion::{criterion_group, criterion_main, Criterion};
use rmct_core::{Design, Scenario};
use rmct_rigid::{RigidModel, RigidOptions};

const SIMULATED_S: f64 = 2.0;

fn scenario() -> Scenario {
    let mut sc = Scenario::step(6.44, 30f64.to_radians(), SIMULATED_S);
    sc.initial.omega_m_rad_per_s = 92.7;
    sc.initial.omega_h_rad_per_s = 92.7;
    sc.initial.current_a = 0.575;
    sc
}

fn rigid(c: &mut Criterion) {
    let d = Design::from_toml_str(include_str!("../geometry/chocron2014.toml")).unwrap();
    let law = d.fem_fit_law();
    let sc = scenario();
    let model = RigidModel::new(&d, RigidOptions::default()).unwrap();
    let profiled = RigidModel::new(
        &d,
        RigidOptions {
            profile: true,
            ..RigidOptions::default()
        },
    )
    .unwrap();
    let t0 = std::time::Instant::now();
    let run = profiled.simulate_detailed(&law, &sc).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let t = run.timing;
    let per = |s: f64| s / t.steps as f64 * 1e6;
    println!(
        "rigid 2 s @ dt 1e-4, alpha 30 deg: wall {wall:.3} s, real-time factor {:.1}x; per step: \
         Rapier {:.2} us, model {:.2} us ({} steps; model share {:.0} %)",
        SIMULATED_S / wall,
        per(t.rapier_s),
        per(t.model_s),
        t.steps,
        100.0 * t.model_s / (t.model_s + t.rapier_s)
    );
    let mut g = c.benchmark_group("rigid");
    g.sample_size(10);
    g.bench_function("simulate_2s_dt1e-4_alpha30_femfit", |b| {
        b.iter(|| std::hint::black_box(model.simulate_detailed(&law, &sc).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, rigid);
criterion_main!(benches);
