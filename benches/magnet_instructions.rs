//! Fixed-work driver for instruction counts (deterministic on a shared machine, unlike wall
//! time): `perf stat -e instructions target/release/deps/magnet_instructions-* CASE COUNT`, or
//! `valgrind --tool=callgrind`. CASE: `n4_linear`, `n4_saturating`, `n12_saturating` (COUNT
//! evaluations at the bench state of `benches/magnet.rs`), `n4_propeller` (COUNT saturating
//! `ReluctanceNetwork::propeller_torque_nm`, the propeller torque alone) or `map` (COUNT
//! default TorqueMap builds of the prototype). Without arguments (as `cargo bench` runs it) it does nothing.
use rmct_core::design::{magnetics::SteelModel, Design, MagneticsDesign};
use rmct_core::AngleState;
use rmct_magnet::{ReluctanceNetwork, TorqueMap, TorqueMapOptions};
use std::hint::black_box;

const PROTO: &str = include_str!("../geometry/chocron2014.toml");

fn proto() -> MagneticsDesign {
    Design::from_toml_str(PROTO).unwrap().magnetics.unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let (Some(case), Some(count)) = (args.first(), args.get(1)) else {
        return;
    };
    let count: usize = count.parse().expect("COUNT");
    let mut m = proto();
    match case.as_str() {
        "n4_linear" => {
            m.steel.model = SteelModel::Constant;
            m.steel.relative_permeability.value = 800.0;
        }
        "n4_saturating" | "map" | "n4_propeller" => {}
        "n12_saturating" => {
            m.pole_count = 12;
            m.magnet_thickness_mm.value = 4.0;
            m.limb_span_deg.value = 18.0;
        }
        other => panic!("unknown case {other}"),
    }
    let net = ReluctanceNetwork::new(&m).unwrap();
    let s = AngleState::from_twist(0.2, 0.3, 0.35);
    let mut acc = 0.0;
    for _ in 0..count {
        if case == "map" {
            let map = TorqueMap::build(&net, &TorqueMapOptions::default()).unwrap();
            acc += rmct_core::CouplingLaw::torques(&map, &s).motor_nm;
        } else if case == "n4_propeller" {
            acc += net.propeller_torque_nm(black_box(&s)).unwrap();
        } else {
            acc += net.evaluate(black_box(&s)).unwrap().torques.motor_nm;
        }
    }
    println!("{acc:e}");
}
