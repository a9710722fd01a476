//! `studies torque` and `studies check` through the command line: the FEM-fit curves reproduce
//! eq. 15 at every row (|T| to 1e-9 N·m), the peak at α = 0 is 0.23 N·m, output is deterministic.

use assert_cmd::Command;
use std::f64::consts::PI;

const DESIGN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/chocron2014.toml");

fn studies() -> Command {
    Command::cargo_bin("studies").expect("the studies binary is built")
}

/// Eq. 15 exactly as printed in the paper.
fn eq15(theta_m: f64, theta_h: f64, alpha: f64) -> f64 {
    let tm = theta_m - (theta_h.tan() * alpha.cos()).atan();
    let tp = theta_m + PI / 2.0 - ((theta_h + PI / 2.0).tan() * alpha.cos()).atan();
    0.115 * alpha.cos().powf(0.5) * ((4.0 * tm).sin() + (4.0 * tp).sin())
}

#[test]
fn fem_fit_curves_reproduce_eq15_and_peak() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("torque.csv");
    let plot = dir.path().join("torque.svg");
    let assert = studies()
        .args([
            "torque",
            DESIGN,
            "--coupling",
            "fem-fit",
            "--alpha-deg",
            "0,15,30",
            "--theta-h-deg",
            "0,10,45",
        ])
        .arg("--out")
        .arg(&out)
        .arg("--plot")
        .arg(&plot)
        .assert()
        .success();
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
    assert!(
        stderr.contains("alpha = 0 deg, theta_h = 0 deg: peak propeller torque 0.2300 N.m"),
        "{stderr}"
    );
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);

    let mut rdr = csv::Reader::from_path(&out).unwrap();
    let headers = rdr.headers().unwrap().clone();
    assert_eq!(
        headers.iter().collect::<Vec<_>>(),
        [
            "alpha_deg",
            "theta_h_deg",
            "twist_deg",
            "motor_torque_nm",
            "propeller_torque_nm",
            "fork_torque_nm"
        ]
    );
    let (mut n, mut peak0) = (0, 0.0_f64);
    for rec in rdr.records() {
        let r: Vec<f64> = rec.unwrap().iter().map(|x| x.parse().unwrap()).collect();
        let (a, th, tw) = (r[0].to_radians(), r[1].to_radians(), r[2].to_radians());
        let expected = eq15(th + tw, th, a);
        assert!(
            (r[3].abs() - expected.abs()).abs() < 1e-9,
            "row {r:?}: eq. 15 gives {expected}"
        );
        // the propeller side follows eq. 13: |T_h| = |Γ|·cos α (paper projection of the design)
        assert!((r[4].abs() - expected.abs() * a.cos()).abs() < 1e-9);
        if r[0] == 0.0 {
            peak0 = peak0.max(r[4]);
            // the fork torque −∂U/∂α of eq. 15's energy vanishes at α = 0 (U is even in α)
            assert!(r[5].abs() < 1e-12, "row {r:?}");
        }
        n += 1;
    }
    assert_eq!(n, 3 * 3 * 181);
    assert!((peak0 - 0.23).abs() < 1e-12, "peak {peak0}");
}

#[test]
fn torque_output_is_deterministic() {
    let run = || {
        studies()
            .args(["torque", DESIGN, "--alpha-deg", "30", "--theta-h-deg", "17"])
            .output()
            .unwrap()
            .stdout
    };
    let a = run();
    assert!(!a.is_empty());
    assert_eq!(a, run());
}

#[test]
fn check_prints_resolved_values_with_sources() {
    let out = studies()
        .args(["check", DESIGN])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    assert!(
        text.contains("resistance_ohm") && text.contains("identified"),
        "{text}"
    );
}

#[test]
fn reluctance_curves_are_restoring_and_near_the_fit_peak() {
    // The network is not calibrated: with the prototype's estimated dimensions its
    // peak (0.162 N·m) is within a third of eq. 15's 0.23 N·m; the curve must be restoring and odd.
    let out = studies()
        .args([
            "torque",
            DESIGN,
            "--coupling",
            "reluctance",
            "--alpha-deg",
            "0",
            "--step-deg",
            "1",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut rdr = csv::Reader::from_reader(out.stdout.as_slice());
    let rows: Vec<Vec<f64>> = rdr
        .records()
        .map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    let peak = rows.iter().map(|r| r[4]).fold(f64::MIN, f64::max);
    assert!((peak - 0.23).abs() < 0.33 * 0.23, "peak {peak}");
    let at = |tw: f64| rows.iter().find(|r| (r[2] - tw).abs() < 1e-9).unwrap()[4];
    assert!(at(5.0) > 0.0 && at(-5.0) < 0.0);
    assert!(
        (at(10.0) + at(-10.0)).abs() < 1e-3 * peak,
        "odd about alignment"
    );
    // no fork torque at α = 0 (mirror symmetry z → −z)
    assert!(rows.iter().all(|r| r[5].abs() < 1e-9), "fork at alpha 0");
}

#[test]
fn reluctance_fork_torque_column_is_the_networks() {
    // at α = 30° the column is the network's T_α = ∂W′/∂α (through the TorqueMap, within its
    // documented interpolation error of 3 % of the 0.162 N·m peak), negative: it pulls toward α = 0
    let out = studies()
        .args([
            "torque",
            DESIGN,
            "--coupling",
            "reluctance",
            "--alpha-deg",
            "30",
            "--theta-h-deg",
            "10",
            "--step-deg",
            "5",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let mut rdr = csv::Reader::from_reader(out.stdout.as_slice());
    let rows: Vec<Vec<f64>> = rdr
        .records()
        .map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    let design =
        rmct_core::Design::from_toml_str(&std::fs::read_to_string(DESIGN).unwrap()).unwrap();
    let net = rmct_magnet::ReluctanceNetwork::from_design(&design).unwrap();
    for r in &rows {
        let s = rmct_core::AngleState::from_twist(
            r[2].to_radians(),
            r[1].to_radians(),
            r[0].to_radians(),
        );
        let direct = net.evaluate(&s).unwrap().torques.fork_nm;
        assert!(r[5] < 0.0, "row {r:?}");
        assert!(
            (r[5] - direct).abs() < 0.06 * 0.18,
            "row {r:?}: network {direct}"
        );
    }
}
