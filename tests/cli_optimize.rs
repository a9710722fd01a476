//! `studies optimize`: the same bytes at `--jobs 1` and `--jobs 2` and after kill -9 plus
//! `--resume`; the front is the non-dominated feasible set of history.csv; exported designs
//! carry the front's values; bad input is one line and exit 2.

mod common;
use common::{read, studies, studies_path, study_file};
use std::path::Path;

/// A fast problem on the FEM fit and the mass metrics: slip torque at 30° (∝ amplitude·N/2,
/// eq. 15) against magnet mass (∝ N·t·l·h), with a stiffness bound.
const FAST: &str = r#"
[models]
coupling = "fem-fit"

[optimize]
population = 12
generations = 6
seed = 11

[[optimize.variables]]
key = "fem_fit.amplitude_nm"
min = 0.05
max = 0.2

[[optimize.variables]]
key = "fem_fit.pole_count"
kind = "integer"
min = 2
max = 8

[[optimize.variables]]
key = "magnetics.magnet_thickness_mm"
min = 2.0
max = 12.0

[[optimize.variables]]
key = "magnetics.magnet_height_mm"
choices = [10.0, 15.0, 20.0]

[[optimize.objectives]]
metric = "slip_torque_nm"
goal = "max"
alpha_deg = 30

[[optimize.objectives]]
metric = "stiffness_nm_per_rad"
goal = "min"
alpha_deg = 30

[[optimize.constraints]]
metric = "magnet_mass_kg"
max = 0.05
"#;

const FILES: [&str; 7] = [
    "history.csv",
    "front.csv",
    "convergence.csv",
    "convergence.svg",
    "pareto.svg",
    "summary.md",
    "checkpoint.json",
];

fn optimize(file: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    studies()
        .arg("optimize")
        .arg(file)
        .arg("-q")
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn same_files(a: &Path, b: &Path) {
    for f in FILES {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f} differs");
    }
}

#[test]
fn same_bytes_at_one_and_two_jobs_and_the_front_is_the_history_front() {
    let dir = tempfile::tempdir().unwrap();
    let file = study_file(dir.path(), "fast", FAST);
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let o = optimize(&file, &a, &["--jobs", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = optimize(&file, &b, &["--jobs", "2", "--oversubscribe"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same_files(&a, &b);
    // history: population × (1 + generations) rows; the front: the feasible non-dominated ones
    let hist = read(&a.join("history.csv"));
    let mut lines = hist.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 12 * 7);
    let (slip, stiff, mass, feas) = (
        col("slip_torque_nm@30deg"),
        col("stiffness_nm_per_rad@30deg"),
        col("magnet_mass_kg@0deg"),
        col("feasible"),
    );
    let f = |r: &Vec<String>, c: usize| r[c].parse::<f64>().unwrap();
    for r in &rows {
        // feasibility as the constraint says, and N even
        assert_eq!(r[feas] == "1", f(r, mass) <= 0.05, "{r:?}");
        assert_eq!(f(r, col("fem_fit.pole_count")) % 2.0, 0.0);
    }
    let ok: Vec<&Vec<String>> = rows.iter().filter(|r| r[feas] == "1").collect();
    let dominated = |r: &Vec<String>| {
        ok.iter().any(|q| {
            f(q, slip) >= f(r, slip)
                && f(q, stiff) <= f(r, stiff)
                && (f(q, slip) > f(r, slip) || f(q, stiff) < f(r, stiff))
        })
    };
    let mut expect: Vec<String> = ok
        .iter()
        .filter(|r| !dominated(r))
        .map(|r| r[0].clone())
        .collect();
    let front = read(&a.join("front.csv"));
    let mut got: Vec<String> = front
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect();
    // duplicates of one objective vector are listed once
    let key = |id: &String| {
        let r = &rows[id.parse::<usize>().unwrap()];
        (r[slip].clone(), r[stiff].clone())
    };
    expect.sort_by_key(|id| key(id));
    expect.dedup_by_key(|id| key(id));
    expect.sort();
    got.sort();
    assert_eq!(got, expect);
    assert!(got.len() >= 3, "{got:?}");
    let summary = read(&a.join("summary.md"));
    assert!(summary.contains("| knee |") && summary.contains("best: max slip_torque_nm@30deg"));
    let conv = read(&a.join("convergence.csv"));
    let hv: Vec<f64> = conv
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(hv.len(), 7);
    assert!(hv.windows(2).all(|w| w[1] >= w[0]), "{hv:?}");
}

#[test]
fn kill_9_then_resume_gives_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    // a slower problem (the reluctance network), so that the kill lands mid-search
    let body = FAST
        .replace("coupling = \"fem-fit\"", "coupling = \"reluctance\"")
        .replace("generations = 6", "generations = 16")
        .replace("population = 12", "population = 6")
        .replace(
            "key = \"fem_fit.amplitude_nm\"\nmin = 0.05\nmax = 0.2",
            "key = \"magnetics.air_gap_mm\"\nmin = 1.0\nmax = 3.0",
        )
        .replace(
            "fem_fit.pole_count\"\nkind = \"integer\"\nmin = 2\nmax = 8",
            "magnetics.pole_count\"\nkind = \"integer\"\nmin = 2\nmax = 4",
        );
    let file = study_file(dir.path(), "slow", &body);
    let whole = dir.path().join("whole");
    let o = optimize(&file, &whole, &["--jobs", "2", "--oversubscribe"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cut = dir.path().join("cut");
    let mut child = std::process::Command::new(studies_path())
        .current_dir(common::repo())
        .args(["optimize", "-q", "--jobs", "1", "--out"])
        .arg(&cut)
        .arg(&file)
        .spawn()
        .unwrap();
    let cp = cut.join("checkpoint.json");
    let t0 = std::time::Instant::now();
    let mut generation = None;
    while t0.elapsed() < std::time::Duration::from_secs(120) {
        if let Ok(text) = std::fs::read_to_string(&cp) {
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            generation = v["generation"].as_u64();
            if generation >= Some(2) {
                break;
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let g = generation.expect("a checkpoint was written");
    assert!(g < 16, "the search ended before the kill (generation {g})");
    assert!(!cut.join("summary.md").exists());
    let o = optimize(&file, &cut, &["--jobs", "2", "--oversubscribe", "--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same_files(&whole, &cut);
    // resuming a finished search changes nothing
    let o = optimize(&file, &cut, &["--resume"]);
    assert!(o.status.success());
    same_files(&whole, &cut);
}

#[test]
fn exported_designs_carry_the_front_values_and_load() {
    let dir = tempfile::tempdir().unwrap();
    let file = study_file(dir.path(), "fast", FAST);
    let out = dir.path().join("o");
    let o = optimize(&file, &out, &["--export-designs"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let front = read(&out.join("front.csv"));
    let head: Vec<&str> = front.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    for line in front.lines().skip(1) {
        let r: Vec<&str> = line.split(',').collect();
        let path = out.join("designs").join(format!("design-{}.toml", r[0]));
        let d = rmct::core::Design::from_toml_str(&read(&path)).unwrap();
        let m = d.magnetics.unwrap();
        assert_eq!(
            d.fem_fit.pole_count.to_string(),
            r[col("fem_fit.pole_count")]
        );
        let t: f64 = r[col("magnetics.magnet_thickness_mm")].parse().unwrap();
        assert_eq!(m.magnet_thickness_mm.value, t);
        let a: f64 = r[col("fem_fit.amplitude_nm")].parse().unwrap();
        assert_eq!(d.fem_fit.amplitude_nm.value, a);
    }
}

/// Bad input: one line naming the file and the entry, exit 2.
fn refused(body: &str, needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let file = study_file(dir.path(), "bad", body);
    let o = optimize(&file, &dir.path().join("o"), &[]);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains(needle), "{needle}: {err}");
    // file:line:
    let at = err.find("bad.toml:").expect("names the file") + "bad.toml:".len();
    assert!(err[at..].starts_with(|c: char| c.is_ascii_digit()), "{err}");
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    refused(
        &FAST.replace(
            "metric = \"stiffness_nm_per_rad\"",
            "metric = \"stiffnes_nm_per_rad\"",
        ),
        "unknown metric `stiffnes_nm_per_rad`",
    );
    refused(
        &FAST.replace("min = 2.0\nmax = 12.0", "min = 12.0\nmax = 2.0"),
        "reversed bounds",
    );
    refused(
        &FAST.replace("min = 2.0\nmax = 12.0", "min = 2.0\nmax = 2.0"),
        "empty or reversed bounds",
    );
    refused(
        &FAST.replace("min = 2\nmax = 8", "min = 2\nmax = 8.5"),
        "non-integer bound: max = 8.5",
    );
    refused(
        &FAST.replace("min = 2\nmax = 8", "min = 3\nmax = 8"),
        "even",
    );
    refused(
        &FAST.replace(
            "[optimize]",
            "[metrics]\ncompute = [\"slip_torque_nm\", \"stiffness_nm_per_rad\"]\n\n[optimize]",
        ),
        "`magnet_mass_kg` is not computed",
    );
    refused(
        &FAST.replace(
            "metric = \"magnet_mass_kg\"",
            "metric = \"servo_holding_torque_nm\"",
        ),
        "`servo_holding_torque_nm` is not computed",
    );
    refused(
        &FAST.replace("population = 12", "population = 0"),
        "optimize.population",
    );
    refused(
        &FAST.replace("population = 12", "population = 1000000000"),
        "optimize.population",
    );
}

#[test]
fn the_shipped_optimisation_files_check() {
    for name in ["optimize_coupling", "optimize_gap_limb_magnet"] {
        let o = studies().args(["check", name]).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{name}: {err}");
        assert!(err.contains("valid optimisation"), "{err}");
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            out.contains("objective: max slip_torque_nm at 30 deg"),
            "{out}"
        );
    }
}

#[test]
fn run_on_an_optimisation_file_says_to_optimize_it() {
    let o = studies()
        .args(["run", "optimize_gap_limb_magnet", "--out"])
        .arg(tempfile::tempdir().unwrap().path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("run it with `studies optimize`"), "{err}");
}
