//! The bodies of the fuzz targets, shared by `fuzz/fuzz_targets/*.rs` (cargo-fuzz, libFuzzer,
//! long local runs) and `tests/fuzz_inputs.rs` (proptest, a short bounded pass in the default
//! test suite). Each takes arbitrary bytes and must neither panic nor hang; where the input is
//! accepted it checks a property of the result.
#![allow(dead_code)]

use rmct_core::design::{parse_override, Design};
use std::path::Path;

/// The prototype design: the seed of the design and `--set` targets.
pub const PROTO: &str = include_str!("../geometry/chocron2014.toml");

/// Design parser + validation: a design that validates survives a round trip through its own
/// serialisation unchanged; a rejected one has an error message.
pub fn design(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Design::from_toml_str(text) {
        Ok(d) => {
            let again = toml::to_string(&d).expect("a valid design serialises");
            let d2 = Design::from_toml_str(&again)
                .unwrap_or_else(|e| panic!("re-reading a valid design fails: {e}\n{again}"));
            assert_eq!(d, d2, "round trip changes the design");
        }
        Err(e) => {
            assert!(!e.to_string().is_empty());
            if let Some(l) = e.line() {
                assert!(
                    l >= 1 && l <= text.lines().count().max(1) + 1,
                    "line {l}: {e}"
                );
            }
        }
    }
}

/// `--set` parsing: each input line is one `KEY=VALUE` applied to the prototype. An accepted
/// set of overrides gives a design that validates; a refused one cites no line of the file when
/// the override is at fault.
pub fn set_overrides(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut overrides = Vec::new();
    for line in text.lines().take(16) {
        match parse_override(line) {
            Ok(o) => overrides.push(o),
            Err(e) => {
                assert!(e.is_override(), "{e}");
                return;
            }
        }
    }
    match Design::from_toml_str_with(PROTO, &overrides) {
        Ok(d) => d.validate().expect("an accepted design validates"),
        Err(e) => {
            if e.is_override() {
                assert_eq!(e.line(), None, "{e}");
            }
        }
    }
}

/// The largest sweep the study target expands: bigger requests are a size limit of the runner
/// (docs/study-file.md, "Size limits"), not a parser property.
const MAX_POINTS: f64 = 1e4;

/// A rough upper bound on the number of points a study text asks for (`steps`, `samples`,
/// list lengths), so that the target skips what would only measure the allocator.
fn requested_points(t: &toml::Table) -> f64 {
    fn walk(v: &toml::Value) -> f64 {
        match v {
            toml::Value::Table(t) => t
                .iter()
                .map(|(k, v)| match (k.as_str(), v) {
                    (_, toml::Value::Integer(i)) if k.contains("steps") || k == "samples" => {
                        (*i as f64).abs().max(1.0)
                    }
                    _ => walk(v),
                })
                .product(),
            toml::Value::Array(a) => {
                (a.len() as f64).max(1.0) * a.iter().map(walk).product::<f64>()
            }
            _ => 1.0,
        }
    }
    walk(&toml::Value::Table(t.clone()))
}

/// The repository root (this file is in `fuzz/`, compiled from `fuzz/` or from the root).
fn repo_root() -> std::path::PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    if here.join("geometry").is_dir() {
        here.to_path_buf()
    } else {
        here.parent().expect("fuzz/ has a parent").to_path_buf()
    }
}

/// Study parser + sweep expansion: an accepted study has one row of values per point, one value
/// per column, and its point inputs build; a refused one has an error message.
pub fn study(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(t) = text.parse::<toml::Table>() {
        if requested_points(&t) > MAX_POINTS {
            return;
        }
    }
    // The study "lives" in studies/ so that `base_design` resolves against geometry/.
    let path = repo_root().join("studies/fuzz.toml");
    match rmct_study::Study::from_source(&path, text.to_string()) {
        Ok(s) => {
            for p in s.points() {
                assert_eq!(p.values.len(), s.columns.len(), "point {:?}", p);
                let _ = s.point_inputs(&p);
            }
            let _ = s.describe();
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// The line an error of a data file names, if any, lies in the file (or just past its end).
fn check_line(text: &str, e: &rmct_study::Error) {
    let line = match e {
        rmct_study::Error::TableFile { line, .. } | rmct_study::Error::DataFile { line, .. } => {
            *line
        }
        _ => None,
    };
    if let Some(l) = line {
        assert!(
            l >= 1 && l <= text.lines().count().max(1) + 1,
            "line {l} of a {}-line file: {e}",
            text.lines().count()
        );
    }
}

/// Torque-table CSV reader (the `table` coupling, `studies compare`): a table read has one line
/// per pose, in increasing order; a table accepted as an N = 4 law reproduces the propeller
/// torque of every row (the law interpolates through its nodes) and gives finite torques and
/// energy between the nodes; a refused one names a line of the file.
pub fn table_csv(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.csv");
    let table = match rmct_study::model::table_file::parse_table(text, path) {
        Ok(t) => t,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            check_line(text, &e);
            return;
        }
    };
    assert_eq!(table.poses.len(), table.lines.len());
    assert!(
        table.lines.windows(2).all(|w| w[0] < w[1]),
        "{:?}",
        table.lines
    );
    let law = match table.law(4) {
        Ok(l) => l,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            check_line(text, &e);
            return;
        }
    };
    use rmct_core::{AngleState, CouplingLaw};
    let scale = table
        .poses
        .iter()
        .map(|p| p.propeller_nm.abs())
        .fold(1e-9, f64::max);
    for p in &table.poses {
        let s = AngleState {
            theta_m_rad: p.theta_h_rad + p.twist_rad,
            theta_h_rad: p.theta_h_rad,
            alpha_rad: p.alpha_rad,
        };
        let t = law.torques(&s);
        assert!(
            (t.propeller_nm - p.propeller_nm).abs() <= 1e-6 * scale,
            "node {p:?}: law gives {}",
            t.propeller_nm
        );
    }
    let max_alpha = law.max_alpha_rad().unwrap_or(0.0);
    for k in 0..16 {
        let f = k as f64 / 16.0;
        let s = AngleState {
            theta_m_rad: 7.0 * f - 1.0 + 0.3 * f,
            theta_h_rad: 7.0 * f - 1.0,
            alpha_rad: max_alpha * (2.0 * f - 1.0),
        };
        let t = law.torques(&s);
        assert!(
            t.motor_nm.is_finite() && t.propeller_nm.is_finite() && t.fork_nm.is_finite(),
            "{s:?}: {t:?}"
        );
        assert!(law.energy_j(&s).is_finite(), "{s:?}");
    }
}

/// K_T/K_Q table reader (`[propeller.hydro] table`): an accepted table gives back its rows at
/// their J and finite coefficients anywhere; a refused one names a line of the file.
pub fn kt_kq_csv(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match rmct_study::model::hydro::parse_table(text, Path::new("fuzz.csv")) {
        Ok(t) => {
            let j_max = t.j_max();
            assert!(j_max.is_finite() && j_max >= 0.0, "{j_max}");
            for k in 0..=32 {
                let j = j_max * (k as f64 / 16.0 - 0.5);
                let (kt, kq) = t.coefficients(j);
                assert!(kt.is_finite() && kq.is_finite(), "J {j}: ({kt}, {kq})");
            }
        }
        Err(e) => {
            assert!(!e.to_string().is_empty());
            check_line(text, &e);
        }
    }
}
