//! Criterion benches of the reluctance network: one evaluation (linear and
//! saturating steel) for N = 4 and N = 12, a 4 α × 361 twist map of direct evaluations, the
//! default TorqueMap build and the one-α slice a static study row builds (36 × 4 nodes at 30°).
//! Instruction counts (load-independent): `benches/magnet_instructions.rs`.
use criterion::{criterion_group, criterion_main, Criterion};
use rmct_core::design::{magnetics::SteelModel, Design, MagneticsDesign};
use rmct_core::AngleState;
use rmct_magnet::{ReluctanceNetwork, TorqueMap, TorqueMapOptions};
use std::hint::black_box;

const PROTO: &str = include_str!("../geometry/chocron2014.toml");

fn proto() -> MagneticsDesign {
    Design::from_toml_str(PROTO).unwrap().magnetics.unwrap()
}

fn twelve() -> MagneticsDesign {
    let mut m = proto();
    m.pole_count = 12;
    m.magnet_thickness_mm.value = 4.0;
    m.limb_span_deg.value = 18.0;
    m
}

fn linear(mut m: MagneticsDesign) -> MagneticsDesign {
    m.steel.model = SteelModel::Constant;
    m.steel.relative_permeability.value = 800.0;
    m
}

fn evaluation(c: &mut Criterion) {
    let s = AngleState::from_twist(0.2, 0.3, 0.35);
    for (name, m) in [
        ("eval_n4_linear", linear(proto())),
        ("eval_n4_saturating", proto()),
        ("eval_n12_linear", linear(twelve())),
        ("eval_n12_saturating", twelve()),
    ] {
        let net = ReluctanceNetwork::new(&m).unwrap();
        c.bench_function(name, |b| b.iter(|| net.evaluate(black_box(&s)).unwrap()));
    }
    // the propeller torque alone (what the static metrics of a sweep need)
    for (name, m) in [
        ("propeller_torque_n4_saturating", proto()),
        ("propeller_torque_n12_saturating", twelve()),
    ] {
        let net = ReluctanceNetwork::new(&m).unwrap();
        c.bench_function(name, |b| {
            b.iter(|| net.propeller_torque_nm(black_box(&s)).unwrap())
        });
    }
}

fn maps(c: &mut Criterion) {
    let mut g = c.benchmark_group("maps");
    g.sample_size(10);
    for (name, m) in [
        ("map_4x361_linear", linear(proto())),
        ("map_4x361_saturating", proto()),
    ] {
        let net = ReluctanceNetwork::new(&m).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for a in [0.0f64, 10.0, 20.0, 30.0] {
                    for i in 0..361 {
                        let s =
                            AngleState::from_twist((i as f64).to_radians(), 0.0, a.to_radians());
                        acc += net.evaluate(&s).unwrap().torques.motor_nm;
                    }
                }
                acc
            })
        });
    }
    let net = ReluctanceNetwork::new(&proto()).unwrap();
    g.bench_function("torque_map_build_default", |b| {
        b.iter(|| TorqueMap::build(&net, &TorqueMapOptions::default()).unwrap())
    });
    g.bench_function("torque_map_slice_static_36x4_alpha30", |b| {
        b.iter(|| TorqueMap::slice(&net, 30f64.to_radians(), 36, 4).unwrap())
    });
    // the map of a study row with a dynamic run at α = 30° (`build_coupling_for_alpha`)
    g.bench_function("torque_map_build_row_3alpha_30", |b| {
        let opts = TorqueMapOptions {
            alpha_points: 3,
            alpha_max_rad: 30f64.to_radians(),
            ..Default::default()
        };
        b.iter(|| TorqueMap::build(&net, &opts).unwrap())
    });
    // the map of a study row without one (`build_coupling_static`): propeller torque alone
    g.bench_function("torque_map_propeller_slice_36x4_alpha30", |b| {
        b.iter(|| TorqueMap::propeller_slice(&net, 30f64.to_radians(), 36, 4).unwrap())
    });
    let map = TorqueMap::build(&net, &TorqueMapOptions::default()).unwrap();
    g.finish();
    let s = AngleState::from_twist(0.2, 0.3, 0.35);
    c.bench_function("torque_map_lookup", |b| {
        b.iter(|| rmct_core::CouplingLaw::torques(&map, black_box(&s)))
    });
}

criterion_group!(benches, evaluation, maps);
criterion_main!(benches);
