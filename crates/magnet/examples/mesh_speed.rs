//! Seconds per pose of the mesh level, per solver, at a resolution: `cargo run --release -p
//! rmct-magnet --example mesh_speed -- [coarse|medium|fine]`.
use rmct_core::{AngleState, Design};
use rmct_magnet::{Geometry, MeshModel, MeshResolution, MeshSolver};
use std::time::Instant;

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let res = match std::env::args().nth(1).as_deref() {
        Some("coarse") => MeshResolution::coarse(),
        Some("fine") => MeshResolution::fine(),
        _ => MeshResolution::medium(),
    };
    let s = AngleState::from_twist(10f64.to_radians(), 22.5f64.to_radians(), 30f64.to_radians());
    for solver in [MeshSolver::Multigrid, MeshSolver::Mic] {
        let m = MeshModel::new(g.clone(), res).unwrap().with_solver(solver);
        let t0 = Instant::now();
        let fr = m.fractions(&s);
        let t1 = Instant::now();
        let r = m.evaluate(&s).unwrap();
        let t2 = Instant::now();
        drop(fr);
        println!(
            "{solver:?}: fractions {:.3} s, evaluate {:.3} s, {} iterations, propeller {:.6} fork {:.6}",
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64(),
            r.iterations,
            r.torques.propeller_nm,
            r.torques.fork_nm
        );
    }
}
