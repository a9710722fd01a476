//! The static metrics of `studies/gap_limb_magnet_1000.toml` (the 1 000-design sweep)
//! against a brute-force evaluation of their definitions on the direct reluctance network
//! (`rmct_study::metrics` module doc): at each of the sweep's propeller angles, a scan of 256
//! twists over the pitch and a golden section (to 1e-10 rad) at every local maximum of the scan
//! within 20 % of its highest; stiffness by the same central difference.
//!
//! Slow (about 5 600 network solves per design, minutes on two cores), so ignored:
//! `cargo test --release -p rmct-study --test sweep_accuracy -- --ignored --nocapture`.
//! `RMCT_BRUTE_CSV=path` caches the brute-force values (read if the file exists, else written);
//! `RMCT_OLD_CSV=results.csv` adds another run's `results.csv` to the comparison.
use rayon::prelude::*;
use rmct_core::{AngleState, Design};
use rmct_magnet::ReluctanceNetwork;
use rmct_study::Study;
use std::f64::consts::PI;
use std::path::PathBuf;

fn study() -> Study {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../studies");
    Study::load(&root.join("gap_limb_magnet_1000.toml")).unwrap()
}

fn designs(s: &Study) -> Vec<Design> {
    s.points()
        .map(|p| {
            let inp = s.point_inputs(&p).unwrap();
            let d = Design::from_toml_str_with(&s.base_source, &inp.overrides).unwrap();
            // the study's route (the base design parsed once, the point's values set on it)
            // gives the design of the text route
            assert_eq!(s.point_design(&inp.overrides).unwrap(), d);
            d
        })
        .collect()
}

/// (stiffness, slip torque, pull-out twist [deg], ripple [%]) by brute force.
fn brute(d: &Design, alpha: f64, m: usize) -> [f64; 4] {
    let net = ReluctanceNetwork::from_design(d).unwrap();
    let n = net.pole_count();
    let p = 2.0 * PI / n as f64;
    let t = |dl: f64, th: f64| {
        net.evaluate(&AngleState::from_twist(dl, th, alpha))
            .unwrap()
            .torques
            .propeller_nm
    };
    let steps = 256;
    let mut k_sum = 0.0;
    let mut pull = Vec::with_capacity(m);
    let mut cache: std::collections::BTreeMap<usize, (f64, (f64, f64))> = Default::default();
    for j in 0..m {
        // θh_j reduced modulo the pitch (the network is periodic in it, checked below)
        let key = (j * n) % m;
        let &mut (k, pk) = cache.entry(key).or_insert_with(|| {
            let th = p * key as f64 / m as f64;
            let h = 1e-5;
            let k = (t(h, th) - t(-h, th)) / (2.0 * h);
            let ds: Vec<f64> = (0..steps)
                .map(|i| -0.5 * p + (i as f64 + 0.5) * p / steps as f64)
                .collect();
            let vs: Vec<f64> = ds.iter().map(|&x| t(x, th)).collect();
            let hi = vs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let mut best = (f64::NEG_INFINITY, 0.0);
            for i in 0..steps {
                let (l, r) = (vs[(i + steps - 1) % steps], vs[(i + 1) % steps]);
                if vs[i] >= l && vs[i] >= r && vs[i] >= hi - 0.2 * hi.abs() {
                    let hs = p / steps as f64;
                    let c = rmct_study::model::metrics::golden_max(
                        &|x| t(x, th),
                        ds[i] - hs,
                        ds[i] + hs,
                        (vs[i], ds[i]),
                    );
                    if c.0 > best.0 {
                        best = c;
                    }
                }
            }
            (k, best)
        });
        k_sum += k;
        pull.push(pk);
    }
    let &(slip, twist) = pull.iter().min_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
    let hi = pull.iter().map(|q| q.0).fold(f64::NEG_INFINITY, f64::max);
    let mean = pull.iter().map(|q| q.0).sum::<f64>() / m as f64;
    let wrapped = twist - p * ((twist / p) + 0.5).floor();
    [
        k_sum / m as f64,
        slip,
        wrapped.to_degrees(),
        100.0 * (hi - slip) / mean,
    ]
}

const COLUMNS: [&str; 4] = [
    "stiffness_nm_per_rad",
    "slip_torque_nm",
    "pullout_twist_deg",
    "torque_ripple_pct",
];

/// The four static metrics of each row of a `results.csv`.
fn read_results(path: &str) -> Vec<[f64; 4]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let idx: Vec<usize> = COLUMNS
        .iter()
        .map(|c| head.iter().position(|h| h == c).unwrap())
        .collect();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            [0, 1, 2, 3].map(|i| f[idx[i]].parse().unwrap())
        })
        .collect()
}

/// Largest deviations of `rows` from `reference`: relative stiffness and slip torque, pull-out
/// twist [deg], ripple [points of %]; and the row of each.
fn deviations(rows: &[[f64; 4]], reference: &[[f64; 4]]) -> [(f64, usize); 4] {
    let mut worst = [(0.0, 0); 4];
    for (i, (r, x)) in rows.iter().zip(reference).enumerate() {
        let e = [
            (r[0] - x[0]).abs() / x[0].abs(),
            (r[1] - x[1]).abs() / x[1].abs(),
            (r[2] - x[2]).abs(),
            (r[3] - x[3]).abs(),
        ];
        for c in 0..4 {
            if e[c] > worst[c].0 {
                worst[c] = (e[c], i);
            }
        }
    }
    worst
}

#[test]
#[ignore]
fn sweep_metrics_against_brute_force_direct_network() {
    let s = study();
    let ds = designs(&s);
    let alpha = s.operating.alpha_deg[0].to_radians();
    let m = s.static_options.theta_h_steps;
    let cache = std::env::var("RMCT_BRUTE_CSV").ok();
    let reference: Vec<[f64; 4]> = match &cache {
        Some(p) if std::path::Path::new(p).exists() => read_results(p),
        _ => {
            let r: Vec<[f64; 4]> = ds.par_iter().map(|d| brute(d, alpha, m)).collect();
            if let Some(p) = &cache {
                let mut out = format!("point,{}\n", COLUMNS.join(","));
                for (i, x) in r.iter().enumerate() {
                    out += &format!("{i},{},{},{},{}\n", x[0], x[1], x[2], x[3]);
                }
                std::fs::write(p, out).unwrap();
            }
            r
        }
    };
    // the sweep's own rows (`studies run` evaluates each point this way)
    let rows: Vec<[f64; 4]> = s
        .points()
        .collect::<Vec<_>>()
        .par_iter()
        .map(|p| {
            let r = rmct_study::evaluate(&s, p);
            let col = |name: &str| {
                let i = s.metrics.iter().position(|m| m.name() == name).unwrap();
                r.metrics[i].unwrap()
            };
            COLUMNS.map(col)
        })
        .collect();
    let report = |what: &str, rows: &[[f64; 4]]| {
        let w = deviations(rows, &reference);
        eprintln!(
            "{what}: stiffness {:.3e} (row {}), slip torque {:.3e} (row {}), pull-out twist {:.3} deg (row {}), ripple {:.3} points (row {})",
            w[0].0, w[0].1, w[1].0, w[1].1, w[2].0, w[2].1, w[3].0, w[3].1
        );
        w
    };
    if let Ok(p) = std::env::var("RMCT_OLD_CSV") {
        report(&format!("{p} vs brute force"), &read_results(&p));
    }
    let w = report("this build vs brute force", &rows);
    assert!(w[0].0 < 0.01 && w[1].0 < 0.01 && w[3].0 < 0.5, "{w:?}");
}

/// The network solves one row of the sweep takes, per phase, over the 1 000 designs: the
/// static slice (`TorqueMap::propeller_slice`), magnet health (4), and the direct solves of
/// `static_metrics_refined` (counted through a wrapper of the network law): stiffness, pull-out
/// refinement. `cargo test --release -p rmct-study --test sweep_accuracy -- --ignored
/// --nocapture solves_per_row`.
#[test]
#[ignore]
fn solves_per_row() {
    use rmct_core::{CouplingLaw, CouplingTorques};
    use std::sync::atomic::{AtomicUsize, Ordering};
    #[derive(Debug)]
    struct Counting<'a>(&'a dyn CouplingLaw, AtomicUsize, AtomicUsize);
    impl CouplingLaw for Counting<'_> {
        fn name(&self) -> &str {
            self.0.name()
        }
        fn pole_count(&self) -> u32 {
            self.0.pole_count()
        }
        fn torques(&self, s: &AngleState) -> CouplingTorques {
            self.1.fetch_add(1, Ordering::Relaxed);
            self.0.torques(s)
        }
        fn propeller_torque_nm(&self, s: &AngleState) -> f64 {
            self.1.fetch_add(1, Ordering::Relaxed);
            self.0.propeller_torque_nm(s)
        }
        fn energy_j(&self, s: &AngleState) -> f64 {
            self.0.energy_j(s)
        }
        fn energy_consistent(&self) -> bool {
            self.0.energy_consistent()
        }
        /// The wrapped law's central difference (two solves), counted apart.
        fn stiffness_nm_per_rad(&self, s: &AngleState) -> f64 {
            self.2.fetch_add(2, Ordering::Relaxed);
            self.0.stiffness_nm_per_rad(s)
        }
    }
    let s = study();
    let alpha = s.operating.alpha_deg[0].to_radians();
    let counts: Vec<(usize, usize, usize, bool)> = designs(&s)
        .par_iter()
        .map(|d| {
            let net = ReluctanceNetwork::from_design(d).unwrap();
            let slice = rmct_magnet::TorqueMap::propeller_slice(
                &net,
                alpha,
                rmct_study::model::models::STATIC_TWIST_POINTS,
                rmct_study::model::models::STATIC_THETA_H_POINTS,
            )
            .unwrap();
            let law = rmct_study::model::models::NetworkLaw::new(d).unwrap();
            let c = Counting(&law, AtomicUsize::new(0), AtomicUsize::new(0));
            rmct_study::model::metrics::static_metrics_refined(
                &slice,
                &c,
                alpha,
                &s.static_options,
            );
            // the slice's solves (`TorqueMap`'s module doc): every node of the columns
            // between the self-mirror ones
            let (nd, nh) = (
                rmct_study::model::models::STATIC_TWIST_POINTS,
                rmct_study::model::models::STATIC_THETA_H_POINTS,
            );
            // (the self-mirror columns θh = 0 and P/2 need half their nodes and one)
            let slice_solves = if alpha == 0.0 {
                nd / 2 + 1
            } else {
                (0..nh)
                    .map(|k| match ((nh - k) % nh).cmp(&k) {
                        std::cmp::Ordering::Less => 0,
                        std::cmp::Ordering::Equal => nd / 2 + 1,
                        std::cmp::Ordering::Greater => nd,
                    })
                    .sum()
            };
            (
                slice_solves,
                c.2.load(Ordering::Relaxed),
                c.1.load(Ordering::Relaxed),
                false,
            )
        })
        .collect();
    let n = counts.len() as f64;
    type Row = (usize, usize, usize, bool);
    let mean = |f: &dyn Fn(&Row) -> usize| counts.iter().map(f).sum::<usize>() as f64 / n;
    let max = |f: &dyn Fn(&Row) -> usize| counts.iter().map(f).max().unwrap();
    let health = |c: &Row| if c.3 { 0 } else { 4 };
    eprintln!(
        "per row: slice {:.1} (max {}), stiffness {:.1} (max {}), pull-out refinement {:.1} (max {}), health {:.1}, total {:.1} (max {})",
        mean(&|c| c.0),
        max(&|c| c.0),
        mean(&|c| c.1),
        max(&|c| c.1),
        mean(&|c| c.2),
        max(&|c| c.2),
        mean(&health),
        mean(&|c| c.0 + c.1 + c.2 + health(c)),
        max(&|c| c.0 + c.1 + c.2 + health(c))
    );
}
