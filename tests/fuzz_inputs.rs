//! The fuzz targets of `fuzz/` (design parser + validation, `--set` parsing, study parser +
//! sweep expansion, the torque-table and K_T/K_Q CSV readers) as a short, bounded proptest pass
//! in the default test suite: each case mutates a real input file (a value replaced by an odd
//! number or a random string, a line deleted, duplicated or cut) and must neither panic nor
//! hang. `RMCT_FUZZ_CASES` sets the number
//! of cases per target (default 256); long coverage-guided runs use `cargo fuzz` (fuzz/README.md).

#[path = "../fuzz/harness.rs"]
mod harness;

use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("RMCT_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(256)
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Values a user (or a typo) might write: odd numbers, non-numbers, other types.
fn odd_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e-320".to_string()),
        Just("0".to_string()),
        Just("-0.0".to_string()),
        Just("9223372036854775807".to_string()),
        Just("\"\"".to_string()),
        Just("true".to_string()),
        Just("[]".to_string()),
        Just("{}".to_string()),
        Just("{ value = 1 }".to_string()),
        any::<f64>().prop_map(|x| format!("{x:e}")),
        any::<i64>().prop_map(|x| x.to_string()),
        "[ -~]{0,12}",
    ]
}

/// One mutation of `text`: a value replaced, a line deleted, duplicated or cut, or bytes inserted.
fn mutated(text: &'static str) -> impl Strategy<Value = String> {
    let n = text.lines().count();
    (0..n, 0usize..5, odd_value(), 0usize..200).prop_map(move |(i, op, v, cut)| {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        match op {
            0 => {
                if let Some((lhs, _)) = lines[i].split_once('=') {
                    lines[i] = format!("{lhs}= {v}");
                }
            }
            1 => {
                if let Some(p) = lines[i].find("value = ") {
                    let rest = &lines[i][p + 8..];
                    let end = rest.find([',', '}']).unwrap_or(rest.len());
                    lines[i] = format!("{}value = {v}{}", &lines[i][..p], &rest[end..]);
                }
            }
            2 => {
                lines.remove(i);
            }
            3 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            _ => {
                let l = &lines[i];
                let mut c = cut.min(l.len());
                while !l.is_char_boundary(c) {
                    c -= 1;
                }
                lines[i] = format!("{}{v}", &l[..c]);
            }
        }
        lines.join("\n")
    })
}

const STUDIES: [&str; 5] = [
    include_str!("../studies/air_gap.toml"),
    include_str!("../studies/cross_validation.toml"),
    include_str!("../studies/fem_fit_demo.toml"),
    include_str!("../studies/magnet_count.toml"),
    include_str!("../studies/reconfiguration.toml"),
];

/// One mutation of one of the repository's study files.
fn any_study() -> impl Strategy<Value = String> {
    proptest::strategy::Union::new(STUDIES.iter().map(|s| mutated(s).boxed()))
}

/// Keys `--set` is likely to be given: every line's key of the prototype, with its table.
fn set_line() -> impl Strategy<Value = String> {
    let mut keys = Vec::new();
    let mut table = String::new();
    for l in harness::PROTO.lines() {
        let l = l.trim();
        if let Some(t) = l.strip_prefix('[') {
            table = t.trim_end_matches(']').to_string();
        } else if let Some((k, _)) = l.split_once('=') {
            if !l.starts_with('#') {
                let k = k.trim();
                keys.push(if table.is_empty() {
                    k.to_string()
                } else {
                    format!("{table}.{k}")
                });
            }
        }
    }
    keys.push("magnetics.steel.model".into());
    keys.push("no.such.key".into());
    (proptest::sample::select(keys), odd_value(), any::<bool>()).prop_map(|(k, v, eq)| {
        if eq {
            format!("{k}={v}")
        } else {
            format!("{k}{v}")
        }
    })
}

/// The torque tables the repository ships (the FEM validation table and its grid).
const TABLES: [&str; 2] = [
    include_str!("data/fem/coupling3d_n4_linear.csv"),
    include_str!("data/fem/coupling3d_n4_linear_grid.csv"),
];

/// The K_T/K_Q seed of the fuzz target.
const KT_KQ: &str = include_str!("../fuzz/seeds/kt_kq_csv/kt_kq.csv");

/// One mutation of a CSV file: a cell replaced by an odd value, a line deleted, duplicated or
/// cut, or bytes appended to a line.
fn mutated_csv(text: &'static str) -> impl Strategy<Value = String> {
    let n = text.lines().count();
    (0..n, 0usize..5, 0usize..12, odd_value(), 0usize..200).prop_map(
        move |(i, op, cell, v, cut)| {
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            match op {
                0 | 1 => {
                    let mut cells: Vec<String> = lines[i].split(',').map(str::to_string).collect();
                    let c = cell % cells.len();
                    cells[c] = v;
                    lines[i] = cells.join(",");
                }
                2 => {
                    lines.remove(i);
                }
                3 => {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                }
                _ => {
                    let l = &lines[i];
                    let mut c = cut.min(l.len());
                    while !l.is_char_boundary(c) {
                        c -= 1;
                    }
                    lines[i] = format!("{}{v}", &l[..c]);
                }
            }
            lines.join("\n")
        },
    )
}

/// One mutation of one of the shipped torque tables.
fn any_table() -> impl Strategy<Value = String> {
    proptest::strategy::Union::new(TABLES.iter().map(|s| mutated_csv(s).boxed()))
}

/// Inputs that once failed a target (fuzz/seeds/*/regression_*), replayed every run.
#[test]
fn fuzz_regressions() {
    // a lone CR ended a CSV record but not a line: two rows were reported at one line
    harness::table_csv(include_bytes!(
        "../fuzz/seeds/table_csv/regression_lone_cr.csv"
    ));
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn table_csv_reader(text in any_table()) {
        harness::table_csv(text.as_bytes());
    }

    #[test]
    fn table_csv_reader_on_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        harness::table_csv(&bytes);
    }

    #[test]
    fn kt_kq_csv_reader(text in mutated_csv(KT_KQ)) {
        harness::kt_kq_csv(text.as_bytes());
    }

    #[test]
    fn kt_kq_csv_reader_on_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        harness::kt_kq_csv(&bytes);
    }

    #[test]
    fn design_parser_and_validation(text in mutated(harness::PROTO)) {
        harness::design(text.as_bytes());
    }

    #[test]
    fn design_parser_on_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        harness::design(&bytes);
    }

    #[test]
    fn set_parsing(lines in proptest::collection::vec(set_line(), 1..4)) {
        harness::set_overrides(lines.join("\n").as_bytes());
    }

    #[test]
    fn study_parser_and_sweep_expansion(text in any_study()) {
        harness::study(text.as_bytes());
    }
}
