//! `studies merge DIR... --out DIR`: shard outputs → the files of a single-machine run.
//!
//! Every input must hold the same `study.json` (same study, base design and tool version);
//! every design point 0..points must appear exactly once, in `results.csv` and in
//! `results.jsonl`. Rows are text, written in point order, so the merged files are byte-identical
//! to an unsharded run; the summary and plots are then drawn from the merged table.

use crate::error::Error;
use crate::export::{files, write_reports, ResultsTable};
use crate::runner::point_of_csv;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a merge did.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeSummary {
    /// Shard directories read.
    pub inputs: Vec<PathBuf>,
    /// Rows written.
    pub points: usize,
    /// Rows with an error.
    pub failed: usize,
}

/// The shard directories named by `inputs`: a directory holding `results.csv` is itself an
/// input; otherwise its `shard-*` sub-directories are (sorted by name).
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut out = Vec::new();
    for d in inputs {
        if d.join(files::RESULTS_CSV).is_file() {
            out.push(d.clone());
            continue;
        }
        let rd = std::fs::read_dir(d).map_err(|e| Error::io(d, e))?;
        let mut subs: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("shard-"))
                    && p.join(files::RESULTS_CSV).is_file()
            })
            .collect();
        if subs.is_empty() {
            return Err(Error::Merge(format!(
                "{}: no results.csv and no shard-* directories",
                d.display()
            )));
        }
        subs.sort();
        out.extend(subs);
    }
    Ok(out)
}

fn read(p: &Path) -> Result<String, Error> {
    std::fs::read_to_string(p).map_err(|e| Error::io(p, e))
}

/// Merges shard directories into `out`.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<MergeSummary, Error> {
    let dirs = expand_inputs(inputs)?;
    if dirs.is_empty() {
        return Err(Error::Merge("no input directories".into()));
    }
    let study_json = read(&dirs[0].join(files::STUDY_JSON))?;
    let meta: serde_json::Value = serde_json::from_str(&study_json).map_err(|e| {
        Error::Merge(format!(
            "{}: {e}",
            dirs[0].join(files::STUDY_JSON).display()
        ))
    })?;
    let total = meta["points"]
        .as_u64()
        .ok_or_else(|| Error::Merge("study.json has no `points`".into()))? as usize;
    let name = meta["study"]["name"]
        .as_str()
        .unwrap_or("study")
        .to_string();
    let mut header: Option<String> = None;
    let mut csv_rows: BTreeMap<usize, (String, usize)> = BTreeMap::new();
    let mut json_rows: BTreeMap<usize, String> = BTreeMap::new();
    for (di, d) in dirs.iter().enumerate() {
        if read(&d.join(files::STUDY_JSON))? != study_json {
            return Err(Error::Merge(format!(
                "{} holds a different study than {} (study.json differs)",
                d.display(),
                dirs[0].display()
            )));
        }
        let csv = read(&d.join(files::RESULTS_CSV))?;
        let mut lines = csv.split_inclusive('\n');
        let h = lines.next().unwrap_or("").to_string();
        match &header {
            None => header = Some(h),
            Some(h0) if *h0 != h => {
                return Err(Error::Merge(format!(
                    "{}: results.csv header differs",
                    d.display()
                )))
            }
            _ => {}
        }
        for l in lines {
            if !l.ends_with('\n') {
                return Err(Error::Merge(format!("{}: results.csv ends with a partial row (interrupted shard? run it again with --resume)", d.display())));
            }
            let p = point_of_csv(l).ok_or_else(|| {
                Error::Merge(format!("{}: row without a point index: {l}", d.display()))
            })?;
            if let Some((_, other)) = csv_rows.insert(p, (l.to_string(), di)) {
                return Err(Error::Merge(format!(
                    "design point {p} appears twice: in {} and {}",
                    dirs[other].display(),
                    d.display()
                )));
            }
        }
        for l in read(&d.join(files::RESULTS_JSONL))?.split_inclusive('\n') {
            let p = serde_json::from_str::<serde_json::Value>(l)
                .ok()
                .and_then(|v| v["point"].as_u64())
                .ok_or_else(|| Error::Merge(format!("{}: bad results.jsonl line", d.display())))?
                as usize;
            if json_rows.insert(p, l.to_string()).is_some() {
                return Err(Error::Merge(format!(
                    "design point {p} appears twice in results.jsonl files"
                )));
            }
        }
    }
    let missing: Vec<usize> = (0..total).filter(|p| !csv_rows.contains_key(p)).collect();
    if !missing.is_empty() {
        let list: Vec<String> = missing.iter().take(10).map(|p| p.to_string()).collect();
        return Err(Error::Merge(format!(
            "{} of {total} design points missing ({}{}): a shard is absent, failed or was interrupted",
            missing.len(),
            list.join(", "),
            if missing.len() > 10 { ", …" } else { "" }
        )));
    }
    if let Some(p) = csv_rows.keys().find(|&&p| p >= total) {
        return Err(Error::Merge(format!(
            "design point {p} is beyond the study's {total} points"
        )));
    }
    if json_rows.len() != total || json_rows.keys().ne(csv_rows.keys()) {
        return Err(Error::Merge(
            "results.jsonl and results.csv hold different design points".into(),
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let _ = std::fs::remove_dir_all(out.join(files::PLOTS_DIR));
    let csv_text: String = header
        .into_iter()
        .chain(csv_rows.into_values().map(|v| v.0))
        .collect();
    let jsonl_text: String = json_rows.into_values().collect();
    for (f, text) in [
        (files::STUDY_JSON, &study_json),
        (files::RESULTS_CSV, &csv_text),
        (files::RESULTS_JSONL, &jsonl_text),
    ] {
        let p = out.join(f);
        std::fs::write(&p, text).map_err(|e| Error::io(&p, e))?;
    }
    let table = ResultsTable::parse(&csv_text, &out.join(files::RESULTS_CSV))?;
    write_reports(out, &name, &study_json, &table)?;
    Ok(MergeSummary {
        inputs: dirs,
        points: total,
        failed: table.failed_rows(),
    })
}
