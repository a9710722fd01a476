//! Sweep expansion: grid order and size, ranges, zip, seeded random and Latin-hypercube draws.
use super::*;

fn sweep(text: &str) -> Result<Sweep, Error> {
    let src = format!("[sweep]\n{text}");
    let t: toml::Table = toml::from_str(&src).unwrap();
    Sweep::parse(t["sweep"].as_table().unwrap(), &src, Path::new("s.toml"))
}

fn msg(e: Error) -> String {
    e.to_string()
}

#[test]
fn grid_is_the_cartesian_product_first_parameter_slowest() {
    let s =
        sweep("\"b.x\" = [1, 2, 3]\n\"a.y\" = { start = 0.5, stop = 3.0, steps = 6 }\n").unwrap();
    // file order kept although toml sorts keys
    assert_eq!(s.params[0].key, "b.x");
    let pts = s.expand();
    assert_eq!(pts.len(), 18);
    assert_eq!(
        pts[0],
        vec![toml::Value::Integer(1), toml::Value::Float(0.5)]
    );
    assert_eq!(pts[1][1], toml::Value::Float(1.0));
    assert_eq!(pts[5][1], toml::Value::Float(3.0));
    assert_eq!(pts[6][0], toml::Value::Integer(2));
}

#[test]
fn integer_ranges_stay_integers() {
    let s = sweep("\"m.n\" = { start = 2, stop = 12, steps = 6 }\n").unwrap();
    let v: Vec<i64> = s
        .expand()
        .iter()
        .map(|p| p[0].as_integer().unwrap())
        .collect();
    assert_eq!(v, vec![2, 4, 6, 8, 10, 12]);
    let s = sweep("\"g.x\" = { start = 0.8, stop = 2.2, steps = 8 }\n").unwrap();
    assert_eq!(s.expand()[2][0], toml::Value::Float(1.2));
    let s = sweep("\"m.n\" = { start = 2, stop = 3, steps = 3 }\n").unwrap();
    assert_eq!(s.expand()[1][0], toml::Value::Float(2.5));
}

#[test]
fn zip_pairs_values_and_checks_lengths() {
    let s = sweep("mode = \"zip\"\n\"a.x\" = [1, 2]\n\"a.y\" = [\"p\", \"q\"]\n").unwrap();
    assert_eq!(s.expand().len(), 2);
    let e = msg(sweep("mode = \"zip\"\n\"a.x\" = [1, 2]\n\"a.y\" = [1, 2, 3]\n").unwrap_err());
    assert!(e.contains("s.toml:4") && e.contains("one length"), "{e}");
}

#[test]
fn bad_sweeps_name_file_line_and_key() {
    let e = msg(sweep("mode = \"grid\"\n").unwrap_err());
    assert!(e.contains("empty sweep") && e.contains("s.toml:1"), "{e}");
    let e = msg(sweep("\"a.x\" = { start = 1.0, stop = 2.0, steps = 0 }\n").unwrap_err());
    assert!(
        e.contains("s.toml:2") && e.contains("`sweep.a.x.steps`") && e.contains("at least 1"),
        "{e}"
    );
    let e = msg(sweep("\"a.x\" = []\n").unwrap_err());
    assert!(e.contains("empty list"), "{e}");
    let e = msg(sweep("sampels = 3\n").unwrap_err());
    assert!(
        e.contains("unknown key `sampels`") && e.contains("s.toml:2"),
        "{e}"
    );
    let e = msg(sweep("\"a.x\" = { min = 1.0, max = 2.0 }\n").unwrap_err());
    assert!(e.contains("random"), "{e}");
    let e = msg(sweep("mode = \"random\"\n\"a.x\" = { min = 1.0, max = 2.0 }\n").unwrap_err());
    assert!(e.contains("samples"), "{e}");
}

#[test]
fn random_draws_are_seeded_and_in_bounds() {
    let text = "mode = \"random\"\nseed = 7\nsamples = 200\n\"a.x\" = { min = 0.5, max = 3.0 }\n\"a.n\" = { min = 2, max = 4 }\n";
    let a = sweep(text).unwrap().expand();
    assert_eq!(a, sweep(text).unwrap().expand());
    assert_ne!(
        a,
        sweep(&text.replace("seed = 7", "seed = 8"))
            .unwrap()
            .expand()
    );
    let mut seen = [0; 3];
    for p in &a {
        let x = p[0].as_float().unwrap();
        assert!((0.5..3.0).contains(&x));
        seen[(p[1].as_integer().unwrap() - 2) as usize] += 1;
    }
    // every integer of [2, 4] drawn, each near 1/3 of 200 (binomial sd ≈ 6.7; 5 sd margin)
    assert!(
        seen.iter().all(|&c| (c as f64 - 66.7).abs() < 34.0),
        "{seen:?}"
    );
}

#[test]
fn latin_hypercube_uses_each_stratum_once() {
    let n = 50;
    let s = sweep(&format!("mode = \"latin-hypercube\"\nseed = 3\nsamples = {n}\n\"a.x\" = {{ min = 0.0, max = 1.0 }}\n\"a.y\" = {{ min = -2.0, max = 2.0 }}\n")).unwrap();
    let pts = s.expand();
    assert_eq!(pts.len(), n);
    for (col, (lo, hi)) in [(0, (0.0, 1.0)), (1, (-2.0, 2.0))] {
        let mut strata: Vec<usize> = pts
            .iter()
            .map(|p| ((p[col].as_float().unwrap() - lo) / (hi - lo) * n as f64) as usize)
            .collect();
        strata.sort();
        assert_eq!(strata, (0..n).collect::<Vec<_>>());
    }
}
