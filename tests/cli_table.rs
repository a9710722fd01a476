//! The `table` coupling through the command line. A table sampled from the FEM fit (eq. 15) on
//! a full grid reproduces the fit in `studies torque` (at its nodes to 1e-9 N·m, between them to
//! the spline error), and runs in `studies simulate` (reduced and rigid) and `studies run` with
//! the speeds of the fit; the table path is relative to the design file. Each malformed table
//! gets one error line naming the file, the line and the column, and exit 2.

use assert_cmd::Command;
use rmct_core::{AngleState, CouplingLaw, FemFit};
use std::path::{Path, PathBuf};

const DESIGN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/chocron2014.toml");

fn studies() -> Command {
    Command::cargo_bin("studies").expect("the studies binary is built")
}

/// Writes `dir/table.csv` sampled from the prototype's FEM fit and `dir/design.toml` (the
/// prototype plus `[coupling_table] file = "table.csv"`, relative).
fn fit_table(dir: &Path, alphas: &[f64], thetas: &[f64], twist_step: f64) -> PathBuf {
    let law = FemFit::default();
    let mut csv = String::from(
        "alpha_deg,theta_h_deg,twist_deg,motor_torque_nm,propeller_torque_nm,fork_torque_nm\n",
    );
    let n = (90.0 / twist_step).round() as usize;
    for &a in alphas {
        for &h in thetas {
            for k in 0..n {
                let d = -45.0 + k as f64 * twist_step;
                let t = law.torques(&AngleState::from_twist(
                    d.to_radians(),
                    h.to_radians(),
                    a.to_radians(),
                ));
                csv.push_str(&format!(
                    "{a},{h},{d},{},{},{}\n",
                    t.motor_nm, t.propeller_nm, t.fork_nm
                ));
            }
        }
    }
    std::fs::write(dir.join("table.csv"), csv).unwrap();
    design_with(dir, "table.csv")
}

fn design_with(dir: &Path, file: &str) -> PathBuf {
    let text = std::fs::read_to_string(DESIGN).unwrap()
        + &format!("\n[coupling_table]\nfile = \"{file}\"\npole_count = 4\n");
    let p = dir.join("design.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

#[test]
fn table_of_the_fit_reproduces_it_in_torque_simulate_and_run() {
    let dir = tempfile::tempdir().unwrap();
    let design = fit_table(
        dir.path(),
        &[0.0, 10.0, 20.0, 30.0],
        &[0.0, 22.5, 45.0, 67.5],
        5.0,
    );
    // torque: at the nodes (5° twist steps) to 1e-9, between them to the spline error
    let fit = FemFit::default();
    for (step, tol) in [("5", 1e-9), ("2.5", 1e-3)] {
        let out = studies()
            .args(["torque"])
            .arg(&design)
            .args([
                "--coupling",
                "table",
                "--alpha-deg",
                "0,30",
                "--theta-h-deg",
                "0,22.5",
            ])
            .args(["--step-deg", step])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let r = rows(&String::from_utf8(out.stdout).unwrap());
        assert_eq!(
            r.len(),
            2 * 2 * (90.0 / step.parse::<f64>().unwrap() + 1.0) as usize
        );
        for row in r {
            let t = fit.torques(&AngleState::from_twist(
                row[2].to_radians(),
                row[1].to_radians(),
                row[0].to_radians(),
            ));
            assert!((row[4] - t.propeller_nm).abs() < tol, "{row:?} vs {t:?}");
        }
    }
    // simulate, both models: the table's speeds are the fit's
    for (model, duration, tol_rpm) in [("reduced", "2", 0.2), ("rigid", "0.6", 0.5)] {
        let mut finals = Vec::new();
        for coupling in ["fem-fit", "table"] {
            let out = studies()
                .arg("simulate")
                .arg(&design)
                .args([
                    "--model",
                    model,
                    "--coupling",
                    coupling,
                    "--alpha-deg",
                    "30",
                ])
                .args(["--duration", duration])
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let r = rows(&String::from_utf8(out.stdout).unwrap());
            finals.push(r.last().unwrap().clone());
        }
        // column 2 of the time series is omega_h [r/min]
        let (a, b) = (&finals[0], &finals[1]);
        eprintln!("{model}: omega_h fem-fit {} table {} r/min", a[2], b[2]);
        assert!(
            a[2] > 100.0 && (a[2] - b[2]).abs() < tol_rpm,
            "{model}: {a:?} vs {b:?}"
        );
    }
    // α beyond the table is refused up front
    let out = studies()
        .arg("simulate")
        .arg(&design)
        .args(["--coupling", "table", "--alpha-deg", "35"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("--alpha-deg") && err.contains("|alpha| <= 30 deg"),
        "{err}"
    );
    // run: a study on the table design (its file relative to the design), α = 0 and 30°, the
    // same study with the fit: the static metrics agree to the interpolation error
    let run = |coupling: &str| {
        let study = dir.path().join(format!("{coupling}.toml"));
        std::fs::write(
            &study,
            format!(
                "name = \"{coupling}\"\nbase_design = \"{}\"\n[models]\ncoupling = \"{coupling}\"\ndynamic = \"none\"\n[sweep]\n\"propeller.inertia_z_kg_m2\" = [2e-5, 3e-5]\n[metrics]\ncompute = [\"stiffness_nm_per_rad\", \"slip_torque_nm\"]\nalpha_deg = [0, 30]\n",
                design.display()
            ),
        )
        .unwrap();
        let out_dir = dir.path().join(coupling);
        studies()
            .args(["run"])
            .arg(&study)
            .args(["-q", "--out"])
            .arg(&out_dir)
            .assert()
            .success();
        rows(&std::fs::read_to_string(out_dir.join("results.csv")).unwrap())
    };
    let (table, fit) = (run("table"), run("fem-fit"));
    assert_eq!(table.len(), 4);
    for (t, f) in table.iter().zip(&fit) {
        assert!(
            (t[3] - f[3]).abs() < 5e-3 * f[3],
            "stiffness {t:?} vs {f:?}"
        );
        assert!(
            (t[4] - f[4]).abs() < 1e-3 * f[4],
            "slip torque {t:?} vs {f:?}"
        );
    }
}

fn malformed(name: &str, csv: &str) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), csv).unwrap();
    let design = design_with(dir.path(), name);
    let out = studies()
        .arg("torque")
        .arg(&design)
        .args(["--coupling", "table"])
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// `n` rows of a half-period slice at α (twist 0, 5, …).
fn slice(alpha: f64, n: usize) -> String {
    (0..n)
        .map(|k| {
            let d = 5.0 * k as f64;
            let t = 0.2 * (4.0 * d.to_radians()).sin();
            format!("{alpha},0,{d},{},{}\n", -t, t)
        })
        .collect()
}

const HEAD: &str = "alpha_deg,theta_h_deg,twist_deg,motor_torque_nm,propeller_torque_nm\n";

#[test]
fn each_malformed_table_gets_one_error_line_naming_file_line_and_column_and_exit_2() {
    let good = format!("{HEAD}{}{}", slice(0.0, 10), slice(30.0, 10));
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "missing_column.csv",
            "alpha_deg,theta_h_deg,twist_deg,motor_torque_nm\n0,0,0,0\n".into(),
            "missing_column.csv:1: `propeller_torque_nm`: missing column",
        ),
        (
            "short_row.csv",
            good.replacen("0,0,5,", "0,5,", 1),
            "short_row.csv:3: 4 fields, the header has 5",
        ),
        (
            "not_a_number.csv",
            good.replacen("30,0,10,", "30,0,ten,", 1),
            "not_a_number.csv:14: `twist_deg`: `ten` is not a number",
        ),
        (
            "non_finite.csv",
            good.replacen("0,0,0,-0,0", "0,0,0,NaN,0", 1),
            "non_finite.csv:2: `motor_torque_nm`: must be a finite number, got NaN",
        ),
        (
            "huge_torque.csv",
            good.replacen("0,0,0,-0,0", "0,0,0,-0,1e308", 1),
            "huge_torque.csv:2: `propeller_torque_nm`: |1e308| N·m exceeds 1e6 N·m",
        ),
        (
            "duplicate.csv",
            format!("{HEAD}{}0,0,45,0,0\n{}", slice(0.0, 10), slice(30.0, 10)),
            "duplicate.csv:12: duplicate pose (alpha, theta_h, twist) = (0, 0, 45) deg, first at line 11",
        ),
        (
            "unsorted.csv",
            format!("{HEAD}{}{}", slice(30.0, 10), slice(0.0, 10)),
            "unsorted.csv:12: `alpha_deg`: decreases: rows must be sorted",
        ),
        (
            "ragged.csv",
            format!("{HEAD}{}{}", slice(0.0, 10), slice(30.0, 9)),
            "ragged.csv:12: not a full grid: alpha = 30 deg, theta_h = 0 deg has twist nodes [0, 5, 10, …, 40] deg (9 nodes)",
        ),
        (
            "few_twist.csv",
            format!("{HEAD}0,0,0,0,0\n0,0,30,0,0\n0,0,60,0,0\n"),
            "few_twist.csv:2: `twist_deg`: 3 twist point(s) per period [0, 30, 60] deg, need at least 4",
        ),
        (
            "no_rows.csv",
            HEAD.to_string(),
            "no_rows.csv:1: no data rows",
        ),
    ];
    for (name, csv, want) in cases {
        let (code, err) = malformed(name, &csv);
        assert_eq!(code, 2, "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(want),
            "{name}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    // the FEM validation table itself is not a grid: the message names the incomplete slice
    let fem = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/fem/coupling3d_n4_linear.csv"
    );
    let dir = tempfile::tempdir().unwrap();
    let design = design_with(dir.path(), fem);
    let out = studies()
        .arg("torque")
        .arg(&design)
        .args(["--coupling", "table"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("coupling3d_n4_linear.csv:24: not a full grid: alpha = 10 deg, theta_h = 0 deg has twist nodes [20] deg"),
        "{err}"
    );
    // a design asking for the table coupling without a table
    let out = studies()
        .args(["torque", DESIGN, "--coupling", "table"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .contains("no [coupling_table] section"));
}

/// A fine twist axis (one θh, 20 000 twist rows: 0.0045° steps) is set up in O(n) (banded
/// periodic spline solve instead of a dense n×n one, which needed 3.2 GB and aborted) and
/// reproduces the fit between its nodes to the spline error (5/384)·h⁴·max|T⁗| ≈ 1e-15 N·m;
/// more twist nodes than the documented limit are refused with exit 2.
#[test]
fn a_table_with_20000_twist_rows_runs_and_one_beyond_the_node_limit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let design = fit_table(dir.path(), &[0.0], &[0.0], 90.0 / 20_000.0);
    let out = studies()
        .arg("torque")
        .arg(&design)
        .args(["--coupling", "table", "--step-deg", "0.3"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    let fit = FemFit::default();
    let r = rows(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(r.len(), 301);
    for row in r {
        let t = fit.torques(&AngleState::from_twist(row[2].to_radians(), 0.0, 0.0));
        assert!((row[4] - t.propeller_nm).abs() < 1e-9, "{row:?} vs {t:?}");
    }
    // beyond rmct_table's MAX_TWIST_NODES (65 536)
    let design = fit_table(dir.path(), &[0.0], &[0.0], 90.0 / 70_000.0);
    let out = studies()
        .arg("torque")
        .arg(&design)
        .args(["--coupling", "table"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("table.csv") && err.contains("twist_deg") && err.contains("65536"),
        "{err}"
    );
}
