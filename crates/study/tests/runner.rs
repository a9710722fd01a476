//! The runner's contract: results do not depend on the thread count, on sharding, or on an
//! interruption followed by `resume`; a bad design point becomes a row with its error; a bad
//! study file is one error naming file, line and key.
use rmct_study::{merge, Error, Observer, PointResult, Runner, Shard, Study};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

fn geometry() -> String {
    format!(
        "{}/../../geometry/chocron2014.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn study_text(sweep: &str) -> String {
    format!(
        "name = \"t\"\nbase_design = \"{}\"\n[models]\ncoupling = \"fem-fit\"\n[sweep]\n{sweep}\n[metrics]\nalpha_deg = [0, 30]\ntheta_h_steps = 24\n",
        geometry()
    )
}

const SWEEP: &str = "\"fem_fit.pole_count\" = [2, 4, 6, 8]\n\"fem_fit.amplitude_nm\" = { start = 0.1, stop = 0.13, steps = 4 }\n\"propeller.inertia_z_kg_m2\" = [2.0e-5, -1.0e-5]\n";

fn load(dir: &Path, text: &str) -> Result<Study, Error> {
    let p = dir.join("study.toml");
    std::fs::write(&p, text).unwrap();
    Study::load(&p)
}

/// Every file under `dir` (relative path → bytes), sorted.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().is_some_and(|n| n == ".lock") {
                // the output-directory lock holds the pid of the last run
            } else {
                out.push((
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn jobs_shards_and_resume_give_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let study = load(tmp.path(), &study_text(SWEEP)).unwrap();
    assert_eq!(study.point_count(), 4 * 4 * 2 * 2);
    let one = tmp.path().join("one");
    let s1 = Runner::new(&study, &one).jobs(1).run().unwrap();
    assert!(s1.complete() && !s1.interrupted);
    // the negative inertia rows fail with the key named, the others do not
    assert_eq!(s1.failed, 32);
    let csv = std::fs::read_to_string(one.join("results.csv")).unwrap();
    let bad = csv.lines().find(|l| l.contains(",-1e-5,")).unwrap();
    assert!(
        bad.contains("propeller.inertia_z_kg_m2") && bad.contains("> 0"),
        "{bad}"
    );
    let good = csv.lines().nth(1).unwrap();
    assert!(good.ends_with(','), "no error on a valid point: {good}");
    let reference = snapshot(&one);
    assert!(reference.iter().any(|(p, _)| p.starts_with("plots")));

    let two = tmp.path().join("two");
    Runner::new(&study, &two).jobs(2).run().unwrap();
    assert_eq!(snapshot(&two), reference, "--jobs 2 differs from --jobs 1");

    let shards = tmp.path().join("shards");
    for i in 1..=3 {
        let s = Runner::new(&study, &shards)
            .jobs(2)
            .shard(Some(Shard::parse(&format!("{i}/3")).unwrap()))
            .run()
            .unwrap();
        assert!(s.complete());
    }
    let merged = tmp.path().join("merged");
    let m = merge(std::slice::from_ref(&shards), &merged).unwrap();
    assert_eq!((m.inputs.len(), m.points), (3, 64));
    assert_eq!(snapshot(&merged), reference, "merged shards differ");

    // interrupted after 9 rows, then resumed
    struct StopAfter(usize, Arc<AtomicBool>);
    impl Observer for StopAfter {
        fn row_written(&mut self, _r: &PointResult, done: usize, _t: usize) {
            if done >= self.0 {
                self.1.store(true, Ordering::SeqCst);
            }
        }
    }
    let part = tmp.path().join("part");
    let stop = Arc::new(AtomicBool::new(false));
    let s = Runner::new(&study, &part)
        .jobs(2)
        .stop_flag(stop.clone())
        .observer(StopAfter(9, stop))
        .run()
        .unwrap();
    assert!(
        s.interrupted && s.evaluated >= 9 && s.evaluated < 64,
        "{s:?}"
    );
    assert!(!part.join("summary.md").exists());
    // a row cut in half by a kill is dropped on resume
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(part.join("results.csv"))
        .unwrap();
    std::io::Write::write_all(&mut f, b"99,4,0.1").unwrap();
    let r = Runner::new(&study, &part)
        .jobs(2)
        .resume(true)
        .run()
        .unwrap();
    assert_eq!(r.resumed, s.evaluated);
    assert!(r.complete());
    assert_eq!(snapshot(&part), reference, "interrupted + resumed differs");
}

#[test]
fn merge_rejects_missing_and_duplicated_points() {
    let tmp = tempfile::tempdir().unwrap();
    let study = load(
        tmp.path(),
        &study_text("\"fem_fit.pole_count\" = [2, 4, 6]\n"),
    )
    .unwrap();
    let shards = tmp.path().join("shards");
    for i in [1, 2] {
        Runner::new(&study, &shards)
            .jobs(1)
            .shard(Some(Shard::parse(&format!("{i}/3")).unwrap()))
            .run()
            .unwrap();
    }
    let e = merge(std::slice::from_ref(&shards), &tmp.path().join("m"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("2 of 6 design points missing (2, 5"), "{e}");
    let one = shards.join("shard-1-of-3");
    let e = merge(&[one.clone(), one], &tmp.path().join("m"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("appears twice"), "{e}");
}

#[test]
fn resume_refuses_another_study() {
    let tmp = tempfile::tempdir().unwrap();
    let a = load(tmp.path(), &study_text("\"fem_fit.pole_count\" = [2, 4]\n")).unwrap();
    Runner::new(&a, tmp.path().join("o")).run().unwrap();
    let b = load(tmp.path(), &study_text("\"fem_fit.pole_count\" = [2, 6]\n")).unwrap();
    let e = Runner::new(&b, tmp.path().join("o"))
        .resume(true)
        .run()
        .unwrap_err()
        .to_string();
    assert!(e.contains("different study"), "{e}");
}

fn study_error(text: &str) -> (Option<usize>, Option<String>, String) {
    let tmp = tempfile::tempdir().unwrap();
    match load(tmp.path(), text).unwrap_err() {
        Error::StudyFile {
            line,
            key,
            message,
            path,
        } => {
            assert!(path.ends_with("study.toml"));
            (line, key, message)
        }
        other => panic!("not a study-file error: {other}"),
    }
}

#[test]
fn bad_study_files_name_line_and_key() {
    let good = study_text("\"fem_fit.pole_count\" = [2, 4]\n");
    let line_of =
        |needle: &str, text: &str| text.lines().position(|l| l.contains(needle)).map(|i| i + 1);
    // syntax error
    let t = good.replace("[2, 4]", "[2, 4");
    let (line, _, m) = study_error(&t);
    assert!(line.is_some(), "{m}");
    // unknown key
    let t = good.replace("theta_h_steps", "theta_h_stepz");
    let (line, key, m) = study_error(&t);
    assert_eq!(line, line_of("theta_h_stepz", &t), "{m}");
    assert_eq!(key.as_deref(), Some("metrics.theta_h_stepz"));
    // unknown dotted parameter
    let t = good.replace("fem_fit.pole_count", "fem_fit.pole_cont");
    let (line, key, m) = study_error(&t);
    assert_eq!(
        (line, key.as_deref()),
        (line_of("pole_cont", &t), Some("sweep.fem_fit.pole_cont"))
    );
    assert!(m.contains("pole_cont"), "{m}");
    let t = good.replace("fem_fit.pole_count", "magnetz.gap_mm");
    let (line, _, m) = study_error(&t);
    assert_eq!(line, line_of("magnetz", &t), "{m}");
    // empty sweep
    let t = good.replace("\"fem_fit.pole_count\" = [2, 4]", "");
    let (line, key, m) = study_error(&t);
    assert_eq!(
        (line, key.as_deref()),
        (line_of("[sweep]", &t), Some("sweep"))
    );
    assert!(m.contains("empty sweep"), "{m}");
    // steps = 0
    let t = good.replace("[2, 4]", "{ start = 0.1, stop = 0.2, steps = 0 }");
    let (line, key, m) = study_error(&t);
    assert!(m.contains("steps"), "{m}");
    assert_eq!(
        (line, key.as_deref()),
        (
            line_of("steps = 0", &t),
            Some("sweep.fem_fit.pole_count.steps")
        )
    );
    // dynamic metric without a dynamic model
    let t = good.replace("alpha_deg = [0, 30]", "compute = [\"speed_rpm\"]");
    let (_, key, _) = study_error(&t);
    assert_eq!(key.as_deref(), Some("metrics.compute"));
    // unknown metric name
    let t = good.replace("alpha_deg = [0, 30]", "compute = [\"stifness\"]");
    let (line, _, m) = study_error(&t);
    assert!(line.is_some() && m.contains("stifness"), "{m}");
}

#[test]
fn magnet_health_only_for_the_reluctance_network() {
    let tmp = tempfile::tempdir().unwrap();
    let t = study_text("\"models.coupling\" = [\"fem-fit\", \"reluctance\"]\n")
        .replace("alpha_deg = [0, 30]", "alpha_deg = [0]");
    let study = load(tmp.path(), &t).unwrap();
    let s = Runner::new(&study, tmp.path().join("o"))
        .jobs(2)
        .run()
        .unwrap();
    assert!(s.complete() && s.failed == 0, "{s:?}");
    let table =
        rmct_study::output::export::ResultsTable::read(&tmp.path().join("o/results.csv")).unwrap();
    let (b, st) = (
        table.column("magnet_min_b_t").unwrap(),
        table.column("steel_max_b_t").unwrap(),
    );
    assert_eq!(
        (table.number(0, b), table.number(0, st)),
        (None, None),
        "fem-fit has no flux"
    );
    // NdFeB magnets work below B_r (1.2 T) and above 0; steel flux density is positive
    let (bm, bs) = (table.number(1, b).unwrap(), table.number(1, st).unwrap());
    assert!(bm > 0.0 && bm < 1.2 && bs > 0.0, "{bm} {bs}");
}

#[test]
fn dynamic_metrics_of_the_reduced_model_reproduce_fig_10() {
    // Fig. 10: a 6.44 V step at alpha = 0 settles at 885 r/min; in steady state the propeller
    // turns with the motor. At alpha = 30 deg the speed drops (speed_loss_rpm > 0).
    let tmp = tempfile::tempdir().unwrap();
    let t = format!(
        "name = \"dyn\"\nbase_design = \"{}\"\n[models]\ndynamic = \"reduced\"\n[sweep]\n\"operating.alpha_deg\" = [0, 30]\n[metrics]\ncompute = [\"speed_rpm\", \"speed_ripple_rpm\", \"speed_loss_rpm\"]\nduration_s = 4.0\n",
        geometry()
    );
    let study = load(tmp.path(), &t).unwrap();
    let s = Runner::new(&study, tmp.path().join("o"))
        .jobs(2)
        .run()
        .unwrap();
    assert!(s.complete() && s.failed == 0, "{s:?}");
    let table =
        rmct_study::output::export::ResultsTable::read(&tmp.path().join("o/results.csv")).unwrap();
    let col = |n: &str| table.column(n).unwrap();
    let speed0 = table.number(0, col("speed_rpm")).unwrap();
    assert!((speed0 - 885.0).abs() < 0.01 * 885.0, "{speed0}");
    assert_eq!(table.number(0, col("speed_loss_rpm")), Some(0.0));
    let loss30 = table.number(1, col("speed_loss_rpm")).unwrap();
    let speed30 = table.number(1, col("speed_rpm")).unwrap();
    assert!(
        loss30 > 0.0 && (speed0 - speed30 - loss30).abs() < 1e-9,
        "{loss30}"
    );
    // after the ring-down the ripple at alpha = 0 is a small fraction of the speed
    assert!(table.number(0, col("speed_ripple_rpm")).unwrap() < 0.01 * speed0);
}
