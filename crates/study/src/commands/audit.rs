//! `studies audit FILE`: the fast reluctance network against its mesh level on a seeded Latin
//! hypercube of designs (`studies/fidelity_audit.toml`), per design and as error percentiles.
//!
//! The file names a base design (linear steel) and `[audit]`: `samples`, `seed`, `mesh`, and
//! `[audit.ranges]`, each a `{ min, max }` range or a list, by the keys of [`AUDIT_KEYS`]. The
//! limb span and the magnet thickness are drawn as fractions (of the pole-face span, of the
//! pitch chord at the pole-face radius) so that every N gets limbs and magnets that fit; the
//! core radius keeps the base design's fraction of the sphere radius.
//!
//! Per design, on both levels with the same poses (so that they differ by the model only; the
//! estimators of [`crate::model::fidelity`]):
//! - `stiffness_a0_nm_per_rad`, `stiffness_a30_nm_per_rad`: central difference at twist 0,
//!   θh = 0, α = 0 and 30° (step P/18, the secant 0–5° at N = 4);
//! - `slip_torque_nm`, `pullout_twist_deg`: the pose-budget static metrics at the design's α;
//! - `theta_h_ripple_a30_nm`: max − min over θh ∈ {0, P/4, P/2, 3P/4} of T_h at twist P/9
//!   (10° at N = 4, the shared FEM table's θh points), α = 30°;
//! - `fork_torque_a30_nm`: the fork torque at twist 0, θh = 0, α = 30°;
//! - `one_sign_a0`: 1 when T_h > 0 at the 8 twists (i + ½)·P/16 of the half period at α = 0;
//! - `reversal_a0_pct`: the largest reversal at those 8 twists, 100·max(0, −min T_h)/max |T_h|
//!   ([`reversal_pct`]): how far the torque turns anti-restoring, which `one_sign_a0` only
//!   flags.
//!
//! Finished designs are appended to `audit.jsonl` as they complete (`--resume` evaluates only the
//! missing ones); at the end `audit.jsonl` is rewritten in point order and `audit.csv` and
//! `audit.md` (percentiles of the errors) are written: the same bytes at any `--jobs`.

use crate::error::Error;
use crate::model::fidelity::{budget_static_metrics, stiffness_at, MeshLaw, MeshLevel};
use crate::model::models::NetworkLaw;
use crate::number::as_f64;
use crate::output::export::fmt_f64;
use crate::spec::study_file::{error_at, find_base_design};
use crate::spec::sweep::Sweep;
use rayon::prelude::*;
use rmct_core::{AngleState, CouplingLaw, Design, Named};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

mod report;

pub use report::audit_markdown;

/// The keys of `[audit.ranges]`.
pub const AUDIT_KEYS: [&str; 9] = [
    "pole_count",
    "sphere_radius_mm",
    "air_gap_mm",
    "limb_span_of_pole_face",
    "limb_height_mm",
    "magnet_thickness_of_chord",
    "magnet_radial_length_mm",
    "magnet_height_mm",
    "alpha_deg",
];

/// The quantities compared, in column order.
pub const QUANTITIES: [&str; 8] = [
    "stiffness_a0_nm_per_rad",
    "stiffness_a30_nm_per_rad",
    "slip_torque_nm",
    "pullout_twist_deg",
    "theta_h_ripple_a30_nm",
    "fork_torque_a30_nm",
    "one_sign_a0",
    "reversal_a0_pct",
];

/// The design columns of `audit.csv`.
pub const DESIGN_COLUMNS: [&str; 9] = [
    "pole_count",
    "sphere_radius_mm",
    "air_gap_mm",
    "limb_span_deg",
    "limb_height_mm",
    "magnet_thickness_mm",
    "magnet_radial_length_mm",
    "magnet_height_mm",
    "alpha_deg",
];

/// An audit file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AuditFile {
    /// Names the default output directory `out/<name>/`.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The design the ranges apply to (linear steel).
    pub base_design: String,
    /// The sample.
    pub audit: AuditSection,
}

/// `[audit]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AuditSection {
    /// Designs drawn.
    pub samples: usize,
    /// Seed of the Latin hypercube.
    pub seed: u64,
    /// Mesh resolution (default medium).
    #[serde(default)]
    pub mesh: MeshLevel,
    /// Ranges by [`AUDIT_KEYS`].
    pub ranges: toml::Table,
}

/// Command-line overrides of the file's `[audit]`.
#[derive(Debug, Clone, Default)]
pub struct AuditOptions {
    /// `--samples`.
    pub samples: Option<usize>,
    /// `--seed` (a held-out sample: another seed).
    pub seed: Option<u64>,
    /// `--mesh`.
    pub mesh: Option<MeshLevel>,
    /// Worker threads.
    pub jobs: usize,
    /// Keep the designs of `audit.jsonl`.
    pub resume: bool,
}

/// A resolved audit.
#[derive(Debug, Clone)]
pub struct Audit {
    /// Name.
    pub name: String,
    /// The base design's text and path.
    pub base_source: String,
    /// Its path.
    pub base_path: PathBuf,
    /// The Latin hypercube.
    pub sweep: Sweep,
    /// Mesh resolution.
    pub mesh: MeshLevel,
    /// Seed.
    pub seed: u64,
}

/// One design of the audit: its values, and per quantity (network, mesh).
#[derive(Debug, Clone, PartialEq)]
pub struct AuditRow {
    /// Index in the sample.
    pub point: usize,
    /// [`DESIGN_COLUMNS`] values.
    pub design: Vec<f64>,
    /// Per [`QUANTITIES`]: (network, mesh).
    pub values: Vec<(f64, f64)>,
    /// Why the design failed.
    pub error: Option<String>,
}

impl Audit {
    /// Reads an audit file with overrides.
    pub fn load(path: &Path, o: &AuditOptions) -> Result<Self, Error> {
        let source = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let file: AuditFile = toml::from_str(&source).map_err(|e| Error::StudyFile {
            path: path.to_path_buf(),
            line: e
                .span()
                .map(|s| rmct_core::design::line_of_offset(&source, s.start)),
            key: None,
            message: e.message().trim().to_string(),
        })?;
        let err = |k: &str, m: String| error_at(path, &source, k, m);
        let base_path = find_base_design(path, &file.base_design).ok_or_else(|| {
            err(
                "base_design",
                format!("design file `{}` not found", file.base_design),
            )
        })?;
        let base_source =
            std::fs::read_to_string(&base_path).map_err(|e| Error::io(&base_path, e))?;
        let base = Design::from_toml_str_with(&base_source, &[]).map_err(|e| Error::Design {
            path: base_path.clone(),
            error: e,
        })?;
        if base.magnetics.is_none() {
            return Err(err("base_design", "has no [magnetics] section".into()));
        }
        if let Some(k) = file
            .audit
            .ranges
            .keys()
            .find(|k| !AUDIT_KEYS.contains(&k.as_str()))
        {
            return Err(err(
                &format!("audit.ranges.{k}"),
                format!("unknown key (expected one of {})", AUDIT_KEYS.join(", ")),
            ));
        }
        if let Some(k) = AUDIT_KEYS
            .iter()
            .find(|k| !file.audit.ranges.contains_key(**k))
        {
            return Err(err("audit.ranges", format!("`{k}` is missing")));
        }
        let samples = o.samples.unwrap_or(file.audit.samples);
        if !(1..=100_000).contains(&samples) {
            return Err(err(
                "audit.samples",
                format!("must be in 1..=100000, got {samples}"),
            ));
        }
        let seed = o.seed.unwrap_or(file.audit.seed);
        let mut t = toml::Table::new();
        t.insert("mode".into(), "latin-hypercube".into());
        t.insert("seed".into(), toml::Value::Integer(seed as i64));
        t.insert("samples".into(), toml::Value::Integer(samples as i64));
        // the sweep's parameters are dotted keys: `audit.<key>`, named back as
        // `audit.ranges.<key>` in its errors
        for k in AUDIT_KEYS {
            t.insert(format!("audit.{k}"), file.audit.ranges[k].clone());
        }
        let sweep = Sweep::parse(&t, &source, path).map_err(|e| match e {
            Error::StudyFile {
                key: Some(k),
                message,
                ..
            } if k.starts_with("sweep.audit.") => err(
                &format!("audit.ranges.{}", &k["sweep.audit.".len()..]),
                message,
            ),
            e => e,
        })?;
        Ok(Self {
            name: file.name,
            base_source,
            base_path,
            sweep,
            mesh: o.mesh.unwrap_or(file.audit.mesh),
            seed,
        })
    }

    /// Number of designs.
    pub fn len(&self) -> usize {
        self.sweep.count().unwrap_or(0) as usize
    }

    /// No design.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The settings line of `audit.jsonl` (a resume of another audit is refused).
    fn settings(&self) -> String {
        use sha2::{Digest, Sha256};
        let sha: String = Sha256::new()
            .chain_update(self.base_source.as_bytes())
            .chain_update(format!("{:?}", self.sweep).as_bytes())
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        serde_json::json!({
            "audit": self.name,
            "samples": self.len(),
            "seed": self.seed,
            "mesh": self.mesh.name(),
            "inputs_sha256": sha,
            "quantities": QUANTITIES,
        })
        .to_string()
            + "\n"
    }
}

/// The design overrides and [`DESIGN_COLUMNS`] values of sample point `i`.
fn design_of(a: &Audit, i: usize) -> Result<(Design, Vec<f64>), Error> {
    // by the sweep's own parameter order (its keys `audit.<key>`)
    let v: BTreeMap<&str, f64> = a
        .sweep
        .params
        .iter()
        .zip(a.sweep.point(i))
        .map(|(p, x)| {
            let k = p.key.strip_prefix("audit.").unwrap_or(&p.key);
            let k = AUDIT_KEYS.iter().find(|a| **a == k).copied().unwrap_or("");
            (k, as_f64(&x).unwrap_or(f64::NAN))
        })
        .collect();
    let base = Design::from_toml_str_with(&a.base_source, &[]).map_err(Error::InvalidDesign)?;
    let m = base.magnetics.as_ref().expect("checked at load");
    let n = v["pole_count"].round();
    let rs = v["sphere_radius_mm"];
    let gap = v["air_gap_mm"];
    let ri = rs + gap;
    let pitch = 2.0 * std::f64::consts::PI / n;
    let thickness = v["magnet_thickness_of_chord"] * 2.0 * ri * (0.5 * pitch).sin();
    let face_deg = (pitch - 2.0 * (thickness / (2.0 * ri)).min(1.0).asin()).to_degrees();
    let limb = v["limb_span_of_pole_face"] * face_deg;
    let core = rs * m.core_radius_mm.value / m.sphere_radius_mm.value;
    let values = vec![
        n,
        rs,
        gap,
        limb,
        v["limb_height_mm"],
        thickness,
        v["magnet_radial_length_mm"],
        v["magnet_height_mm"],
        v["alpha_deg"],
    ];
    let f = toml::Value::Float;
    let overrides = vec![
        (
            "magnetics.pole_count".into(),
            toml::Value::Integer(n as i64),
        ),
        ("magnetics.sphere_radius_mm".into(), f(rs)),
        ("magnetics.core_radius_mm".into(), f(core)),
        ("magnetics.air_gap_mm".into(), f(gap)),
        ("magnetics.limb_span_deg".into(), f(limb)),
        ("magnetics.limb_height_mm".into(), f(v["limb_height_mm"])),
        ("magnetics.magnet_thickness_mm".into(), f(thickness)),
        (
            "magnetics.magnet_radial_length_mm".into(),
            f(v["magnet_radial_length_mm"]),
        ),
        (
            "magnetics.magnet_height_mm".into(),
            f(v["magnet_height_mm"]),
        ),
    ];
    let design =
        Design::from_toml_str_with(&a.base_source, &overrides).map_err(Error::InvalidDesign)?;
    Ok((design, values))
}

/// The audit quantities of one law (module doc).
fn quantities(law: &dyn CouplingLaw, alpha_rad: f64) -> Vec<f64> {
    let p = law.twist_period_rad();
    let a30 = 30f64.to_radians();
    let s = budget_static_metrics(law, alpha_rad);
    let ripple: Vec<f64> = (0..4)
        .into_par_iter()
        .map(|k| {
            law.propeller_torque_nm(&AngleState::from_twist(p / 9.0, 0.25 * p * k as f64, a30))
        })
        .collect();
    let signs: Vec<f64> = (0..8)
        .into_par_iter()
        .map(|i| {
            law.propeller_torque_nm(&AngleState::from_twist(
                (i as f64 + 0.5) * p / 16.0,
                0.0,
                0.0,
            ))
        })
        .collect();
    let hi = ripple.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = ripple.iter().copied().fold(f64::INFINITY, f64::min);
    vec![
        stiffness_at(law, 0.0, 0.0),
        stiffness_at(law, 0.0, a30),
        s.slip_torque_nm,
        s.pullout_twist_deg,
        hi - lo,
        law.torques(&AngleState::from_twist(0.0, 0.0, a30)).fork_nm,
        signs.iter().all(|&t| t > 0.0) as u8 as f64,
        reversal_pct(&signs),
    ]
}

/// The largest reversal of the torque samples `t`, in % of their largest magnitude:
/// 100·max(0, −min t)/max |t| (0 when every sample is zero).
pub fn reversal_pct(t: &[f64]) -> f64 {
    let big = t.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let low = t.iter().fold(0.0f64, |m, v| m.min(*v));
    if low < 0.0 {
        -100.0 * low / big
    } else {
        0.0
    }
}

/// Design `i` at both levels.
fn audit_row(a: &Audit, i: usize) -> AuditRow {
    let mut design = vec![f64::NAN; DESIGN_COLUMNS.len()];
    let run = |design: &mut Vec<f64>| -> Result<Vec<(f64, f64)>, Error> {
        let (d, values) = design_of(a, i)?;
        *design = values;
        let alpha = design[8].to_radians();
        let net = NetworkLaw::new(&d)?;
        let mesh = MeshLaw::new(&d, a.mesh)?;
        let qn = quantities(&net, alpha);
        if let Some(e) = net.error() {
            return Err(Error::Magnet(e));
        }
        let qm = quantities(&mesh, alpha);
        if let Some(e) = mesh.error() {
            return Err(Error::Magnet(e));
        }
        Ok(qn.into_iter().zip(qm).collect())
    };
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(&mut design)));
    let (values, error) = match outcome {
        Ok(Ok(v)) => (v, None),
        Ok(Err(e)) => (Vec::new(), Some(one_line(&e.report()))),
        Err(_) => (Vec::new(), Some("model panicked".into())),
    };
    AuditRow {
        point: i,
        design,
        values,
        error,
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `x` as a JSON string of its shortest round-trip text (a JSON number read back by serde_json
/// can differ in the last bit, and a resumed audit must give the same bytes); null when not
/// finite.
fn num(x: f64) -> serde_json::Value {
    if x.is_finite() {
        serde_json::Value::String(x.to_string())
    } else {
        serde_json::Value::Null
    }
}

fn row_line(r: &AuditRow) -> String {
    serde_json::json!({
        "point": r.point,
        "design": r.design.iter().map(|&x| num(x)).collect::<Vec<_>>(),
        "values": r.values.iter().map(|&(n, m)| serde_json::json!([num(n), num(m)])).collect::<Vec<_>>(),
        "error": r.error,
    })
    .to_string()
        + "\n"
}

fn parse_row(l: &str) -> Option<AuditRow> {
    let v: serde_json::Value = serde_json::from_str(l).ok()?;
    // numbers are stored as their shortest round-trip text (`num`): parsed back bit for bit
    let f = |x: &serde_json::Value| {
        x.as_str()
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    Some(AuditRow {
        point: v["point"].as_u64()? as usize,
        design: v["design"].as_array()?.iter().map(f).collect(),
        values: v["values"]
            .as_array()?
            .iter()
            .map(|p| (f(&p[0]), f(&p[1])))
            .collect(),
        error: v["error"].as_str().map(String::from),
    })
}

/// File names of an audit's output directory.
pub const AUDIT_JSONL: &str = "audit.jsonl";
/// Per design.
pub const AUDIT_CSV: &str = "audit.csv";
/// The percentiles.
pub const AUDIT_MD: &str = "audit.md";

/// What an audit did.
#[derive(Debug, Clone, PartialEq)]
pub struct AuditSummary {
    /// Designs of the sample.
    pub designs: usize,
    /// Designs evaluated by this run.
    pub evaluated: usize,
    /// Designs that failed (invalid or a solve error).
    pub failed: usize,
    /// Stopped before the end.
    pub interrupted: bool,
}

/// Runs an audit into `out` (module doc).
pub fn run_audit(
    a: &Audit,
    out: &Path,
    o: &AuditOptions,
    stop: &AtomicBool,
) -> Result<AuditSummary, Error> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let _lock = crate::run::lock::DirLock::acquire(out)?;
    let jsonl = out.join(AUDIT_JSONL);
    let settings = a.settings();
    let mut done: BTreeMap<usize, AuditRow> = BTreeMap::new();
    if o.resume {
        if let Ok(text) = std::fs::read_to_string(&jsonl) {
            let mut lines = text.split_inclusive('\n');
            if lines.next().is_some_and(|l| l != settings) {
                return Err(Error::Output {
                    path: jsonl.clone(),
                    message: "--resume: this directory holds another audit (file, seed, samples or mesh differ); use a fresh --out".into(),
                });
            }
            for l in lines.filter(|l| l.ends_with('\n')) {
                if let Some(r) = parse_row(l).filter(|r| r.point < a.len()) {
                    done.insert(r.point, r);
                }
            }
        }
    }
    for f in [AUDIT_CSV, AUDIT_MD] {
        let _ = std::fs::remove_file(out.join(f));
    }
    let kept = done.len();
    write(
        &jsonl,
        &(settings.clone() + &done.values().map(row_line).collect::<String>()),
    )?;
    let mut file = std::fs::OpenOptions::new()
        .append(true)
        .open(&jsonl)
        .map_err(|e| Error::io(&jsonl, e))?;
    let todo: Vec<usize> = (0..a.len()).filter(|i| !done.contains_key(i)).collect();
    let jobs = o.jobs.max(1);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
    let (tx, rx) = mpsc::channel::<AuditRow>();
    let next = AtomicUsize::new(0);
    let mut io_error = None;
    std::thread::scope(|scope| {
        let (todo, next) = (&todo, &next);
        scope.spawn(move || {
            pool.scope(|s| {
                for _ in 0..jobs {
                    let tx = tx.clone();
                    s.spawn(move |_| loop {
                        if stop.load(Ordering::SeqCst) {
                            break;
                        }
                        let Some(&i) = todo.get(next.fetch_add(1, Ordering::SeqCst)) else {
                            break;
                        };
                        if tx.send(audit_row(a, i)).is_err() {
                            break;
                        }
                    });
                }
            });
            drop(tx);
        });
        for r in rx {
            if io_error.is_none() {
                if let Err(e) = file
                    .write_all(row_line(&r).as_bytes())
                    .and_then(|_| file.flush())
                {
                    io_error = Some(Error::io(&jsonl, e));
                    stop.store(true, Ordering::SeqCst);
                }
            }
            done.insert(r.point, r);
        }
    });
    if let Some(e) = io_error {
        return Err(e);
    }
    let rows: Vec<AuditRow> = done.into_values().collect();
    let summary = AuditSummary {
        designs: a.len(),
        evaluated: rows.len() - kept,
        failed: rows.iter().filter(|r| r.error.is_some()).count(),
        interrupted: rows.len() < a.len(),
    };
    if summary.interrupted {
        return Ok(summary);
    }
    write(
        &jsonl,
        &(settings + &rows.iter().map(row_line).collect::<String>()),
    )?;
    write(&out.join(AUDIT_CSV), &audit_csv(&rows))?;
    write(&out.join(AUDIT_MD), &audit_markdown(a, &rows))?;
    Ok(summary)
}

fn audit_csv(rows: &[AuditRow]) -> String {
    let mut head = vec!["point".to_string()];
    head.extend(DESIGN_COLUMNS.map(String::from));
    for q in QUANTITIES {
        head.push(format!("{q}__network"));
        head.push(format!("{q}__mesh"));
    }
    head.push("error".into());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&head).expect("in memory");
    let f = |x: f64| {
        if x.is_finite() {
            fmt_f64(x)
        } else {
            String::new()
        }
    };
    for r in rows {
        let mut cells = vec![r.point.to_string()];
        cells.extend(r.design.iter().map(|&x| f(x)));
        if r.values.len() == QUANTITIES.len() {
            for &(n, m) in &r.values {
                cells.push(f(n));
                cells.push(f(m));
            }
        } else {
            cells.extend(std::iter::repeat_n(String::new(), 2 * QUANTITIES.len()));
        }
        cells.push(r.error.clone().unwrap_or_default());
        w.write_record(&cells).expect("in memory");
    }
    String::from_utf8(w.into_inner().expect("in memory")).expect("utf-8")
}

fn write(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::reversal_pct;

    #[test]
    fn reversal_is_the_deepest_negative_sample_over_the_largest_magnitude() {
        // sin x + 0.8·sin 2x = sin x·(1 + 1.6·cos x) turns negative past cos x = −0.625
        // (128.7°): at the half period's samples (i + ½)·180°/8 only the last two, 146.25° and
        // 168.75°, are negative
        let t: Vec<f64> = (0..8)
            .map(|i| {
                let x = (i as f64 + 0.5) * std::f64::consts::PI / 8.0;
                x.sin() + 0.8 * (2.0 * x).sin()
            })
            .collect();
        assert!(t[5] > 0.0 && t[6] < 0.0 && t[7] < 0.0);
        // the deepest sample is at 146.25°, sin·(1 + 1.6·cos) = 0.5556·(1 − 1.3304) = −0.1836,
        // the largest at 56.25°, 0.8315·(1 + 0.8889) = 1.5706: 11.69 %
        let r = reversal_pct(&t);
        assert!((r - 11.69).abs() < 0.01, "{r}");
        // a torque of one sign, and no torque at all, reverse by nothing (and never by −0)
        let one: Vec<f64> = (0..8)
            .map(|i| ((i as f64 + 0.5) / 8.0 * std::f64::consts::PI).sin())
            .collect();
        assert_eq!(reversal_pct(&one).to_bits(), 0f64.to_bits());
        assert_eq!(reversal_pct(&[0.0; 8]).to_bits(), 0f64.to_bits());
    }
}
