//! Fork torque at the α = 10° and 20° FEM poses (twist 20°, θh = 0) at a resolution given on the
//! command line: gap_cells radial_step_mm polar_step_deg azimuth_cells [graded
//! (0 or 1)]. Exploration for the grading study of docs/models.md.
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::{Geometry, MeshModel, MeshResolution};
use std::time::Instant;

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    let mut res = MeshResolution::medium();
    res.gap_cells = a[0] as usize;
    res.radial_step_m = a[1] * 1e-3;
    res.polar_step_rad = a[2].to_radians();
    res.azimuth_cells = a[3] as usize;
    res.graded = a.get(4).is_some_and(|&x| x != 0.0);
    let m = MeshModel::new(g, res).unwrap();
    let gr = m.grid();
    print!(
        "cells {} ({} x {} x {})",
        gr.cells(),
        gr.n_r(),
        gr.n_theta(),
        gr.n_phi
    );
    for (alpha, fem) in [(10.0f64, -0.0098), (20.0, -0.0421)] {
        let s = AngleState::from_twist(20f64.to_radians(), 0.0, alpha.to_radians());
        let t0 = Instant::now();
        let r = m.evaluate(&s).unwrap();
        print!(
            " | a{}: fork {:.5} ({:+.1} %) prop {:.4} {:.1}s",
            alpha,
            r.torques.fork_nm,
            100.0 * (r.torques.fork_nm / fem - 1.0),
            r.torques.propeller_nm,
            t0.elapsed().as_secs_f64()
        );
    }
    println!();
}
