//! Exploration: the mesh level at a few FEM poses (prints; not part of the suite).
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::{Geometry, MeshModel, MeshResolution};
use std::time::Instant;

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let which = std::env::args().nth(1).unwrap_or("coarse".into());
    let res = match which.as_str() {
        "medium" => MeshResolution::medium(),
        "fine" => MeshResolution::fine(),
        _ => MeshResolution::coarse(),
    };
    let m = MeshModel::new(g, res).unwrap();
    println!("cells {} (r {} θ {} φ {})", m.grid().cells(), m.grid().n_r(), m.grid().n_theta(), m.grid().n_phi);
    for (a, th, tw) in [(0.0, 0.0, 5.0), (0.0, 0.0, 10.0), (0.0, 0.0, 20.0), (30.0, 0.0, 10.0), (30.0, 0.0, 20.0)] {
        let s = AngleState::from_twist(f64::to_radians(tw), f64::to_radians(th), f64::to_radians(a));
        let t0 = Instant::now();
        let r = m.evaluate(&s).unwrap();
        println!(
            "α {a} θh {th} tw {tw}: prop {:.4} motor {:.4} fork {:.4} W' {:.5} it {} {:.2}s",
            r.torques.propeller_nm, r.torques.motor_nm, r.torques.fork_nm, r.coenergy_j, r.iterations,
            t0.elapsed().as_secs_f64()
        );
    }
}
