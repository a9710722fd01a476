//! `studies merge DIR... --out DIR`: shard outputs → the files of a single-machine run.
//!
//! Every input must hold the same `study.json` (same study, base design and tool version);
//! every design point 0..points must appear exactly once, in `results.csv` and in
//! `results.jsonl`. Rows are text, written in point order, so the merged files are byte-identical
//! to an unsharded run; the summary and plots are then drawn from the merged table.
//!
//! Merge takes shard directories only (they hold `shard.json`): a plain run's `results.csv`
//! next to `shard-*` directories is refused rather than merged, and so is an output directory
//! that is a shard, lies inside one, is a shard parent or is one of the inputs. Every input
//! shard and the output are locked ([`crate::run::lock`]) while the merge runs.

use crate::error::Error;
use crate::error::MergeError;
use crate::output::export::{files, write_reports, ResultsTable};
use crate::run::lock::DirLock;
use crate::run::runner::point_of_csv;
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

/// Whether `d` is a shard directory (written by `studies run --shard`: it holds `shard.json`).
fn is_shard(d: &Path) -> bool {
    d.join(files::SHARD_JSON).is_file()
}

/// The shard directories named by `inputs`: a shard directory is itself an input; otherwise
/// its `shard-*` sub-directories are (sorted by name). A plain run (a `results.csv` without
/// `shard.json`) is refused, alone or next to shards.
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut out = Vec::new();
    for d in inputs {
        if is_shard(d) {
            out.push(d.clone());
            continue;
        }
        let rd = std::fs::read_dir(d).map_err(|e| Error::io(d, e))?;
        let mut subs: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.is_dir()
                    && p.file_name()
                        .is_some_and(|n| n.to_string_lossy().starts_with("shard-"))
            })
            .collect();
        subs.sort();
        if let Some(s) = subs.iter().find(|s| !is_shard(s)) {
            return Err(MergeError::NotAShard(s.clone()).into());
        }
        let plain = d.join(files::RESULTS_CSV).is_file();
        match (plain, subs.is_empty()) {
            (true, false) => return Err(MergeError::PlainRunBesideShards(d.clone()).into()),
            (true, true) => return Err(MergeError::PlainRun(d.clone()).into()),
            (false, true) => return Err(MergeError::NoShards(d.clone()).into()),
            (false, false) => out.extend(subs),
        }
    }
    Ok(out)
}

/// The absolute, symlink-free form of `p`, or of its nearest existing ancestor joined with
/// the rest (for an output directory not created yet).
fn resolved(p: &Path) -> PathBuf {
    let mut rest = Vec::new();
    let mut cur = p.to_path_buf();
    loop {
        if let Ok(c) = cur.canonicalize() {
            return rest.into_iter().rev().fold(c, |acc, part| acc.join(part));
        }
        match (cur.file_name().map(|n| n.to_os_string()), cur.parent()) {
            (Some(n), Some(parent)) => {
                rest.push(n);
                cur = if parent.as_os_str().is_empty() {
                    PathBuf::from(".")
                } else {
                    parent.to_path_buf()
                };
            }
            _ => return p.to_path_buf(),
        }
    }
}

/// Refuses an output directory that would overwrite an input or a shard.
fn check_out(inputs: &[PathBuf], shards: &[PathBuf], out: &Path) -> Result<(), Error> {
    let o = resolved(out);
    let refuse = |why: String| {
        Err(MergeError::BadOut {
            out: out.to_path_buf(),
            why,
        }
        .into())
    };
    if let Some(s) = shards.iter().find(|s| o.starts_with(resolved(s))) {
        return refuse(format!(
            "would write into the shard {} (its shard.json would no longer match its rows)",
            s.display()
        ));
    }
    if let Some(d) = inputs.iter().find(|d| resolved(d) == o) {
        return refuse(format!("is the input directory {}", d.display()));
    }
    if is_shard(out) {
        return refuse("is a shard directory".into());
    }
    if out.is_dir() && expand_inputs(&[out.to_path_buf()]).is_ok() {
        return refuse("holds shard-* directories".into());
    }
    Ok(())
}

fn read(p: &Path) -> Result<String, Error> {
    std::fs::read_to_string(p).map_err(|e| Error::io(p, e))
}

/// Merges shard directories into `out`. A failed merge leaves no `out` behind it created.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<MergeSummary, Error> {
    let created = !out.exists();
    let result = merge_into(inputs, out);
    if result.is_err() && created {
        // only what this merge put there: the lock file, then the (then empty) directory
        let _ = std::fs::remove_file(out.join(crate::run::lock::LOCK_FILE));
        let _ = std::fs::remove_dir(out);
    }
    result
}

fn merge_into(inputs: &[PathBuf], out: &Path) -> Result<MergeSummary, Error> {
    let dirs = expand_inputs(inputs)?;
    if dirs.is_empty() {
        return Err(MergeError::NoInputs.into());
    }
    check_out(inputs, &dirs, out)?;
    // no run may write into a shard, nor a second merge into `out`, while this one reads
    let mut unique: Vec<PathBuf> = dirs.iter().map(|d| resolved(d)).collect();
    unique.sort();
    unique.dedup();
    let _locks = unique
        .iter()
        .map(|d| DirLock::acquire(d))
        .collect::<Result<Vec<_>, _>>()?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let _out_lock = DirLock::acquire(out)?;
    let study_json = read(&dirs[0].join(files::STUDY_JSON))?;
    let meta: serde_json::Value = serde_json::from_str(&study_json).map_err(|e| {
        Error::from(MergeError::BadStudyJson {
            path: dirs[0].join(files::STUDY_JSON),
            message: e.to_string(),
        })
    })?;
    let total = meta["points"]
        .as_u64()
        .ok_or_else(|| Error::from(MergeError::NoPointCount))? as usize;
    let name = meta["study"]["name"]
        .as_str()
        .unwrap_or("study")
        .to_string();
    let columns: Vec<String> = meta["columns"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|c| c.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let mut shard_count: Option<(usize, &PathBuf)> = None;
    let mut header: Option<String> = None;
    let mut csv_rows: BTreeMap<usize, (String, usize)> = BTreeMap::new();
    let mut json_rows: BTreeMap<usize, String> = BTreeMap::new();
    for (di, d) in dirs.iter().enumerate() {
        if read(&d.join(files::STUDY_JSON))? != study_json {
            return Err(MergeError::DifferentStudy {
                dir: d.clone(),
                first: dirs[0].clone(),
            }
            .into());
        }
        let shard: crate::Shard =
            serde_json::from_str::<serde_json::Value>(&read(&d.join(files::SHARD_JSON))?)
                .ok()
                .and_then(|v| {
                    let (i, n) = (v["index"].as_u64()?, v["count"].as_u64()?);
                    crate::Shard::parse(&format!("{i}/{n}")).ok()
                })
                .ok_or_else(|| Error::from(MergeError::BadShardJson(d.clone())))?;
        match shard_count {
            None => shard_count = Some((shard.count, d)),
            Some((n, first)) if n != shard.count => {
                return Err(MergeError::ShardCounts {
                    dir: d.clone(),
                    index: shard.index + 1,
                    count: shard.count,
                    first: first.clone(),
                    first_count: n,
                }
                .into())
            }
            _ => {}
        }
        let csv = read(&d.join(files::RESULTS_CSV))?;
        let mut lines = csv.split_inclusive('\n');
        let h = lines.next().unwrap_or("").to_string();
        match &header {
            None => header = Some(h),
            Some(h0) if *h0 != h => return Err(MergeError::HeaderDiffers(d.clone()).into()),
            _ => {}
        }
        for l in lines {
            if !l.ends_with('\n') {
                return Err(MergeError::PartialRow(d.clone()).into());
            }
            let p = point_of_csv(l).ok_or_else(|| {
                Error::from(MergeError::NoPointIndex {
                    dir: d.clone(),
                    row: l.to_string(),
                })
            })?;
            if !shard.contains(p) {
                return Err(MergeError::NotInShard {
                    dir: d.clone(),
                    point: p,
                    index: shard.index + 1,
                    count: shard.count,
                }
                .into());
            }
            if let Some((_, other)) = csv_rows.insert(p, (l.to_string(), di)) {
                return Err(MergeError::Twice {
                    point: p,
                    first: dirs[other].clone(),
                    second: d.clone(),
                }
                .into());
            }
        }
        for l in read(&d.join(files::RESULTS_JSONL))?.split_inclusive('\n') {
            let p = serde_json::from_str::<serde_json::Value>(l)
                .ok()
                .and_then(|v| v["point"].as_u64())
                .ok_or_else(|| Error::from(MergeError::BadJsonl(d.clone())))?
                as usize;
            if json_rows.insert(p, l.to_string()).is_some() {
                return Err(MergeError::TwiceInJsonl(p).into());
            }
        }
    }
    let missing: Vec<usize> = (0..total).filter(|p| !csv_rows.contains_key(p)).collect();
    if !missing.is_empty() {
        let list: Vec<String> = missing.iter().take(10).map(|p| p.to_string()).collect();
        return Err(MergeError::Missing {
            missing: missing.len(),
            total,
            list: format!(
                "{}{}",
                list.join(", "),
                if missing.len() > 10 { ", …" } else { "" }
            ),
        }
        .into());
    }
    if let Some(p) = csv_rows.keys().find(|&&p| p >= total) {
        return Err(MergeError::Beyond { point: *p, total }.into());
    }
    if json_rows.len() != total || json_rows.keys().ne(csv_rows.keys()) {
        return Err(MergeError::FilesDiffer.into());
    }
    // each row as --resume checks it: results.csv and results.jsonl say the same
    let names: Vec<String> = header
        .as_deref()
        .and_then(|h| {
            csv::ReaderBuilder::new()
                .has_headers(false)
                .from_reader(h.as_bytes())
                .records()
                .next()
                .and_then(|r| r.ok())
        })
        .map(|r| r.iter().map(String::from).collect())
        .unwrap_or_default();
    let expected: Vec<String> = std::iter::once("point".to_string())
        .chain(columns.iter().cloned())
        .chain(
            meta["metrics"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|m| m.as_str().map(String::from)),
        )
        .chain(std::iter::once("error".to_string()))
        .collect();
    if names != expected {
        return Err(MergeError::HeaderNotColumns(expected.join(",")).into());
    }
    for (p, (line, di)) in &csv_rows {
        crate::run::row_check::csv_json_agree(&names, &columns, line, &json_rows[p]).map_err(
            |why| {
                Error::from(MergeError::RowsDisagree {
                    dir: dirs[*di].clone(),
                    point: *p,
                    why,
                })
            },
        )?;
    }
    let _ = std::fs::remove_dir_all(out.join(files::PLOTS_DIR));
    // a `[verify]` step runs after the merge (`run --resume` on the merged directory)
    crate::run::verify::clear_outputs(out, false);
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
    write_reports(
        out,
        &name,
        crate::output::export::curves::CurveLaws::StudyJson(&study_json),
        &table,
    )?;
    Ok(MergeSummary {
        inputs: dirs,
        points: total,
        failed: table.failed_rows(),
    })
}
