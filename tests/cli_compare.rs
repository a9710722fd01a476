//! `studies compare`. The FEM fit (eq. 15, sign flipped, paper projection) against the 3-D FEM
//! table gives the RMS computed here independently from the CSV and eq. 15 as printed; a law
//! against a table sampled from itself gives zero errors; the table law of the FEM grid subset
//! reproduces the FEM at its 20 grid poses; the command writes its CSV, markdown and SVG.

use assert_cmd::Command;
use rmct_core::{AngleState, CouplingLaw, FemFit};
use rmct_study::commands::compare::{compare_design_with_table, Comparison};
use rmct_study::model::models::CouplingKind;
use std::f64::consts::PI;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn path(p: &str) -> std::path::PathBuf {
    Path::new(ROOT).join(p)
}

/// Eq. 15 exactly as printed in the paper (Γ_C0).
fn eq15(theta_m: f64, theta_h: f64, alpha: f64) -> f64 {
    let tm = theta_m - (theta_h.tan() * alpha.cos()).atan();
    let tp = theta_m + PI / 2.0 - ((theta_h + PI / 2.0).tan() * alpha.cos()).atan();
    0.115 * alpha.cos().powf(0.5) * ((4.0 * tm).sin() + (4.0 * tp).sin())
}

/// (α, θh, twist) [rad] and the FEM propeller torque of each row.
fn fem_rows() -> Vec<[f64; 4]> {
    let text = std::fs::read_to_string(path("tests/data/fem/coupling3d_n4_linear.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [
                c[0].to_radians(),
                c[1].to_radians(),
                c[2].to_radians(),
                c[4],
            ]
        })
        .collect()
}

#[test]
fn fem_fit_against_the_fem_table_gives_the_independent_rms() {
    let rows = fem_rows();
    // eq. 15 with the restoring sign: T_m = −Γ_C0, T_h = Γ_C0·cos α (eq. 13)
    let (mut sum, mut peak) = (0.0, 0.0f64);
    for [a, h, d, fem] in &rows {
        let prop = eq15(h + d, *h, *a) * a.cos();
        sum += (prop - fem).powi(2);
        peak = peak.max(fem.abs());
    }
    let rms_pct = 100.0 * (sum / rows.len() as f64).sqrt() / peak;
    let c: Comparison = compare_design_with_table(
        &path("tests/data/fem/coupling3d_n4_linear.csv"),
        &path("geometry/chocron2014.toml"),
        CouplingKind::FemFit,
    )
    .unwrap();
    assert_eq!(c.pose_count, 24);
    assert!((c.reference_peak_nm - 0.239512).abs() < 1e-12);
    assert!(
        (c.rms_propeller_pct - rms_pct).abs() < 1e-9,
        "{} vs {rms_pct}",
        c.rms_propeller_pct
    );
    eprintln!("FEM fit vs FEM: RMS {rms_pct:.3} % of the FEM peak");
    // the FEM's secant stiffness 0-5° at α = 0 is 0.046683 N·m / 5° = 0.535 N·m/rad; the fit's
    // is 0.23·sin(20°)/5° = 0.901
    let k0 = c.stiffness_at(0.0).unwrap();
    assert!((k0.reference_nm_per_rad - 0.046769 / 5f64.to_radians()).abs() < 1e-9);
    assert!(
        (k0.candidate_nm_per_rad - 0.23 * (20f64.to_radians()).sin() / 5f64.to_radians()).abs()
            < 1e-9
    );
    // α ratio of the fit: motor-torque peak ∝ cos(α)^0.5 at θh = 0, sampled at 5° steps
    let r = c.alpha_ratio.unwrap();
    assert!(
        r.alpha_deg == 30.0 && r.reference > 0.8 && r.reference < 0.84,
        "{r:?}"
    );
    // θh points at α = 30°, twist 10°: the FEM's three values
    let th: Vec<f64> = c.theta_h.iter().map(|p| p.reference_nm).collect();
    assert_eq!(th, vec![0.133051, 0.140195, 0.122292]);
    // fork torque at the 14 poses with α ≠ 0; the fit's own fork torque is far too weak
    assert_eq!(c.fork.len(), 14);
    assert!(c.fork_worst_pct_at(10.0).unwrap() > 50.0);
}

/// A CSV sampled from `law` on a full grid.
fn sampled_csv(law: &dyn CouplingLaw, file: &Path) {
    let mut csv = String::from(
        "alpha_deg,theta_h_deg,twist_deg,motor_torque_nm,propeller_torque_nm,fork_torque_nm\n",
    );
    for a in [0.0, 15.0, 30.0] {
        for h in [0.0, 22.5, 45.0, 67.5] {
            for k in 0..18 {
                let d = -45.0 + 5.0 * k as f64;
                let t = law.torques(&AngleState::from_twist(
                    f64::to_radians(d),
                    f64::to_radians(h),
                    f64::to_radians(a),
                ));
                csv.push_str(&format!(
                    "{a},{h},{d},{},{},{}\n",
                    t.motor_nm, t.propeller_nm, t.fork_nm
                ));
            }
        }
    }
    std::fs::write(file, csv).unwrap();
}

fn assert_zero(c: &Comparison, tol: f64) {
    assert!(c.rms_propeller_pct < tol, "{c:?}");
    for p in &c.peaks {
        assert!(
            p.error_pct.abs() < tol && p.twist_error_deg.abs() < tol,
            "{p:?}"
        );
    }
    for k in &c.stiffness {
        assert!(k.error_pct.abs() < tol, "{k:?}");
    }
    let r = c.alpha_ratio.unwrap();
    assert!((r.candidate - r.reference).abs() < tol);
    for p in c.theta_h.iter().chain(&c.fork) {
        assert!(p.difference_nm.abs() < tol, "{p:?}");
    }
    assert!(!c.theta_h.is_empty() && !c.fork.is_empty());
}

#[test]
fn a_law_against_a_table_of_itself_gives_zero_errors() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("self.csv");
    sampled_csv(&FemFit::default(), &csv);
    let c = compare_design_with_table(
        &csv,
        &path("geometry/chocron2014.toml"),
        CouplingKind::FemFit,
    )
    .unwrap();
    assert_eq!(c.pose_count, 3 * 4 * 18);
    assert_zero(&c, 1e-9);
    // the table law of that CSV against the CSV: its own nodes, within 1e-9
    let design = dir.path().join("design.toml");
    std::fs::write(
        &design,
        std::fs::read_to_string(path("geometry/chocron2014.toml")).unwrap()
            + "\n[coupling_table]\nfile = \"self.csv\"\npole_count = 4\n",
    )
    .unwrap();
    let t = compare_design_with_table(&csv, &design, CouplingKind::Table).unwrap();
    assert_zero(&t, 1e-9);
}

#[test]
fn compare_command_prints_and_writes_csv_markdown_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["compare"])
        .arg(path("tests/data/fem/coupling3d_n4_linear.csv"))
        .arg(path("geometry/chocron2014_fem_table.toml"))
        .args(["--coupling-b", "table", "--out-dir"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        md,
        std::fs::read_to_string(dir.path().join("compare.md")).unwrap()
    );
    assert!(md.contains("RMS propeller-torque difference"), "{md}");
    // the 20 grid poses are the table law's own nodes: only the 4 others differ
    let csv = std::fs::read_to_string(dir.path().join("compare.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(lines.len(), 24);
    for l in &lines[..20] {
        let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(
            (c[5] - c[6]).abs() < 1e-9 && (c[3] - c[4]).abs() < 1e-9,
            "{l}"
        );
    }
    let svg = std::fs::read_to_string(dir.path().join("compare.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("polyline"));
    // two designs over a grid (fem-fit against itself): zero
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["compare"])
        .arg(path("geometry/chocron2014.toml"))
        .arg(path("geometry/chocron2014.toml"))
        .args(["--theta-h-deg", "0,22.5", "--step-deg", "5"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains("= 0.00 % of the reference peak"));
    // bad input: a missing file, exit 2 with one line
    let out = Command::cargo_bin("studies")
        .unwrap()
        .args(["compare", "no_such.csv"])
        .arg(path("geometry/chocron2014.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("error: no_such.csv") && err.lines().count() == 1,
        "{err}"
    );
}

/// The network against the FEM, through `studies compare` (the command users run on their own FEM
/// results): the uncalibrated reluctance network of the FEM's geometry (`geometry/fem_n4.toml`,
/// constant μr 1000, no leakage factor) against the 3-D FEM table, at the bounds of docs/models.md for the
/// items the network meets (docs/models.md says why the other three miss).
#[test]
fn reluctance_network_of_the_fem_geometry_against_the_fem_table() {
    let c = compare_design_with_table(
        &path("tests/data/fem/coupling3d_n4_linear.csv"),
        &path("geometry/fem_n4.toml"),
        CouplingKind::Reluctance,
    )
    .unwrap();
    assert_eq!(c.pose_count, 24);
    // met: RMS ≤ 10 % of the FEM peak; peak within 10 % and 2°; stiffness 0–5° at α = 0 within
    // 20 %; fork torque within 20 % at α = 10° and 20°
    assert!(c.rms_propeller_pct <= 10.0, "RMS {} %", c.rms_propeller_pct);
    let p0 = c.peak_at(0.0).unwrap();
    assert!(
        p0.error_pct.abs() <= 10.0 && p0.twist_error_deg.abs() <= 2.0,
        "{p0:?}"
    );
    let k0 = c.stiffness_at(0.0).unwrap();
    assert!(k0.error_pct.abs() <= 20.0, "{k0:?}");
    for a in [10.0, 20.0] {
        let f = c.fork_worst_pct_at(a).unwrap();
        assert!(f <= 20.0, "fork torque at {a} deg: {f} %");
    }
    // the α trend (motor-torque peak ratio 30°/0°) within 2 %
    let r = c.alpha_ratio.as_ref().unwrap();
    assert!((r.candidate / r.reference - 1.0).abs() < 0.02, "{r:?}");
    // Not met (stiffness at 30°, the θh points, the fork torque at 30°): not asserted here.
    // The command reports them; `crates/magnet/tests/fem.rs` guards the levels reached.
    assert!(c.stiffness_at(30.0).is_some() && c.theta_h.len() == 3);
}

/// `compare` applies the table law's limits to its poses: |α| ≥ 90° (outside every model) and a
/// torque beyond 10⁶ N·m are refused with the file, line and column, exit 2 (they gave
/// "RMS inf" or "NaN %" with exit 0), as the `[coupling_table]` loader refuses them.
#[test]
fn compare_refuses_alpha_of_90_deg_and_absurd_torques_like_the_table_loader() {
    let head = "alpha_deg,theta_h_deg,twist_deg,motor_torque_nm,propeller_torque_nm\n";
    let good = "0,0,10,-0.1,0.1\n0,0,20,-0.2,0.2\n";
    for (bad, column) in [
        ("90,0,10,-0.1,0.1\n", "alpha_deg"),
        ("-95,0,10,-0.1,0.1\n", "alpha_deg"),
        ("0,0,30,-1e300,0.1\n", "motor_torque_nm"),
        ("0,0,30,-0.1,1e300\n", "propeller_torque_nm"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("poses.csv");
        std::fs::write(&csv, format!("{head}{good}{bad}")).unwrap();
        let out = Command::cargo_bin("studies")
            .unwrap()
            .args(["compare"])
            .arg(&csv)
            .arg(path("geometry/chocron2014.toml"))
            .args(["--coupling-b", "fem-fit", "--out-dir"])
            .arg(dir.path().join("out"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        assert!(
            err.contains("poses.csv:4") && err.contains(column),
            "{bad}: {err}"
        );
        assert!(!err.contains("NaN") && !err.contains("inf"), "{err}");
    }
}
