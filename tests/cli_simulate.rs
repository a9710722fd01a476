//! `studies simulate` through the command line against the paper's Fig. 10 (α = 0, U = 6.44 V step
//! from rest): ω_m∞ = 885 r/min ± 1 %, I_m∞ = 575 mA ± 2 %, τ0 = 350 ms ± 5 % (time to 63 % of
//! the final speed), no slip (propeller mean speed = motor's within 0.1 % over the last 0.5 s);
//! byte-identical CSV on a second run; α = 30° runs stably and the propeller still follows; the
//! streamed CSV is the one-pass writer's.

use assert_cmd::Command;

const DESIGN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/chocron2014.toml");

struct Series {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Series {
    fn col(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("column {name}"));
        self.rows.iter().map(|r| r[i]).collect()
    }
}

fn simulate(args: &[&str]) -> (Series, Vec<u8>) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("step.csv");
    Command::cargo_bin("studies")
        .unwrap()
        .args(["simulate", DESIGN])
        .args(args)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let bytes = std::fs::read(&out).unwrap();
    let mut rdr = csv::ReaderBuilder::new().from_reader(bytes.as_slice());
    let header = rdr.headers().unwrap().iter().map(String::from).collect();
    let rows = rdr
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|x| {
                    if x.is_empty() {
                        f64::NAN
                    } else {
                        x.parse().unwrap()
                    }
                })
                .collect()
        })
        .collect();
    (Series { header, rows }, bytes)
}

fn mean_over_last(t: &[f64], x: &[f64], window_s: f64) -> f64 {
    let t_end = *t.last().unwrap();
    let v: Vec<f64> = t
        .iter()
        .zip(x)
        .filter(|(t, _)| **t >= t_end - window_s)
        .map(|(_, x)| *x)
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn fig10_step_response() {
    let args = ["--voltage", "6.44", "--alpha-deg", "0", "--duration", "3"];
    let (s, bytes) = simulate(&args);
    for c in [
        "t_s",
        "omega_m_rpm",
        "omega_h_rpm",
        "current_a",
        "alpha_deg",
        "coupling_torque_nm",
        "servo_torque_nm",
        "servo_torque_eq11_nm",
    ] {
        assert!(s.header.iter().any(|h| h == c), "missing column {c}");
    }
    let (t, wm, wh, i) = (
        s.col("t_s"),
        s.col("omega_m_rpm"),
        s.col("omega_h_rpm"),
        s.col("current_a"),
    );
    assert!((t[1] - t[0] - 1e-3).abs() < 1e-12, "1 ms sampling");
    assert!((t.last().unwrap() - 3.0).abs() < 1e-9);
    // the paper's final values are steady-state values: average over the last 0.5 s (speed ripple)
    let w_final = mean_over_last(&t, &wm, 0.5);
    let i_final = mean_over_last(&t, &i, 0.5);
    assert!(
        (w_final - 885.0).abs() / 885.0 < 0.01,
        "final speed {w_final} r/min"
    );
    assert!(
        (i_final - 0.575).abs() / 0.575 < 0.02,
        "final current {i_final} A"
    );
    let target = (1.0 - (-1.0f64).exp()) * w_final;
    let k = wm.iter().position(|w| *w >= target).unwrap();
    let t63 = t[k - 1] + (target - wm[k - 1]) / (wm[k] - wm[k - 1]) * (t[k] - t[k - 1]);
    assert!((t63 - 0.350).abs() / 0.350 < 0.05, "tau0 {t63} s");
    let wh_final = mean_over_last(&t, &wh, 0.5);
    assert!(
        (wh_final - w_final).abs() / w_final < 1e-3,
        "slip: {wh_final} vs {w_final}"
    );
    // deterministic: a second run gives the same bytes
    assert_eq!(bytes, simulate(&args).1);
}

#[test]
fn alpha_30_runs_stably_and_follows() {
    let (s, _) = simulate(&["--alpha-deg", "30", "--duration", "3"]);
    let (t, wm, wh) = (s.col("t_s"), s.col("omega_m_rpm"), s.col("omega_h_rpm"));
    assert!(wm.iter().chain(&wh).all(|w| w.is_finite()));
    let (m, h) = (mean_over_last(&t, &wm, 1.0), mean_over_last(&t, &wh, 1.0));
    assert!(
        m > 700.0 && (m - h).abs() / m < 1e-3,
        "motor {m}, propeller {h}"
    );
    assert!(s.col("alpha_deg").iter().all(|a| (a - 30.0).abs() < 1e-9));
}

#[test]
fn rigid_model_same_columns_plus_bushing_and_agrees_at_alpha_0() {
    let args = ["--model", "rigid", "--alpha-deg", "0", "--duration", "3"];
    let (rigid, bytes) = simulate(&args);
    let (reduced, _) = simulate(&["--alpha-deg", "0", "--duration", "3"]);
    assert_eq!(rigid.header, reduced.header);
    assert!(rigid
        .col("bushing_radial_load_n")
        .iter()
        .all(|x| x.is_finite()));
    // final speeds within 0.5 %, currents within 1 % (same physics at α = 0)
    let t = rigid.col("t_s");
    let (wr, wd) = (
        mean_over_last(&t, &rigid.col("omega_m_rpm"), 0.5),
        mean_over_last(&t, &reduced.col("omega_m_rpm"), 0.5),
    );
    let (ir, id) = (
        mean_over_last(&t, &rigid.col("current_a"), 0.5),
        mean_over_last(&t, &reduced.col("current_a"), 0.5),
    );
    assert!(
        (wr - wd).abs() / wd < 5e-3 && (ir - id).abs() / id < 1e-2,
        "rigid {wr} r/min {ir} A, reduced {wd} r/min {id} A"
    );
    assert_eq!(bytes, simulate(&args).1, "rigid model is deterministic");
}

/// The servo torque on the prototype's own coupling (the uncalibrated reluctance network and its fork
/// torque): on the α move 0 → 30° at the servo's 316 °/s, started at t = 2 s with the propeller
/// at its steady ≈ 885 r/min, the rigid model's servo torque (what its position loop delivers)
/// and the reduced model's (I_y23·α̈ + Γ_Ff − T_α on the prescribed profile) agree within 10 % at
/// the peak and within 2 % over the hold (the last 0.3 s). The bushing's load friction is off:
/// the reduced model has none, and with it the propeller slows and T_α changes.
#[test]
fn servo_torque_on_an_alpha_move_agrees_between_models_with_the_network() {
    let run = |model: &str| {
        let (s, _) = simulate(&[
            "--model",
            model,
            "--coupling",
            "reluctance",
            "--alpha-deg",
            "0",
            "--alpha-to-deg",
            "30",
            "--alpha-move-at",
            "2",
            "--duration",
            "3",
            "--no-bushing-load-friction",
        ]);
        let t = s.col("t_s");
        let tau = s.col("servo_torque_nm");
        let peak = t
            .iter()
            .zip(&tau)
            .filter(|(t, _)| **t >= 2.0)
            .map(|(_, x)| x.abs())
            .fold(0.0, f64::max);
        (peak, mean_over_last(&t, &tau, 0.3))
    };
    let (peak_reduced, hold_reduced) = run("reduced");
    let (peak_rigid, hold_rigid) = run("rigid");
    eprintln!("servo peak reduced {peak_reduced} rigid {peak_rigid}; hold {hold_reduced} {hold_rigid} N.m");
    // the field's holding torque dominates: it is the 3-D FEM's order (0.10–0.15 N·m at 30°)
    assert!(hold_reduced > 0.08 && hold_reduced < 0.16, "{hold_reduced}");
    assert!(
        (peak_rigid - peak_reduced).abs() <= 0.10 * peak_reduced,
        "peak {peak_rigid} vs {peak_reduced}"
    );
    assert!(
        (hold_rigid - hold_reduced).abs() <= 0.02 * hold_reduced.abs(),
        "hold {hold_rigid} vs {hold_reduced}"
    );
}

/// The CSV that `studies simulate` formats and writes while it integrates (on the reduced
/// model's sampling thread) has the bytes of the one-pass writer on the library's run of the
/// same request (α = 30°, 2 s), and so does its standard output.
#[test]
fn streamed_csv_is_the_one_pass_csv() {
    let (_, streamed) = simulate(&["--alpha-deg", "30", "--duration", "2"]);
    let design = rmct_core::Design::from_toml_str(&std::fs::read_to_string(DESIGN).unwrap())
        .expect("bundled design");
    let request = rmct_study::commands::simulate::SimulateRequest {
        alpha_deg: 30.0,
        duration_s: 2.0,
        ..Default::default()
    };
    let ts = rmct_study::commands::simulate::simulate(&design, &request).expect("runs");
    let mut one_pass = Vec::new();
    rmct_study::commands::csv_out::write_timeseries(&mut one_pass, &ts).unwrap();
    assert_eq!(ts.samples.len(), 2001);
    assert!(
        streamed == one_pass,
        "streamed CSV differs from the one-pass CSV"
    );
    let stdout = Command::cargo_bin("studies")
        .unwrap()
        .args(["simulate", DESIGN, "--alpha-deg", "30", "--duration", "2"])
        .output()
        .unwrap();
    assert!(stdout.status.success());
    assert!(stdout.stdout == one_pass, "standard output differs");
}

/// A fixed RK4 step above the method's stability limit on the electrical pole (|h·λ| ≤ 2.785
/// with λ = −R/L, L/R = 0.654 ms on the prototype: 1.82 ms) is refused with exit 2 and the
/// largest stable step named, instead of diverging to ω = 10²⁵⁷ r/min and writing it to the CSV;
/// a step just inside the limit runs and matches a fine step's final speed.
#[test]
fn an_unstable_rk4_step_is_refused_naming_the_largest_stable_step() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("step.csv");
    let run = Command::cargo_bin("studies")
        .unwrap()
        .args(["simulate", DESIGN, "--dt", "2e-3", "--duration", "1"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(
        err.contains("stability limit") && err.contains("1.82"),
        "{err}"
    );
    assert!(!out.exists() || std::fs::read_to_string(&out).unwrap().lines().count() <= 1);
    let (s, _) = simulate(&["--dt", "1.7e-3", "--duration", "1"]);
    let (f, _) = simulate(&["--dt", "1e-4", "--duration", "1"]);
    let (ws, wf) = (s.col("omega_m_rpm"), f.col("omega_m_rpm"));
    let (a, b) = (ws[ws.len() - 1], wf[wf.len() - 1]);
    assert!(
        a.abs() < 2e3 && (a - b).abs() < 0.01 * b.abs(),
        "{a} vs {b}"
    );
}
