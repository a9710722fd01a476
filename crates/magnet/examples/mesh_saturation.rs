//! The mesh level with saturating steel against linear steel, and the fast network's same
//! comparison: `cargo run --release -p rmct-magnet --example mesh_saturation --
//! [coarse|medium|fine] [twist_deg|sequence]`. The prototype (`geometry/chocron2014.toml`, Roschke AISI
//! 430 steel as shipped) and the same geometry with linear steel μr = 1000 and 274 (the law's μr at B = 0), at α = 0, θh = 0:
//! propeller torque at the twist (default 2°), the secant stiffness T/twist, the linear solves of
//! the saturation iteration, CG iterations and CPU seconds per pose (single-threaded). With
//! `sequence`: a twist sweep cold against warm-started ([`sequence`]).
use rmct_core::{AngleState, Design};
use rmct_magnet::{Geometry, MeshModel, MeshResolution, ReluctanceNetwork, Steel};

fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let mut args = std::env::args().skip(1);
    let res = match args.next().as_deref() {
        Some("coarse") => MeshResolution::coarse(),
        Some("fine") => MeshResolution::fine(),
        _ => MeshResolution::medium(),
    };
    let arg = args.next();
    if arg.as_deref() == Some("sequence") {
        sequence(&g, res);
        return;
    }
    let twist_deg: f64 = arg.and_then(|x| x.parse().ok()).unwrap_or(2.0);
    let s = AngleState::from_twist(twist_deg.to_radians(), 0.0, 0.0);
    for (name, steel) in [
        ("linear mu_r = 1000", Steel::Constant { mu_r: 1000.0 }),
        ("linear mu_r = 274", Steel::Constant { mu_r: 274.0 }),
        ("Roschke AISI 430", g.steel),
    ] {
        let mut gs = g.clone();
        gs.steel = steel;
        let m = MeshModel::new(gs.clone(), res).unwrap();
        let t0 = cpu_s();
        let r = m.evaluate(&s).unwrap();
        let dt = cpu_s() - t0;
        let net = ReluctanceNetwork::from_geometry(gs).evaluate(&s).unwrap();
        println!(
            "{name:20}: mesh {:.7} N.m ({:.4} N.m/rad), {} solves, {} CG, {:.2} s, max B {:.2} T | network {:.5} N.m ({:.4} N.m/rad)",
            r.torques.propeller_nm,
            r.torques.propeller_nm / twist_deg.to_radians(),
            r.saturation_iterations,
            r.iterations,
            dt,
            r.steel_max_b_t,
            net.torques.propeller_nm,
            net.torques.propeller_nm / twist_deg.to_radians(),
        );
    }
}

/// A twist sweep 0, 5, …, 20° at α = 0 of the prototype (Roschke steel), single-threaded: every
/// pose from a cold start, then the poses in order, each from the previous pose's potential and
/// steel permeabilities ([`MeshModel::evaluate_sequence`]); CPU seconds and linear solves per
/// pose and the largest propeller-torque difference over the peak.
fn sequence(g: &Geometry, res: MeshResolution) {
    let m = MeshModel::new(g.clone(), res).unwrap();
    let poses: Vec<AngleState> = (0..5)
        .map(|k| AngleState::from_twist((5.0 * k as f64).to_radians(), 0.0, 0.0))
        .collect();
    let t0 = cpu_s();
    let cold: Vec<_> = poses.iter().map(|s| m.evaluate(s).unwrap()).collect();
    let t1 = cpu_s();
    let mut warm = rmct_magnet::MeshWarmStart::default();
    let seq: Vec<_> = poses
        .iter()
        .map(|s| m.evaluate_sequence(s, &mut warm).unwrap())
        .collect();
    let t2 = cpu_s();
    let peak = cold
        .iter()
        .fold(0.0f64, |a, r| a.max(r.torques.propeller_nm.abs()));
    let diff = cold.iter().zip(&seq).fold(0.0f64, |a, (x, y)| {
        a.max((x.torques.propeller_nm - y.torques.propeller_nm).abs())
    });
    let solves = |v: &[rmct_magnet::MeshSolution]| -> Vec<usize> {
        v.iter().map(|r| r.saturation_iterations).collect()
    };
    println!(
        "sequence of {} poses: cold {:.2} s per pose, solves {:?}; warm {:.2} s per pose, solves {:?}; largest torque difference {:.1e} of the peak {:.4} N.m",
        poses.len(),
        (t1 - t0) / poses.len() as f64,
        solves(&cold),
        (t2 - t1) / poses.len() as f64,
        solves(&seq),
        diff / peak,
        peak
    );
}
