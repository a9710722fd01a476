//! The optimiser against a dense grid on a three-variable coupling problem
//! (studies/optimize_gap_limb_magnet.toml: reluctance network, N = 4): maximise the slip torque at α = 30° and minimise the magnet mass over the air gap,
//! the limb span and the magnet thickness (the ranges of studies/gap_limb_magnet_1000.toml,
//! where every design is valid), with the lowest magnet B ≥ 0.4 T. The 20 × 20 × 20 grid's
//! feasible front sets the normalisation (ideal 0, nadir 1, reference 1.1); NSGA-II with
//! 40 designs × (1 + 19) generations (800 evaluations, 1/10 of the grid's) must reach 98 % of
//! the grid front's hypervolume.
//!
//! About 4 minutes on two shared cores (the grid is 90 % of it): run with `RMCT_LONG=1 cargo test --release --test
//! optimize_vs_grid -- --nocapture` (it prints the numbers of README.md, "Optimisation").

use rmct::optimize::{hypervolume, pareto_filter};
use rmct::study::optimize::{optimize, OptimizeOptions, OptimizeStudy, Quiet};
use rmct::study::{LoadOptions, Runner, Study};
use std::path::Path;

const COMMON: &str = r#"
name = "NAME"
base_design = "DESIGN"

[models]
coupling = "reluctance"
"#;

const GRID: &str = r#"
[sweep]
"magnetics.air_gap_mm" = { start = 1.0, stop = 2.6, steps = 20 }
"magnetics.limb_span_deg" = { start = 40.0, stop = 58.0, steps = 20 }
"magnetics.magnet_thickness_mm" = { start = 5.0, stop = 10.0, steps = 20 }

[metrics]
compute = ["slip_torque_nm", "magnet_mass_kg", "magnet_min_b_t"]
alpha_deg = [30]
"#;

/// (−slip, mass) of the feasible rows of a CSV with these metric columns.
fn points(csv: &Path, slip: &str, mass: &str, b: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| {
        head.iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    let (s, m, bb) = (col(slip), col(mass), col(b));
    lines
        .filter_map(|l| {
            let r: Vec<&str> = l.split(',').collect();
            let v = |c: usize| r.get(c)?.parse::<f64>().ok();
            let (s, m, b) = (v(s)?, v(m)?, v(bb)?);
            (b >= 0.4).then(|| vec![-s, m])
        })
        .collect()
}

#[test]
fn nsga2_reaches_98_pct_of_the_grid_front_with_a_tenth_of_its_evaluations() {
    if std::env::var("RMCT_LONG").is_err() {
        eprintln!("skipped: set RMCT_LONG=1");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let design = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/chocron2014.toml");
    let text =
        |name: &str, body: &str| COMMON.replace("NAME", name).replace("DESIGN", design) + body;
    let t0 = std::time::Instant::now();
    let grid_path = dir.path().join("grid.toml");
    let grid = Study::from_source(&grid_path, text("grid", GRID)).unwrap();
    assert_eq!(grid.point_count(), 8000);
    let s = Runner::new(&grid, dir.path().join("grid"))
        .jobs(2)
        .run()
        .unwrap();
    assert_eq!(s.failed, 0);
    let grid_s = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    let opt_path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/optimize_gap_limb_magnet.toml");
    let os = OptimizeStudy::load(&opt_path, &LoadOptions::default()).unwrap();
    let out = dir.path().join("opt");
    let options = OptimizeOptions {
        jobs: 2,
        resume: false,
        export_designs: false,
        stop: Default::default(),
    };
    let summary = optimize(&os, &out, &options, &mut Quiet).unwrap();
    let opt_s = t1.elapsed().as_secs_f64();
    assert_eq!(summary.evaluations, 800);
    let g = points(
        &dir.path().join("grid/results.csv"),
        "slip_torque_nm",
        "magnet_mass_kg",
        "magnet_min_b_t",
    );
    let o = points(
        &out.join("history.csv"),
        "slip_torque_nm@30deg",
        "magnet_mass_kg@30deg",
        "magnet_min_b_t@30deg",
    );
    let front: Vec<Vec<f64>> = pareto_filter(&g)
        .into_iter()
        .map(|i| g[i].clone())
        .collect();
    let lo: Vec<f64> = (0..2)
        .map(|k| front.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min))
        .collect();
    let hi: Vec<f64> = (0..2)
        .map(|k| front.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max))
        .collect();
    let norm = |pts: &[Vec<f64>]| -> Vec<Vec<f64>> {
        pts.iter()
            .map(|p| (0..2).map(|k| (p[k] - lo[k]) / (hi[k] - lo[k])).collect())
            .collect()
    };
    let r = [1.1, 1.1];
    let hv_grid = hypervolume(&norm(&g), &r);
    let hv_opt = hypervolume(&norm(&o), &r);
    eprintln!(
        "grid: 8000 evaluations, {} feasible, front {} points, HV {hv_grid:.5}, {grid_s:.1} s; \
         NSGA-II: {} evaluations, {} feasible, front {}, HV {hv_opt:.5} = {:.2} % of the grid's, {opt_s:.1} s",
        g.len(),
        front.len(),
        summary.evaluations,
        summary.feasible,
        summary.front_size,
        100.0 * hv_opt / hv_grid
    );
    assert!(hv_opt >= 0.98 * hv_grid, "{hv_opt} of {hv_grid}");
}
