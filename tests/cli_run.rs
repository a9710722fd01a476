//! `studies run` / `studies merge` from the command line: byte-identical results whatever
//! `--jobs`, sharding (flag or Slurm variables) or a SIGINT followed by `--resume`; bad study
//! files exit non-zero with one message naming file, line and key.
use std::path::{Path, PathBuf};

mod common;
use common::{read, repo, studies, studies_path, study_file};

/// A study in `dir` with `n` amplitude steps × 2 pole counts × 3 angles.
fn write_study(dir: &Path, n: usize, theta_h_steps: usize) -> PathBuf {
    study_file(
        dir,
        "sweep_test",
        &format!("[sweep]\n\"fem_fit.amplitude_nm\" = {{ start = 0.1, stop = 0.13, steps = {n} }}\n\"fem_fit.pole_count\" = [4, 8]\n[metrics]\nalpha_deg = [0, 15, 30]\ntheta_h_steps = {theta_h_steps}\n"),
    )
}

#[test]
fn jobs_1_and_2_give_identical_files() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    studies()
        .args(["run", "fem_fit_demo", "-q", "--jobs", "1", "--out"])
        .arg(&a)
        .assert()
        .success();
    studies()
        .args([
            "run",
            "studies/fem_fit_demo.toml",
            "-q",
            "--jobs",
            "2",
            "--out",
        ])
        .arg(&b)
        .assert()
        .success();
    let csv = read(&a.join("results.csv"));
    assert_eq!(csv.lines().count(), 1 + 96);
    assert!(csv.starts_with("point,fem_fit.pole_count,fem_fit.amplitude_nm,propeller.inertia_z_kg_m2,operating.alpha_deg,stiffness_nm_per_rad,"));
    for f in ["results.csv", "results.jsonl", "study.json", "summary.md"] {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f}");
    }
}

#[test]
fn shards_from_flag_and_slurm_variables_merge_to_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let study = write_study(tmp.path(), 7, 24);
    let single = tmp.path().join("single");
    studies()
        .args(["run", "-q", "--out"])
        .arg(&single)
        .arg(&study)
        .assert()
        .success();
    let shards = tmp.path().join("shards");
    studies()
        .args(["run", "-q", "--shard", "1/3", "--out"])
        .arg(&shards)
        .arg(&study)
        .assert()
        .success();
    // shards 2 and 3 as Slurm array tasks 2 and 3 of --array=1-3
    for id in ["2", "3"] {
        studies()
            .args(["run", "-q", "--out"])
            .arg(&shards)
            .arg(&study)
            .env("SLURM_ARRAY_TASK_ID", id)
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .env("SLURM_ARRAY_TASK_MIN", "1")
            .assert()
            .success();
    }
    assert!(shards.join("shard-3-of-3/results.csv").is_file());
    let merged = tmp.path().join("merged");
    studies()
        .args(["merge", "-q", "--out"])
        .arg(&merged)
        .arg(&shards)
        .assert()
        .success();
    for f in ["results.csv", "results.jsonl", "study.json", "summary.md"] {
        assert_eq!(read(&single.join(f)), read(&merged.join(f)), "{f}");
    }
    // an incomplete set does not merge
    std::fs::remove_dir_all(shards.join("shard-2-of-3")).unwrap();
    studies()
        .args(["merge", "--out"])
        .arg(tmp.path().join("m2"))
        .arg(&shards)
        .assert()
        .failure()
        .stderr(predicates::str::contains("design points missing"));
}

#[cfg(unix)]
#[test]
fn sigint_then_resume_gives_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let study = write_study(tmp.path(), 100, 180);
    let full = tmp.path().join("full");
    studies()
        .args(["run", "-q", "--jobs", "2", "--out"])
        .arg(&full)
        .arg(&study)
        .assert()
        .success();
    let part = tmp.path().join("part");
    let mut child = std::process::Command::new(studies_path())
        .args(["run", "-q", "--jobs", "2", "--out"])
        .arg(&part)
        .arg(&study)
        .spawn()
        .unwrap();
    let csv = part.join("results.csv");
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&csv)
        .map(|s| s.lines().count())
        .unwrap_or(0)
        < 20
    {
        assert!(t0.elapsed().as_secs() < 60, "no rows written");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "interrupted run exits 130");
    let rows = read(&csv).lines().count() - 1;
    assert!((19..600).contains(&rows), "{rows} of 600 rows kept");
    assert!(!part.join("summary.md").exists());
    studies()
        .args(["run", "-q", "--resume", "--jobs", "2", "--out"])
        .arg(&part)
        .arg(&study)
        .assert()
        .success();
    for f in ["results.csv", "results.jsonl", "study.json", "summary.md"] {
        assert_eq!(read(&full.join(f)), read(&part.join(f)), "{f}");
    }
}

/// One clear message: `FILE:LINE: `KEY`: ...`, non-zero exit.
fn bad_study(tmp: &Path, text: &str) -> String {
    let p = tmp.join("bad.toml");
    std::fs::write(&p, text).unwrap();
    let out = studies()
        .args(["run", "-q", "--out"])
        .arg(tmp.join("o"))
        .arg(&p)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "one message: {err}");
    assert!(err.contains("bad.toml:"), "names the file and line: {err}");
    err
}

#[test]
fn bad_studies_exit_non_zero_with_file_line_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    let base = format!(
        "name = \"bad\"\nbase_design = \"{}\"\n[sweep]\n\"fem_fit.pole_count\" = [2, 4]\n",
        repo().join("geometry/chocron2014.toml").display()
    );
    let e = bad_study(tmp.path(), &base.replace("[2, 4]", "[2, 4"));
    assert!(e.contains("bad.toml:4"), "{e}");
    let e = bad_study(
        tmp.path(),
        &format!("{base}[models]\ncoupling = \"fem-fit\"\ncuopling = 1\n"),
    );
    assert!(
        e.contains("bad.toml:7") && e.contains("models.cuopling"),
        "{e}"
    );
    let e = bad_study(tmp.path(), &base.replace("pole_count", "pole_cuont"));
    assert!(
        e.contains("bad.toml:4") && e.contains("`sweep.fem_fit.pole_cuont`"),
        "{e}"
    );
    let e = bad_study(
        tmp.path(),
        &base.replace("\"fem_fit.pole_count\" = [2, 4]", ""),
    );
    assert!(e.contains("bad.toml:3") && e.contains("empty sweep"), "{e}");
    let e = bad_study(
        tmp.path(),
        &base.replace("[2, 4]", "{ start = 2, stop = 4, steps = 0 }"),
    );
    assert!(e.contains("bad.toml:4") && e.contains("steps"), "{e}");
}

#[test]
fn physically_invalid_points_become_error_rows_and_exit_1() {
    let tmp = tempfile::tempdir().unwrap();
    let p = study_file(tmp.path(), "neg", "[sweep]\n\"propeller.inertia_z_kg_m2\" = [2.0e-5, -1.0e-5]\n\"fem_fit.amplitude_nm\" = [0.115, -0.1]\n");
    let out = tmp.path().join("o");
    studies()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(&p)
        .assert()
        .code(1);
    let csv = read(&out.join("results.csv"));
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 4);
    assert!(
        rows[0].ends_with(','),
        "valid point has no error: {}",
        rows[0]
    );
    assert!(
        rows[1].contains("fem_fit.amplitude_nm") && rows[1].contains("> 0"),
        "{}",
        rows[1]
    );
    assert!(rows[2].contains("propeller.inertia_z_kg_m2"), "{}", rows[2]);
    assert!(out.join("summary.md").is_file());
}

#[test]
fn reluctance_row_stiffness_matches_studies_torque() {
    // the N = 4 prototype row of a reluctance study against the slope of `studies torque`'s
    // curve at twist 0 (central difference over ±0.01°), within 1 %
    let tmp = tempfile::tempdir().unwrap();
    let p = study_file(tmp.path(), "rel", "[models]\ncoupling = \"reluctance\"\n[sweep]\n\"magnetics.pole_count\" = [4]\n[metrics]\ncompute = [\"stiffness_nm_per_rad\"]\n");
    let out = tmp.path().join("o");
    studies()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(&p)
        .assert()
        .success();
    let csv = read(&out.join("results.csv"));
    let row = csv.lines().nth(1).unwrap();
    let k_study: f64 = row.split(',').nth(3).unwrap().parse().unwrap();
    let curve = tmp.path().join("t.csv");
    studies()
        .args([
            "torque",
            "geometry/chocron2014.toml",
            "--coupling",
            "reluctance",
            "--alpha-deg",
            "0",
            "--step-deg",
            "0.01",
            "--out",
        ])
        .arg(&curve)
        .assert()
        .success();
    let text = read(&curve);
    let mut rd = csv::Reader::from_reader(text.as_bytes());
    let h = rd.headers().unwrap().clone();
    let (ci, cp) = (
        h.iter().position(|c| c == "twist_deg").unwrap(),
        h.iter().position(|c| c == "propeller_torque_nm").unwrap(),
    );
    let pts: Vec<(f64, f64)> = rd
        .records()
        .map(|r| r.unwrap())
        .map(|r| (r[ci].parse().unwrap(), r[cp].parse().unwrap()))
        .collect();
    let at = |d: f64| pts.iter().find(|p| (p.0 - d).abs() < 1e-6).unwrap().1;
    let k_torque = (at(0.01) - at(-0.01)) / (0.02f64.to_radians());
    assert!(
        (k_study - k_torque).abs() < 0.01 * k_torque,
        "study {k_study}, torque {k_torque}"
    );
}
