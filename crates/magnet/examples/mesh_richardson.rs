//! The mesh level's convergence and its Richardson extrapolation against a 3-D FEM table:
//! `cargo run --release -p rmct-magnet --example mesh_richardson -- [DESIGN.toml FEM.csv [LEVEL...]]`.
//! A LEVEL is a preset (`coarse`, `medium`, `fine`) or a scale s of the medium mesh's family
//! (`MeshResolution::refined`: every cell size times s); the default is the FEM table
//! (`geometry/fem_n4.toml`, `tests/data/fem/coupling3d_n4_linear.csv`) at the scales 1, 2/3, 4/9.
//! Solves every level at the table's poses (multigrid, the poses in parallel) and prints, per
//! pose, the propeller and fork torques of each level, of the O(h) extrapolation R of each pair
//! of consecutive levels and of the FEM; then, for each, the RMS against the finest level and
//! against the FEM in % of the FEM's peak, and the largest |propeller torque|; and, with three
//! levels or more, the ratio by which the propeller torques' differences shrink from one pair of
//! the three finest to the next (docs/models.md, "Richardson extrapolation").
use rmct_core::{AngleState, Design};
use rmct_magnet::mesh::richardson::{cell_size, extrapolate};
use rmct_magnet::{Geometry, MeshModel, MeshResolution};

fn level(name: &str) -> MeshResolution {
    match name {
        "coarse" => MeshResolution::coarse(),
        "medium" => MeshResolution::medium(),
        "fine" => MeshResolution::fine(),
        s => {
            let s: f64 = s
                .parse()
                .unwrap_or_else(|_| panic!("level {s}: coarse, medium, fine or a scale"));
            MeshResolution::medium().refined(s)
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (design, csv) = match &args[..] {
        [d, c, ..] => (
            std::fs::read_to_string(d).unwrap(),
            std::fs::read_to_string(c).unwrap(),
        ),
        _ => (
            include_str!("../../../geometry/fem_n4.toml").to_string(),
            include_str!("../../../tests/data/fem/coupling3d_n4_linear.csv").to_string(),
        ),
    };
    let names: Vec<String> = if args.len() > 2 {
        args[2..].to_vec()
    } else {
        ["1", "0.6666666666666666", "0.4444444444444444"]
            .map(String::from)
            .to_vec()
    };
    let d = Design::from_toml_str(&design).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n);
    let c = [col("alpha_deg"), col("theta_h_deg"), col("twist_deg")].map(Option::unwrap);
    let (ch, cf) = (col("propeller_torque_nm").unwrap(), col("fork_torque_nm"));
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
    // per level, per pose: [propeller, fork]
    let mut sets: Vec<(String, Vec<[f64; 2]>)> = Vec::new();
    let mut h = Vec::new();
    for name in &names {
        let m = MeshModel::new(g.clone(), level(name)).unwrap();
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
            "{name}: {} cells, {:.1} s wall for {} poses",
            m.grid().cells(),
            t0.elapsed().as_secs_f64(),
            poses.len()
        );
        sets.push((name.clone(), t));
    }
    let n = sets.len();
    let finest = sets[n - 1].1.clone();
    for i in 0..n - 1 {
        let r: Vec<[f64; 2]> = (0..poses.len())
            .map(|k| {
                [0, 1].map(|q| extrapolate(sets[i].1[k][q], h[i], sets[i + 1].1[k][q], h[i + 1]))
            })
            .collect();
        sets.push((format!("R({}, {})", names[i], names[i + 1]), r));
    }
    let fem: Vec<[f64; 2]> = rows
        .iter()
        .map(|v| [v[ch], cf.map_or(f64::NAN, |j| v[j])])
        .collect();
    let label: Vec<&str> = sets.iter().map(|s| s.0.as_str()).collect();
    println!(
        "alpha,theta_h,twist,{} (propeller; fork),fem",
        label.join(",")
    );
    for (k, v) in rows.iter().enumerate() {
        let t: Vec<String> = sets
            .iter()
            .map(|s| format!("{:.5}; {:.5}", s.1[k][0], s.1[k][1]))
            .collect();
        println!(
            "{},{},{},{},{:.5}; {:.5}",
            v[c[0]],
            v[c[1]],
            v[c[2]],
            t.join(","),
            fem[k][0],
            fem[k][1]
        );
    }
    let peak = fem.iter().fold(0.0f64, |a, t| a.max(t[0].abs()));
    let rms = |a: &[[f64; 2]], b: &[[f64; 2]], q: usize| {
        let s: f64 = a.iter().zip(b).map(|(x, y)| (x[q] - y[q]).powi(2)).sum();
        100.0 * (s / a.len() as f64).sqrt() / peak
    };
    println!("RMS in % of the FEM peak {peak:.5}: propeller vs finest, vs FEM; fork vs finest, vs FEM; largest |propeller|");
    for (name, t) in &sets {
        let top = t.iter().fold(0.0f64, |a, x| a.max(x[0].abs()));
        println!(
            "{name}: {:.2} / {:.2}; {:.2} / {:.2}; {top:.5} ({:+.1} %)",
            rms(t, &finest, 0),
            rms(t, &fem, 0),
            rms(t, &finest, 1),
            rms(t, &fem, 1),
            100.0 * (top / peak - 1.0)
        );
    }
    if n >= 3 {
        let dist = |a: &[[f64; 2]], b: &[[f64; 2]]| rms(a, b, 0);
        let q = dist(&sets[n - 3].1, &sets[n - 2].1) / dist(&sets[n - 2].1, &sets[n - 1].1);
        println!(
            "differences of the three finest shrink by {q:.2} at the h ratio {:.3}",
            h[n - 2] / h[n - 1]
        );
    }
}
