//! `studies check FILE`: validate a design (or study) file and print the resolved values; for a
//! study, its size and an estimate of its run time.

use rmct_study::spec::design_file::{describe, load_design};
use rmct_study::{LoadOptions, Study};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `studies check`.
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// A design file (geometry/*.toml) or a study file (studies/*.toml); a bare name is also
    /// looked up in studies/ and geometry/, as `run` does.
    file: String,
}

/// The file named `name`: as given, else `studies/NAME[.toml]`, else `geometry/NAME[.toml]`.
fn find(name: &str) -> PathBuf {
    let p = PathBuf::from(name);
    if p.is_file() {
        return p;
    }
    if let Ok(s) = rmct_study::find_study(name) {
        return s;
    }
    for c in [
        Path::new("geometry").join(name),
        Path::new("geometry").join(format!("{name}.toml")),
    ] {
        if c.is_file() {
            return c;
        }
    }
    p
}

pub fn execute(a: &CheckArgs) -> anyhow::Result<ExitCode> {
    let path = find(&a.file);
    if is_optimisation(&path) {
        return check_optimisation(&path);
    }
    if rmct_study::spec::study_file::looks_like_study(&path) {
        return check_study(&path);
    }
    let loaded = load_design(&path, &[])?;
    if loaded.design.coupling_table.is_some() {
        // the table must form a grid, as `--coupling table` needs it
        rmct_study::model::models::build_table(&loaded.design)?;
    }
    print!("{}", describe(&loaded.design));
    eprintln!("{}: valid design `{}`", path.display(), loaded.design.name);
    Ok(ExitCode::SUCCESS)
}

fn check_study(path: &Path) -> anyhow::Result<ExitCode> {
    let forced = LoadOptions {
        limits: rmct_study::Limits { force: true },
        ..LoadOptions::default()
    };
    let study = Study::load_with(path, &forced)?;
    print!("{}", study.describe());
    let n = study.point_count();
    let cpus = std::thread::available_parallelism()
        .map(|c| c.get())
        .unwrap_or(1);
    // the estimate: the mean time of the first, middle and last points, times the points,
    // over the CPUs (a sweep's far end can cost more, or fail: both show here)
    let mut timed: Vec<usize> = vec![0, n / 2, n.saturating_sub(1)];
    timed.dedup();
    let mut total = 0.0;
    let mut failed = Vec::new();
    for &i in &timed {
        let t0 = Instant::now();
        let row = rmct_study::evaluate(&study, &study.point(i));
        total += t0.elapsed().as_secs_f64();
        if let Some(e) = row.error {
            failed.push(format!("point {i}: {e}"));
        }
    }
    let secs = total / timed.len() as f64;
    println!(
        "size: {n} design points; estimated run time {} on {cpus} CPUs (points {} took {secs:.3} s each on average{})",
        human_secs(secs * n as f64 / cpus as f64),
        timed.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", "),
        if failed.is_empty() {
            String::new()
        } else {
            format!("; failed: {}", failed.join("; "))
        }
    );
    if let Some(v) = &study.verify {
        println!(
            "verify: then up to {} designs ({} per metric x {} metrics) at the mesh level, not in this estimate (seconds to a minute each: docs/study-file.md, \"[verify]\")",
            (v.top * v.metrics.len()).min(n),
            v.top,
            v.metrics.len()
        );
    }
    if let Err(e) = Study::load(path) {
        println!(
            "note: `studies run` refuses this study without --force: {}",
            e.report()
        );
    }
    eprintln!("{}: valid study `{}`", path.display(), study.name);
    Ok(ExitCode::SUCCESS)
}

/// A TOML file with a top-level `[optimize]` table.
fn is_optimisation(path: &Path) -> bool {
    rmct_study::model::input_file::read_capped(
        path,
        rmct_study::model::input_file::MAX_TOML_BYTES,
        "an optimisation file",
    )
    .ok()
    .and_then(|t| toml::from_str::<toml::Table>(&t).ok())
    .is_some_and(|t| t.contains_key("optimize"))
}

fn check_optimisation(path: &Path) -> anyhow::Result<ExitCode> {
    use rmct_study::optimize::batch::evaluate_batch;
    let os = rmct_study::optimize::OptimizeStudy::load(path, &LoadOptions::default())?;
    let c = &os.config;
    println!("optimisation `{}`: {}", os.study.name, os.study.description);
    println!(
        "algorithm {:?}, population {}, {} generations after the first, seed {}",
        c.algorithm, c.population, os.generations, c.seed
    );
    for v in &os.variables {
        println!("  variable {}: {:?}", v.key, v.variable);
    }
    for o in &os.objectives {
        let goal = if o.maximize { "max" } else { "min" };
        println!(
            "  objective: {goal} {} at {} deg",
            o.metric.name(),
            o.alpha_deg
        );
    }
    for k in &os.constraints {
        let rel = if k.upper { "<=" } else { ">=" };
        println!(
            "  constraint: {} {rel} {} at {} deg",
            k.metric.name(),
            k.bound,
            k.alpha_deg
        );
    }
    let designs = c.population as u64 * (1 + os.generations);
    let cpus = std::thread::available_parallelism()
        .map(|c| c.get())
        .unwrap_or(1);
    // the estimate: the first design's time, times the designs, over the CPUs
    let x0: Vec<Vec<f64>> = os.optimizer().initial().into_iter().take(1).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let t0 = Instant::now();
    let rows = evaluate_batch(&os, &x0, 0, &pool);
    let secs = t0.elapsed().as_secs_f64();
    let failed = rows.iter().flatten().any(|r| r.error.is_some());
    println!(
        "size: {designs} evaluations of {} rows each; estimated run time {} on {cpus} CPUs (the first design took {secs:.3} s{})",
        os.alphas_deg.len(),
        human_secs(secs * designs as f64 / cpus as f64),
        if failed { ", and failed" } else { "" }
    );
    eprintln!("{}: valid optimisation `{}`", path.display(), os.study.name);
    Ok(ExitCode::SUCCESS)
}

/// `0.25 s`, `42 s`, `12 min`, `3.5 h`, `2.1 days`.
fn human_secs(s: f64) -> String {
    if s < 10.0 {
        format!("{s:.2} s")
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} days", s / 86_400.0)
    }
}
