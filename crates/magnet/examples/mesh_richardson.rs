//! Richardson extrapolation of the mesh level against the fine mesh and the 3-D FEM, at the 24
//! poses of `tests/data/fem/coupling3d_n4_linear.csv`: `cargo run --release -p rmct-magnet
//! --example mesh_richardson`. Solves the coarse, medium and fine meshes (multigrid, the poses
//! in parallel) and prints, per pose, the propeller and fork torques of each mesh, of the
//! extrapolations R(coarse, medium) and R(medium, fine) and of the FEM, then the RMS of each
//! against the fine mesh and against the FEM, in % of the FEM's peak.
use rmct_core::{AngleState, Design};
use rmct_magnet::mesh::richardson::{cell_size, extrapolate};
use rmct_magnet::{Geometry, MeshModel, MeshResolution};

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let csv = include_str!("../../../tests/data/fem/coupling3d_n4_linear.csv");
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let c = [
        col("alpha_deg"),
        col("theta_h_deg"),
        col("twist_deg"),
        col("propeller_torque_nm"),
        col("fork_torque_nm"),
    ];
    let rows: Vec<Vec<f64>> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|x| x.trim().parse().unwrap()).collect())
        .collect();
    let poses: Vec<AngleState> = rows
        .iter()
        .map(|v| {
            AngleState::from_twist(
                v[c[2]].to_radians(),
                v[c[1]].to_radians(),
                v[c[0]].to_radians(),
            )
        })
        .collect();
    let levels = [
        MeshResolution::coarse(),
        MeshResolution::medium(),
        MeshResolution::fine(),
    ];
    let mut torques = Vec::new(); // per level, per pose: [propeller, fork]
    let mut h = Vec::new();
    for res in levels {
        let m = MeshModel::new(g.clone(), res).unwrap();
        h.push(cell_size(&m));
        let t0 = std::time::Instant::now();
        let t: Vec<[f64; 2]> = m
            .evaluate_poses(&poses)
            .into_iter()
            .map(|r| {
                let t = r.unwrap().torques;
                [t.propeller_nm, t.fork_nm]
            })
            .collect();
        eprintln!(
            "{} cells: {:.1} s wall for {} poses",
            m.grid().cells(),
            t0.elapsed().as_secs_f64(),
            poses.len()
        );
        torques.push(t);
    }
    let rich = |a: usize, b: usize| -> Vec<[f64; 2]> {
        (0..poses.len())
            .map(|k| [0, 1].map(|q| extrapolate(torques[a][k][q], h[a], torques[b][k][q], h[b])))
            .collect()
    };
    let (rcm, rmf) = (rich(0, 1), rich(1, 2));
    let fem: Vec<[f64; 2]> = rows.iter().map(|v| [v[c[3]], v[c[4]]]).collect();
    println!("alpha,theta_h,twist,coarse,medium,fine,r_coarse_medium,r_medium_fine,fem,fork_medium,fork_fine,fork_r_coarse_medium,fork_r_medium_fine,fork_fem");
    for k in 0..poses.len() {
        let v = &rows[k];
        println!(
            "{},{},{},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5}",
            v[c[0]],
            v[c[1]],
            v[c[2]],
            torques[0][k][0],
            torques[1][k][0],
            torques[2][k][0],
            rcm[k][0],
            rmf[k][0],
            fem[k][0],
            torques[1][k][1],
            torques[2][k][1],
            rcm[k][1],
            rmf[k][1],
            fem[k][1]
        );
    }
    let peak = fem.iter().fold(0.0f64, |a, t| a.max(t[0].abs()));
    let rms = |a: &[[f64; 2]], b: &[[f64; 2]], q: usize| {
        100.0
            * (a.iter()
                .zip(b)
                .map(|(x, y)| (x[q] - y[q]).powi(2))
                .sum::<f64>()
                / a.len() as f64)
                .sqrt()
            / peak
    };
    let set: [(&str, &[[f64; 2]]); 5] = [
        ("coarse", &torques[0]),
        ("medium", &torques[1]),
        ("fine", &torques[2]),
        ("R(coarse, medium)", &rcm),
        ("R(medium, fine)", &rmf),
    ];
    println!("RMS in % of the FEM peak {peak}: propeller vs fine, vs FEM; fork vs fine, vs FEM");
    for (name, t) in set {
        println!(
            "{name}: {:.2} / {:.2}; {:.2} / {:.2}",
            rms(t, &torques[2], 0),
            rms(t, &fem, 0),
            rms(t, &torques[2], 1),
            rms(t, &fem, 1)
        );
    }
}
