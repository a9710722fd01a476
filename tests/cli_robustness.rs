//! Results a user could lose or get wrong, size limits and command-line polish,
//! through the built `studies` binary: a refused request is one line and exit 2.
use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{read, repo, studies, studies_path, study_file};

/// A 12-point FEM-fit study (fractions of a second).
fn small(dir: &Path) -> PathBuf {
    study_file(
        dir,
        "small",
        "[sweep]\n\"fem_fit.pole_count\" = [2, 4, 6, 8, 10, 12]\n[metrics]\nalpha_deg = [0, 30]\ntheta_h_steps = 8\n",
    )
}

/// A study that runs for many seconds: 4000 points at 720 θh samples.
fn slow(dir: &Path) -> PathBuf {
    study_file(
        dir,
        "slow",
        "[sweep]\n\"fem_fit.amplitude_nm\" = { start = 0.1, stop = 0.2, steps = 1000 }\n\"fem_fit.pole_count\" = [4, 8]\n[metrics]\nalpha_deg = [0, 30]\ntheta_h_steps = 720\n",
    )
}

/// stderr of a refused command: exit 2, one line, no panic.
fn refused(out: Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "exit 2: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    err
}

fn rows(csv: &Path) -> usize {
    std::fs::read_to_string(csv)
        .map(|s| s.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

fn wait_for_rows(csv: &Path, n: usize) {
    let t0 = std::time::Instant::now();
    while rows(csv) < n {
        assert!(t0.elapsed().as_secs() < 120, "no rows written");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

// ---- 1. merge takes only shard directories ------------------------------------------------

#[test]
fn merge_refuses_a_plain_run_next_to_shards_and_writing_into_its_inputs() {
    let tmp = tempfile::tempdir().unwrap();
    let study = small(tmp.path());
    let out = tmp.path().join("out");
    // the README recipe's mistake: a plain run's results in the shards' parent
    studies()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(&study)
        .assert()
        .success();
    let single = read(&out.join("results.csv"));
    for i in ["1/2", "2/2"] {
        studies()
            .args(["run", "-q", "--shard", i, "--out"])
            .arg(&out)
            .arg(&study)
            .assert()
            .success();
    }
    let merged = out.join("merged");
    let e = refused(
        studies()
            .args(["merge", "-q", "--out"])
            .arg(&merged)
            .arg(&out)
            .output()
            .unwrap(),
    );
    assert!(e.contains("plain run") && e.contains("shards only"), "{e}");
    assert!(!merged.join("results.csv").exists());
    // a plain run alone is not a shard
    let plain = tmp.path().join("plain");
    std::fs::create_dir_all(&plain).unwrap();
    std::fs::copy(out.join("results.csv"), plain.join("results.csv")).unwrap();
    std::fs::copy(out.join("study.json"), plain.join("study.json")).unwrap();
    let e = refused(
        studies()
            .args(["merge", "--out"])
            .arg(tmp.path().join("m"))
            .arg(&plain)
            .output()
            .unwrap(),
    );
    assert!(e.contains("not a shard"), "{e}");
    std::fs::remove_file(out.join("results.csv")).unwrap();
    let s1 = out.join("shard-1-of-2");
    let s2 = out.join("shard-2-of-2");
    let shard_rows = read(&s1.join("results.csv"));
    // --out a shard, inside a shard, the shard parent (an input): refused, shard untouched
    for bad in [s1.clone(), s1.join("merged"), out.clone()] {
        let e = refused(
            studies()
                .args(["merge", "--out"])
                .arg(&bad)
                .arg(&s1)
                .arg(&s2)
                .output()
                .unwrap(),
        );
        assert!(e.contains("--out"), "{e}");
        let e = refused(
            studies()
                .args(["merge", "--out"])
                .arg(&bad)
                .arg(&out)
                .output()
                .unwrap(),
        );
        assert!(e.contains("--out"), "{e}");
    }
    assert_eq!(read(&s1.join("results.csv")), shard_rows);
    // the shards alone merge to the plain run's bytes
    studies()
        .args(["merge", "-q", "--out"])
        .arg(&merged)
        .arg(&out)
        .assert()
        .success();
    assert_eq!(read(&merged.join("results.csv")), single);
}

// ---- 2. one run per output directory --------------------------------------------------------

#[cfg(unix)]
#[test]
fn a_second_run_into_a_locked_directory_is_refused_and_a_killed_run_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let study = slow(tmp.path());
    for shard in [None, Some("1/2")] {
        let out = tmp.path().join(format!("o{}", shard.is_some()));
        let mut args = vec!["run", "-q", "--jobs", "1"];
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        let mut child = std::process::Command::new(studies_path())
            .args(&args)
            .arg("--out")
            .arg(&out)
            .arg(&study)
            .spawn()
            .unwrap();
        let dir = match shard {
            Some(_) => out.join("shard-1-of-2"),
            None => out.clone(),
        };
        wait_for_rows(&dir.join("results.csv"), 3);
        let e = refused(
            studies()
                .args(&args)
                .arg("--out")
                .arg(&out)
                .arg(&study)
                .output()
                .unwrap(),
        );
        assert!(
            e.contains("in use") && e.contains(&format!("pid {}", child.id())),
            "{e}"
        );
        // kill -9: the lock goes with the process, its file stays
        child.kill().unwrap();
        child.wait().unwrap();
        assert!(dir.join(".lock").is_file());
        if shard.is_none() {
            let kept = rows(&dir.join("results.csv"));
            let mut resume = std::process::Command::new(studies_path())
                .args(["run", "-q", "--jobs", "1", "--resume", "--out"])
                .arg(&out)
                .arg(&study)
                .spawn()
                .unwrap();
            // the resumed run goes on past the killed one's rows, then is stopped by SIGINT
            wait_for_rows(&dir.join("results.csv"), kept + 2);
            std::process::Command::new("kill")
                .args(["-INT", &resume.id().to_string()])
                .status()
                .unwrap();
            assert_eq!(resume.wait().unwrap().code(), Some(130));
        }
    }
}

// ---- 3. one parameter under two spellings ----------------------------------------------------

#[test]
fn a_parameter_swept_under_two_spellings_is_refused_naming_both_lines() {
    let tmp = tempfile::tempdir().unwrap();
    let p = study_file(
        tmp.path(),
        "dup",
        "[sweep]\n\"fem_fit.amplitude_nm\" = [0.1, 0.2]\n\"fem_fit.pole_count\" = [4]\n[sweep.fem_fit]\namplitude_nm = [0.3]\n",
    );
    let e = refused(
        studies()
            .args(["run", "-q", "--out"])
            .arg(tmp.path().join("o"))
            .arg(&p)
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("dup.toml:7")
            && e.contains("sweep.fem_fit.amplitude_nm")
            && e.contains("lines 4 and 7"),
        "{e}"
    );
    assert!(!tmp.path().join("o").exists());
}

// ---- 4. --resume checks that results.csv and results.jsonl agree ----------------------------

#[test]
fn resume_refuses_an_edited_row_naming_the_point() {
    let tmp = tempfile::tempdir().unwrap();
    let study = small(tmp.path());
    let out = tmp.path().join("o");
    studies()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(&study)
        .assert()
        .success();
    let csv_path = out.join("results.csv");
    let (csv, jsonl) = (read(&csv_path), read(&out.join("results.jsonl")));
    // a hand-edited metric of design point 3 (row 5 of the file)
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[4].split(',').map(String::from).collect();
    cells[3] = "0.5".into();
    lines[4] = cells.join(",");
    std::fs::write(&csv_path, lines.join("\n") + "\n").unwrap();
    let e = refused(
        studies()
            .args(["run", "-q", "--resume", "--out"])
            .arg(&out)
            .arg(&study)
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("design point 3") && e.contains("disagree") && e.contains("line 5"),
        "{e}"
    );
    // nothing rewritten
    assert_eq!(read(&out.join("results.jsonl")), jsonl);
    // an edited parameter is refused too
    let edited = csv.replacen("\n2,4,0,", "\n2,5,0,", 1);
    assert_ne!(edited, csv);
    std::fs::write(&csv_path, edited).unwrap();
    let e = refused(
        studies()
            .args(["run", "-q", "--resume", "--out"])
            .arg(&out)
            .arg(&study)
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("design point 2") && e.contains("fem_fit.pole_count"),
        "{e}"
    );
    // restored, the resume succeeds and changes nothing
    std::fs::write(&csv_path, &csv).unwrap();
    studies()
        .args(["run", "-q", "--resume", "--out"])
        .arg(&out)
        .arg(&study)
        .assert()
        .success();
    assert_eq!(read(&csv_path), csv);
}

// ---- size and resource limits ------------------------------------------------------------------

#[test]
fn simulate_refuses_huge_durations_and_sample_counts_before_allocating() {
    for (args, flag) in [
        (vec!["--duration", "1e9"], "--duration"),
        (vec!["--sample-interval", "1e-12"], "--sample-interval"),
        (vec!["--dt", "1e-13"], "--dt"),
    ] {
        let e = refused(
            studies()
                .args(["simulate", "geometry/chocron2014.toml"])
                .args(&args)
                .output()
                .unwrap(),
        );
        assert!(e.contains(flag) && e.contains("--force"), "{e}");
    }
}

fn refused_study(tmp: &Path, body: &str, extra: &[&str]) -> String {
    let p = study_file(tmp, "big", body);
    refused(
        studies()
            .args(["run", "-q"])
            .args(extra)
            .arg("--out")
            .arg(tmp.join("o"))
            .arg(&p)
            .output()
            .unwrap(),
    )
}

#[test]
fn huge_sweeps_are_refused_with_the_key_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let e = refused_study(
        tmp.path(),
        "[sweep]\n\"fem_fit.amplitude_nm\" = { start = 0.1, stop = 0.2, steps = 9223372036854775807 }\n",
        &[],
    );
    assert!(e.contains("big.toml:4") && e.contains("steps"), "{e}");
    // even with --force
    let e = refused_study(
        tmp.path(),
        "[sweep]\n\"fem_fit.amplitude_nm\" = { start = 0.1, stop = 0.2, steps = 9223372036854775807 }\n",
        &["--force"],
    );
    assert!(e.contains("even with --force"), "{e}");
    let e = refused_study(
        tmp.path(),
        "[sweep]\nmode = \"latin-hypercube\"\nsamples = 1000000000\n\"fem_fit.amplitude_nm\" = { min = 0.1, max = 0.2 }\n",
        &[],
    );
    assert!(
        e.contains("big.toml:5") && e.contains("sweep.samples"),
        "{e}"
    );
    let e = refused_study(
        tmp.path(),
        "[sweep]\n\"fem_fit.pole_count\" = [4]\n[metrics]\ntwist_steps = 1000000000\n",
        &[],
    );
    assert!(e.contains("big.toml:6") && e.contains("twist_steps"), "{e}");
    let e = refused_study(
        tmp.path(),
        "[sweep]\n\"fem_fit.pole_count\" = [4]\n[metrics]\ntheta_h_steps = 1000000000\n",
        &["--force"],
    );
    assert!(e.contains("theta_h_steps"), "{e}");
}

#[test]
fn a_ten_million_point_grid_is_sized_by_check_and_needs_force_to_run() {
    let tmp = tempfile::tempdir().unwrap();
    let body = "[sweep]\n\"fem_fit.amplitude_nm\" = { start = 0.1, stop = 0.2, steps = 1000 }\n\"fem_fit.alpha_exponent\" = { start = 0.3, stop = 0.7, steps = 100 }\n\"propeller.inertia_z_kg_m2\" = { start = 1.0e-5, stop = 3.0e-5, steps = 100 }\n[metrics]\nalpha_deg = [0]\n";
    let p = study_file(tmp.path(), "huge", body);
    let out = studies().arg("check").arg(&p).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("size: 10000000 design points; estimated run time"),
        "{text}"
    );
    assert!(
        text.contains("needs") || text.contains("without --force"),
        "{text}"
    );
    let e = refused(
        studies()
            .args(["run", "-q", "--out"])
            .arg(tmp.path().join("o"))
            .arg(&p)
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("10000000 design points") && e.contains("--force"),
        "{e}"
    );
    // a soft limit is lifted by --force: twist_steps above 10^4 on one point
    let p = study_file(
        tmp.path(),
        "fine",
        "[sweep]\n\"fem_fit.pole_count\" = [4]\n[metrics]\ntheta_h_steps = 4\ntwist_steps = 20000\n",
    );
    refused(
        studies()
            .args(["run", "-q", "--out"])
            .arg(tmp.path().join("f"))
            .arg(&p)
            .output()
            .unwrap(),
    );
    studies()
        .args(["run", "-q", "--force", "--out"])
        .arg(tmp.path().join("f"))
        .arg(&p)
        .assert()
        .success();
}

#[test]
fn jobs_are_capped_at_the_cpus_unless_oversubscribed() {
    let tmp = tempfile::tempdir().unwrap();
    let study = small(tmp.path());
    let cpus = std::thread::available_parallelism().unwrap().get();
    studies()
        .args(["run", "-q", "--jobs", "5000", "--out"])
        .arg(tmp.path().join("a"))
        .arg(&study)
        .assert()
        .success()
        .stderr(predicates::str::contains(format!(
            "--jobs 5000 capped at {cpus}"
        )));
    let e = refused(
        studies()
            .args(["run", "-q", "--jobs", "5000", "--oversubscribe", "--out"])
            .arg(tmp.path().join("b"))
            .arg(&study)
            .output()
            .unwrap(),
    );
    assert!(e.contains("--jobs") && e.contains("1024"), "{e}");
    let out = studies()
        .args(["run", "-q", "--oversubscribe", "--jobs"])
        .arg((cpus + 1).to_string())
        .arg("--out")
        .arg(tmp.path().join("c"))
        .arg(&study)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        read(&tmp.path().join("a/results.csv")),
        read(&tmp.path().join("c/results.csv"))
    );
}

// ---- command-line polish ----------------------------------------------------------------------

#[test]
fn help_starts_with_a_description_for_users() {
    let out = studies().arg("--help").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let first = text.lines().next().unwrap();
    assert!(first.starts_with("Design exploration"), "{first}");
    assert!(!text.contains("clap"), "{text}");
}

#[test]
fn check_finds_studies_like_run_and_tells_a_study_from_a_design() {
    let out = studies()
        .args(["check", "fem_fit_demo.toml"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("sweep: grid, 96 design points"), "{text}");
    studies().args(["check", "fem_fit_demo"]).assert().success();
    // a study without base_design is a study with a missing key, not a design
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("nobase.toml");
    std::fs::write(&p, "name = \"x\"\n[sweep]\n\"fem_fit.pole_count\" = [4]\n").unwrap();
    let e = refused(studies().arg("check").arg(&p).output().unwrap());
    assert!(
        e.contains("base_design") && !e.contains("unknown field"),
        "{e}"
    );
    // the sweep mode as the file spells it
    let z = study_file(
        tmp.path(),
        "z",
        "[sweep]\nmode = \"zip\"\n\"fem_fit.pole_count\" = [2, 4]\n\"fem_fit.amplitude_nm\" = [0.1, 0.2]\n",
    );
    let out = studies().arg("check").arg(&z).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("sweep: zip, 2 design points"), "{text}");
}

#[test]
fn run_set_overrides_the_base_design_of_every_point() {
    let tmp = tempfile::tempdir().unwrap();
    let study = small(tmp.path());
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    studies()
        .args(["run", "-q", "--out"])
        .arg(&a)
        .arg(&study)
        .assert()
        .success();
    studies()
        .args([
            "run",
            "-q",
            "--set",
            "propeller.inertia_z_kg_m2=8e-5",
            "--out",
        ])
        .arg(&b)
        .arg(&study)
        .assert()
        .success();
    // four times the inertia: half the natural frequency, the same stiffness
    let col = |dir: &Path, name: &str| -> Vec<f64> {
        let text = read(&dir.join("results.csv"));
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let i = r.headers().unwrap().iter().position(|h| h == name).unwrap();
        r.records()
            .map(|x| x.unwrap()[i].parse().unwrap())
            .collect()
    };
    let base_i = {
        let d = read(&repo().join("geometry/chocron2014.toml"));
        let v: toml::Table = toml::from_str(&d).unwrap();
        let p = &v["propeller"]["inertia_z_kg_m2"];
        p.get("value").unwrap_or(p).as_float().unwrap()
    };
    let (fa, fb) = (col(&a, "natural_freq_hz"), col(&b, "natural_freq_hz"));
    for (x, y) in fa.iter().zip(&fb) {
        let want = x * (base_i / 8e-5).sqrt();
        assert!((y - want).abs() <= 1e-9 * want, "{x} {y} {want}");
    }
    assert_eq!(
        col(&a, "stiffness_nm_per_rad"),
        col(&b, "stiffness_nm_per_rad")
    );
    assert!(read(&b.join("study.json")).contains("overrides"));
    assert!(!read(&a.join("study.json")).contains("overrides"));
    // a swept key cannot be set
    let e = refused(
        studies()
            .args(["run", "-q", "--set", "fem_fit.pole_count=4", "--out"])
            .arg(tmp.path().join("c"))
            .arg(&study)
            .output()
            .unwrap(),
    );
    assert!(e.contains("--set") && e.contains("swept"), "{e}");
}

#[test]
fn negative_numbers_are_values_and_errors_name_the_right_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("neg.csv");
    studies()
        .args([
            "simulate",
            "geometry/chocron2014.toml",
            "--voltage",
            "-6",
            "--duration",
            "0.2",
            "--out",
        ])
        .arg(&csv)
        .assert()
        .success();
    let e = refused(
        studies()
            .args([
                "simulate",
                "geometry/chocron2014.toml",
                "--alpha-to-deg",
                "400",
            ])
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("--alpha-to-deg") && !e.contains("--alpha-deg"),
        "{e}"
    );
}

#[test]
fn noise_level_ripple_is_written_as_zero() {
    // at α = 0 the FEM fit does not depend on θh: its ripple is exactly 0, not 1e-14 %
    let tmp = tempfile::tempdir().unwrap();
    let study = study_file(
        tmp.path(),
        "flat",
        "[sweep]\n\"fem_fit.pole_count\" = [2, 4, 6, 8, 10, 12]\n\"fem_fit.amplitude_nm\" = [0.07, 0.1, 0.2]\n[metrics]\nalpha_deg = [0]\ntheta_h_steps = 24\n",
    );
    let out = tmp.path().join("o");
    studies()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(&study)
        .assert()
        .success();
    let text = read(&out.join("results.csv"));
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let i = r
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "torque_ripple_pct")
        .unwrap();
    for rec in r.records() {
        assert_eq!(&rec.unwrap()[i], "0");
    }
    assert!(read(&out.join("summary.md")).contains("noise-level values are written 0"));
}

#[test]
fn a_dead_band_has_zero_stiffness_and_zero_natural_frequency() {
    // N = 2 with 110° limbs (magnet_count's first point): flat torque at zero twist; the
    // network's stiffness there is −7.4e-11 N·m/rad of interpolation noise, written 0
    let tmp = tempfile::tempdir().unwrap();
    let study = study_file(
        tmp.path(),
        "dead",
        "[models]\ncoupling = \"reluctance\"\n[sweep]\nmode = \"zip\"\n\"magnetics.pole_count\" = [2]\n\"magnetics.limb_span_deg\" = [110.0]\n[metrics]\ncompute = [\"stiffness_nm_per_rad\", \"slip_torque_nm\", \"natural_freq_hz\"]\n",
    );
    let out = tmp.path().join("o");
    studies()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(&study)
        .assert()
        .success();
    let csv = read(&out.join("results.csv"));
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    // point, pole_count, limb_span_deg, alpha, stiffness, slip, natural_freq, error
    assert_eq!((row[4], row[6]), ("0", "0"), "{csv}");
    assert!(row[5].parse::<f64>().unwrap() > 0.01, "{csv}");
}
