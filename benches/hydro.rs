//! Criterion benches of the propeller in water: one open-water load evaluation (B-series and
//! table), and 4 s of the reduced model with a B4-70 of 80 mm at 9 V (one row of
//! `studies/underwater.toml`), against the same run in air.
use criterion::{criterion_group, criterion_main, Criterion};
use rmct_core::{Design, DynamicModel, PropellerLoad, Scenario, Simulator};
use rmct_hydro::{BSeries, OpenWaterCurves, OpenWaterPropeller, OpenWaterTable};
use rmct_reduced::{ReducedModel, ReducedOptions};
use std::sync::Arc;

const PROTOTYPE: &str = include_str!("../geometry/chocron2014.toml");

fn b4_70() -> OpenWaterPropeller {
    OpenWaterPropeller::new(
        OpenWaterCurves::BSeries {
            series: BSeries::new(4, 1.0, 0.7),
            viscosity_m2_per_s: None,
        },
        0.08,
        1025.0,
        0.5,
    )
}

fn load_evaluation(c: &mut Criterion) {
    let p = b4_70();
    let t = OpenWaterPropeller::new(
        OpenWaterCurves::Table(
            OpenWaterTable::new(&[
                (0.0, 0.455, 0.0675),
                (0.3, 0.355, 0.0546),
                (0.6, 0.226, 0.0373),
                (0.9, 0.075, 0.0174),
            ])
            .unwrap(),
        ),
        0.08,
        1025.0,
        0.5,
    );
    c.bench_function("hydro_load_b_series", |b| {
        b.iter(|| std::hint::black_box(p.load_at(std::hint::black_box(90.0))))
    });
    c.bench_function("hydro_load_table", |b| {
        b.iter(|| std::hint::black_box(t.load_at(std::hint::black_box(90.0))))
    });
}

fn reduced_4s_in_water(c: &mut Criterion) {
    let design = Design::from_toml_str(PROTOTYPE).expect("bundled design");
    let law = design.fem_fit_law();
    let scenario = Scenario::step(9.0, 0.0, 4.0);
    let air = ReducedModel::new(&design, ReducedOptions::default()).unwrap();
    let water = air.clone().with_propeller_load(Arc::new(b4_70()));
    let mut group = c.benchmark_group("reduced_4s_9v");
    group.sample_size(10);
    for (name, model) in [("air", &air), ("b4_70_80mm", &water)] {
        group.bench_function(name, |b| {
            b.iter(|| std::hint::black_box(model.simulate(&law, &scenario).unwrap().samples.len()))
        });
    }
    group.finish();
}

criterion_group!(benches, load_evaluation, reduced_4s_in_water);
criterion_main!(benches);
