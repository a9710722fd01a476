//! Defects a user could lose work with, or wait on forever, through the built `studies` binary:
//! outputs over inputs, mixed or unchecked rows, a run over another study's results, unbounded
//! drives and input files, and the messages of refused requests (one line, exit 2, the flag or
//! key named).
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Duration;

mod common;
use common::{read, repo, studies, studies_path, study_file};

const DESIGN: &str = "geometry/chocron2014.toml";

/// A 12-point FEM-fit study (fractions of a second).
fn small(dir: &Path, name: &str, amplitude_nm: f64) -> PathBuf {
    study_file(
        dir,
        name,
        &format!("[sweep]\n\"fem_fit.pole_count\" = [2, 4, 6, 8, 10, 12]\n\"fem_fit.amplitude_nm\" = [{amplitude_nm}]\n[metrics]\nalpha_deg = [0, 30]\ntheta_h_steps = 8\n"),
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

fn run_small(study: &Path, out: &Path, extra: &[&str]) -> Output {
    studies()
        .args(["run", "-q"])
        .args(extra)
        .arg("--out")
        .arg(out)
        .arg(study)
        .output()
        .unwrap()
}

/// A copy of the prototype design in `dir`.
fn design_copy(dir: &Path) -> PathBuf {
    let p = dir.join("D.toml");
    std::fs::copy(repo().join(DESIGN), &p).unwrap();
    p
}

// ---- data loss or mixing -----------------------------------------------------------------------

#[test]
fn an_output_that_is_an_input_or_another_output_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let d = design_copy(tmp.path());
    let text = read(&d);
    for (cmd, flag) in [
        ("simulate", "--out"),
        ("simulate", "--plot"),
        ("torque", "--out"),
        ("torque", "--plot"),
    ] {
        // the same file under another spelling
        let same = tmp.path().join(".").join("D.toml");
        let e = refused(
            studies()
                .args(
                    [cmd, "--duration", "0.01"]
                        .iter()
                        .take(if cmd == "simulate" { 3 } else { 1 }),
                )
                .arg(&d)
                .arg(flag)
                .arg(&same)
                .output()
                .unwrap(),
        );
        assert!(
            e.contains(flag) && e.contains("DESIGN"),
            "{cmd} {flag}: {e}"
        );
        assert_eq!(read(&d), text, "{cmd} {flag} overwrote the design");
    }
    let x = tmp.path().join("x.csv");
    let e = refused(
        studies()
            .args(["simulate", "--duration", "0.01"])
            .arg(&d)
            .arg("--out")
            .arg(&x)
            .arg("--plot")
            .arg(tmp.path().join("sub/../x.csv"))
            .output()
            .unwrap(),
    );
    assert!(e.contains("--plot") && e.contains("--out"), "{e}");
    assert!(!x.exists());
    // compare's --out-dir over its own input table
    let table = tmp.path().join("compare.csv");
    std::fs::copy(
        repo().join("tests/data/fem/coupling3d_n4_linear.csv"),
        &table,
    )
    .unwrap();
    let bytes = read(&table);
    let e = refused(
        studies()
            .current_dir(tmp.path())
            .args(["compare", "compare.csv", "D.toml", "--out-dir", "."])
            .output()
            .unwrap(),
    );
    assert!(e.contains("--out-dir") && e.contains("input A"), "{e}");
    assert_eq!(read(&table), bytes);
}

#[test]
fn resume_without_study_json_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let study = small(tmp.path(), "small", 0.115);
    let out = tmp.path().join("o");
    assert!(run_small(&study, &out, &[]).status.success());
    std::fs::remove_file(out.join("study.json")).unwrap();
    let csv = read(&out.join("results.csv"));
    // the base design changed meanwhile: nothing shows which rows are of which
    let edited = small(tmp.path(), "small", 0.2);
    let e = refused(run_small(&edited, &out, &["--resume"]));
    assert!(e.contains("no study.json") && e.contains("--resume"), "{e}");
    assert_eq!(read(&out.join("results.csv")), csv);
    assert!(!out.join("study.json").exists());
}

#[test]
fn merge_refuses_a_row_edited_in_a_shard() {
    let tmp = tempfile::tempdir().unwrap();
    let study = small(tmp.path(), "small", 0.115);
    let out = tmp.path().join("o");
    for s in ["1/2", "2/2"] {
        assert!(run_small(&study, &out, &["--shard", s]).status.success());
    }
    let csv_path = out.join("shard-1-of-2/results.csv");
    let csv = read(&csv_path);
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[2].split(',').map(String::from).collect();
    cells[4] = "0.5".into();
    lines[2] = cells.join(",");
    std::fs::write(&csv_path, lines.join("\n") + "\n").unwrap();
    let merged = tmp.path().join("merged");
    let e = refused(
        studies()
            .args(["merge", "-q"])
            .arg(&out)
            .arg("--out")
            .arg(&merged)
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("disagree") && e.contains("design point 2"),
        "{e}"
    );
    assert!(!merged.exists(), "a failed merge leaves no --out");
    // restored, it merges
    std::fs::write(&csv_path, &csv).unwrap();
    studies()
        .args(["merge", "-q"])
        .arg(&out)
        .arg("--out")
        .arg(&merged)
        .assert()
        .success();
}

#[test]
fn compare_refuses_a_table_with_two_rows_for_one_pose() {
    let tmp = tempfile::tempdir().unwrap();
    let text = read(&repo().join("tests/data/fem/coupling3d_n4_linear.csv"));
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // line 3 again, with another propeller torque
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = header
        .iter()
        .position(|h| h.trim() == "propeller_torque_nm")
        .unwrap();
    let mut cells: Vec<String> = lines[2].split(',').map(String::from).collect();
    cells[col] = "0.3".into();
    lines.push(cells.join(","));
    let n = lines.len();
    let table = tmp.path().join("dup.csv");
    std::fs::write(&table, lines.join("\n") + "\n").unwrap();
    let e = refused(
        studies()
            .arg("compare")
            .arg(&table)
            .arg(DESIGN)
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("duplicate pose") && e.contains(&format!("dup.csv:{n}")) && e.contains("line 3"),
        "{e}"
    );
}

#[test]
fn a_run_into_another_studys_results_needs_overwrite() {
    let tmp = tempfile::tempdir().unwrap();
    let first = small(tmp.path(), "first", 0.115);
    let second = small(tmp.path(), "second", 0.2);
    let out = tmp.path().join("o");
    assert!(run_small(&first, &out, &[]).status.success());
    let csv = read(&out.join("results.csv"));
    let e = refused(run_small(&second, &out, &[]));
    assert!(
        e.contains("different study") && e.contains("--overwrite"),
        "{e}"
    );
    assert_eq!(read(&out.join("results.csv")), csv);
    // the same study again is fine (same bytes), and --overwrite replaces the other's
    assert!(run_small(&first, &out, &[]).status.success());
    assert_eq!(read(&out.join("results.csv")), csv);
    assert!(run_small(&second, &out, &["--overwrite"]).status.success());
    assert_ne!(read(&out.join("results.csv")), csv);
    // rows without study.json are of an unknown study
    std::fs::remove_file(out.join("study.json")).unwrap();
    let e = refused(run_small(&first, &out, &[]));
    assert!(e.contains("without a study.json"), "{e}");
}

// ---- hangs and aborts ------------------------------------------------------------------------

#[test]
fn voltages_and_loads_beyond_the_motor_are_refused_at_once() {
    for (flag, value) in [
        ("--voltage", "1e9"),
        ("--voltage", "-1e9"),
        ("--load-nm", "1e6"),
        ("--load-nm", "-1e3"),
    ] {
        let e = refused(
            studies()
                .args(["simulate", DESIGN, flag, value])
                .timeout(Duration::from_secs(30))
                .output()
                .unwrap(),
        );
        assert!(
            e.contains(&format!("error: {flag}:")) && e.contains("motor"),
            "{e}"
        );
    }
    // in a study: an error row, and the run ends; `check` times the failing point too
    let tmp = tempfile::tempdir().unwrap();
    let study = study_file(
        tmp.path(),
        "volts",
        "[models]\ncoupling = \"fem-fit\"\ndynamic = \"reduced\"\n[sweep]\n\"operating.voltage_v\" = [6.44, 1e9]\n[metrics]\nduration_s = 1.0\nwindow_s = 0.2\n",
    );
    let out = tmp.path().join("o");
    let r = studies()
        .args(["run", "-q", "--out"])
        .arg(&out)
        .arg(&study)
        .timeout(Duration::from_secs(120))
        .output()
        .unwrap();
    assert_eq!(
        r.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let csv = read(&out.join("results.csv"));
    let last = csv.lines().nth(2).unwrap();
    assert!(
        last.contains("operating.voltage_v") && last.contains("motor"),
        "{last}"
    );
    let c = studies()
        .arg("check")
        .arg(&study)
        .timeout(Duration::from_secs(120))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&c.stdout);
    assert!(!text.contains("run time 0 s"), "{text}");
    assert!(text.contains("failed: point 1"), "{text}");
}

#[test]
fn input_files_are_capped_and_a_table_header_is_read_first() {
    let tmp = tempfile::tempdir().unwrap();
    let with_table = |file: &str| {
        let p = tmp.path().join("T.toml");
        std::fs::write(
            &p,
            read(&repo().join(DESIGN))
                + &format!("\n[coupling_table]\nfile = \"{file}\"\npole_count = 4\n"),
        )
        .unwrap();
        p
    };
    let e = refused(
        studies()
            .args(["torque", "--coupling", "table"])
            .arg(with_table("/dev/zero"))
            .timeout(Duration::from_secs(30))
            .output()
            .unwrap(),
    );
    assert!(e.contains("/dev/zero") && e.contains("header line"), "{e}");
    // a large file: refused by its size, before it is read
    let big = tmp.path().join("big.csv");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(100 << 20).unwrap();
    let e = refused(
        studies()
            .args(["torque", "--coupling", "table"])
            .arg(with_table(big.to_str().unwrap()))
            .output()
            .unwrap(),
    );
    assert!(e.contains("big.csv") && e.contains("64 MiB"), "{e}");
    // a wrong header is refused from the header alone (the rest is not even text)
    let garbage = tmp.path().join("garbage.csv");
    let mut bytes = b"a,b,c\n".to_vec();
    bytes.extend(std::iter::repeat_n(0xFFu8, 1 << 20));
    std::fs::write(&garbage, bytes).unwrap();
    let e = refused(
        studies()
            .arg("compare")
            .arg(&garbage)
            .arg(DESIGN)
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("garbage.csv:1") && e.contains("missing column"),
        "{e}"
    );
    // a design file that is a device
    let e = refused(
        studies()
            .args(["check", "/dev/zero"])
            .timeout(Duration::from_secs(30))
            .output()
            .unwrap(),
    );
    assert!(e.contains("limit"), "{e}");
}

#[test]
fn a_huge_forced_duration_is_an_error_not_an_abort() {
    let e = refused(
        studies()
            .args(["simulate", DESIGN, "--duration", "1e12", "--force"])
            .timeout(Duration::from_secs(30))
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("--sample-interval") && e.contains("even with --force"),
        "{e}"
    );
}

// ---- messages --------------------------------------------------------------------------------

#[test]
fn refusals_name_the_flag_or_key_at_fault() {
    let tmp = tempfile::tempdir().unwrap();
    let e = refused(
        studies()
            .args(["simulate", DESIGN, "--load-nm", "nan"])
            .output()
            .unwrap(),
    );
    assert!(e.contains("--load-nm") && !e.contains("--voltage"), "{e}");
    let e = refused(
        studies()
            .args(["simulate", DESIGN, "--set", "motor.resistance_ohm=1e400"])
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("1e400") && e.contains("not a finite number"),
        "{e}"
    );
    let e = refused(
        studies()
            .args([
                "run",
                "magnet_count",
                "--set",
                "magnetics.pole_count=6",
                "--out",
            ])
            .arg(tmp.path().join("o"))
            .output()
            .unwrap(),
    );
    assert!(e.contains("swept") && !e.contains("limb_span"), "{e}");
    let dir = tmp.path().join("DIR.toml");
    std::fs::create_dir(&dir).unwrap();
    let e = refused(studies().arg("run").arg(&dir).output().unwrap());
    assert!(e.contains("is a directory"), "{e}");
}

#[test]
fn merge_of_shards_of_different_counts_says_so_and_leaves_no_out() {
    let tmp = tempfile::tempdir().unwrap();
    let study = small(tmp.path(), "small", 0.115);
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    assert!(run_small(&study, &a, &["--shard", "1/2"]).status.success());
    assert!(run_small(&study, &b, &["--shard", "2/3"]).status.success());
    let merged = tmp.path().join("merged");
    let e = refused(
        studies()
            .args(["merge", "-q"])
            .arg(a.join("shard-1-of-2"))
            .arg(b.join("shard-2-of-3"))
            .arg("--out")
            .arg(&merged)
            .output()
            .unwrap(),
    );
    assert!(
        e.contains("different shard counts") && !e.contains("twice"),
        "{e}"
    );
    assert!(!merged.exists());
}

#[test]
fn sigterm_stops_a_run_like_ctrl_c() {
    let tmp = tempfile::tempdir().unwrap();
    let study = study_file(
        tmp.path(),
        "slow",
        "[sweep]\n\"fem_fit.amplitude_nm\" = { start = 0.1, stop = 0.2, steps = 1000 }\n\"fem_fit.pole_count\" = [4, 8]\n[metrics]\nalpha_deg = [0, 30]\ntheta_h_steps = 720\n",
    );
    let out = tmp.path().join("o");
    let child = std::process::Command::new(studies_path())
        .args(["run", "--jobs", "1", "--out"])
        .arg(&out)
        .arg(&study)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let csv = out.join("results.csv");
    let t0 = std::time::Instant::now();
    while read_rows(&csv) < 3 {
        assert!(t0.elapsed().as_secs() < 120, "no rows written");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    let done = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(read_rows(&csv) >= 3);
}

fn read_rows(csv: &Path) -> usize {
    std::fs::read_to_string(csv)
        .map(|s| s.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

#[test]
fn compare_fidelity_both_fails_before_printing_when_a_level_cannot_be_built() {
    // the FEM geometry at N = 8 with 27.5° limbs, wider than the pole faces: a valid design
    // that only the mesh level represents, so the network level cannot be built; both levels'
    // sides are built before anything is computed, so nothing is printed
    let dir = tempfile::tempdir().unwrap();
    let text = read(&repo().join("geometry/fem_n4.toml"));
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            // line 56: [magnetics] pole_count (line 17 is the FEM fit's); line 59 the limbs
            if i == 55 && l.starts_with("pole_count = 4") {
                "pole_count = 8".to_string()
            } else if i == 58 && l.starts_with("limb_span_deg") {
                l.replace("value = 45.0", "value = 27.5")
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(
        lines[55] == "pole_count = 8" && lines[58].contains("27.5"),
        "the FEM design's layout changed"
    );
    let design = dir.path().join("n8.toml");
    std::fs::write(&design, lines.join("\n")).unwrap();
    let out = studies()
        .arg("compare")
        .args([&design, &design])
        .args(["--coupling-a", "reluctance", "--coupling-b", "reluctance"])
        .args(["--fidelity", "both", "--mesh", "coarse", "--alpha-deg", "0"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot represent this design"), "{err}");
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn docs_give_the_hydro_ranges_the_code_enforces() {
    let doc = read(&repo().join("docs/design-file.md"));
    for (key, range) in [
        ("diameter_mm", "(0, 2000]"),
        ("water_density_kg_m3", "[800, 1300]"),
    ] {
        let row = doc
            .lines()
            .find(|l| l.starts_with(&format!("| `propeller.hydro.{key}`")))
            .unwrap_or_else(|| panic!("no row for {key}"));
        assert!(row.contains(range), "{row}");
    }
    // and the code does enforce them
    for (key, bad) in [("water_density_kg_m3", "799"), ("diameter_mm", "2001")] {
        let e = refused(
            studies()
                .args(["torque", "geometry/chocron2014_underwater.toml", "--set"])
                .arg(format!("propeller.hydro.{key}={bad}"))
                .output()
                .unwrap(),
        );
        assert!(e.contains(key), "{e}");
    }
}

#[test]
fn help_readme_and_csv_say_what_the_commands_do() {
    for cmd in ["simulate", "torque"] {
        let out = studies().args([cmd, "--help"]).output().unwrap();
        let help = String::from_utf8_lossy(&out.stdout);
        let coupling = help
            .split("--coupling")
            .nth(1)
            .unwrap_or_else(|| panic!("{help}"));
        assert!(
            coupling[..400.min(coupling.len())].contains("table"),
            "{cmd}: {help}"
        );
    }
    // the README lists every column of simulate's CSV
    let readme = read(&repo().join("README.md")).replace('\n', " ");
    for c in rmct_study::commands::csv_out::TIMESERIES_COLUMNS {
        assert!(
            readme.contains(&format!(" {c},"))
                || readme.contains(&format!(" {c}`"))
                || readme.contains(&format!("`{c},")),
            "README lacks {c}"
        );
    }
    // α as given: 30, not 29.999999999999996
    let out = studies()
        .args([
            "simulate",
            DESIGN,
            "--alpha-deg",
            "30",
            "--duration",
            "0.01",
        ])
        .output()
        .unwrap();
    let csv = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    let row = csv.lines().nth(1).unwrap();
    assert_eq!(row.split(',').nth(4), Some("30"), "{row}");
}

/// On a terminal `simulate` without `--out` prints the summary, not thousands of CSV lines
/// (run under script(1) for a pseudo-terminal; skipped where it is missing).
#[test]
fn simulate_on_a_terminal_prints_no_csv() {
    if std::process::Command::new("script")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("script(1) missing: skipped");
        return;
    }
    let cmd = format!(
        "{} simulate {} --duration 0.5",
        studies_path().display(),
        repo().join(DESIGN).display()
    );
    let out = std::process::Command::new("script")
        .args(["-qec", &cmd, "/dev/null"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("final:") && text.contains("--out"), "{text}");
    assert!(text.lines().count() < 10, "{text}");
}
