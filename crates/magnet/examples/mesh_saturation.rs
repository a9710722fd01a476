//! The mesh level with saturating steel against linear steel, and the fast network's same
//! comparison: `cargo run --release -p rmct-magnet --example mesh_saturation --
//! [coarse|medium|fine] [twist_deg]`. The prototype (`geometry/chocron2014.toml`, Roschke AISI
//! 430 steel as shipped) and the same geometry with linear steel μr = 1000 and 274 (the law's μr at B = 0), at α = 0, θh = 0:
//! propeller torque at the twist (default 2°), the secant stiffness T/twist, the linear solves of
//! the saturation iteration, CG iterations and CPU seconds per pose (single-threaded).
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
    let twist_deg: f64 = args.next().and_then(|x| x.parse().ok()).unwrap_or(2.0);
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
            "{name:20}: mesh {:.5} N.m ({:.4} N.m/rad), {} solves, {} CG, {:.2} s, max B {:.2} T | network {:.5} N.m ({:.4} N.m/rad)",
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
