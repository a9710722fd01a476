//! The mesh level on the 24 FEM poses (prints CSV: pose, FEM, mesh, seconds). Exploration and
//! the convergence study of docs/models.md; the asserted version is tests/mesh.rs.
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::{Geometry, MeshModel, MeshResolution};
use std::time::Instant;

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut res = match args.first().map(String::as_str) {
        Some("medium") => MeshResolution::medium(),
        Some("fine") => MeshResolution::fine(),
        _ => MeshResolution::coarse(),
    };
    // optional overrides: gap_cells radial_step_mm polar_step_deg azimuth_cells graded
    // (graded: 0 or 1)
    let o: Vec<f64> = args.iter().skip(1).map(|x| x.parse().unwrap()).collect();
    if o.len() == 5 {
        res.gap_cells = o[0] as usize;
        res.radial_step_m = o[1] * 1e-3;
        res.polar_step_rad = o[2].to_radians();
        res.azimuth_cells = o[3] as usize;
        res.graded = o[4] != 0.0;
    }
    let m = MeshModel::new(g, res).unwrap();
    let csv = include_str!("../../../tests/data/fem/coupling3d_n4_linear.csv");
    println!("# cells {}", m.grid().cells());
    println!("alpha_deg,theta_h_deg,twist_deg,fem_prop,fem_motor,fem_fork,mesh_prop,mesh_motor,mesh_fork,seconds");
    for l in csv.lines().skip(1) {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let s = AngleState::from_twist(v[2].to_radians(), v[1].to_radians(), v[0].to_radians());
        let t0 = Instant::now();
        let r = m.evaluate(&s).unwrap();
        println!(
            "{},{},{},{},{},{},{:.6},{:.6},{:.6},{:.2}",
            v[0],
            v[1],
            v[2],
            v[4],
            v[3],
            v[5],
            r.torques.propeller_nm,
            r.torques.motor_nm,
            r.torques.fork_nm,
            t0.elapsed().as_secs_f64()
        );
    }
}
