//! The mesh level's convergence on a self-similar family (`MeshResolution::refined`: every cell
//! size, the grading included, times one ratio) against a 3-D FEM table:
//! `cargo run --release -p rmct-magnet --example mesh_family -- DESIGN.toml FEM.csv [SCALE...]`
//! (default scales 1, 2/3, 4/9 of the medium mesh: 4, 6 and 9 gap layers). Prints per pose the
//! propeller torque of each level, the order p of the three finest levels' differences, the
//! extrapolation of the two finest with the order `ORDER` (default 1) and the FEM; then the RMS
//! of each in % of the FEM's peak, and the peak of each.
use rmct_core::{AngleState, Design};
use rmct_magnet::mesh::richardson::cell_size;
use rmct_magnet::{Geometry, MeshModel, MeshResolution};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let d = Design::from_toml_str(&std::fs::read_to_string(&args[0]).unwrap()).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let csv = std::fs::read_to_string(&args[1]).unwrap();
    let scales: Vec<f64> = if args.len() > 2 {
        args[2..].iter().map(|s| s.parse().unwrap()).collect()
    } else {
        vec![1.0, 2.0 / 3.0, 4.0 / 9.0]
    };
    let order: f64 = std::env::var("ORDER")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1.0);
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let c = [
        col("alpha_deg"),
        col("theta_h_deg"),
        col("twist_deg"),
        col("propeller_torque_nm"),
    ];
    let rows: Vec<Vec<f64>> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|x| x.trim().parse().unwrap()).collect())
        .collect();
    let poses: Vec<AngleState> = rows
        .iter()
        .map(|v| {
            AngleState::from_twist(
                v[c[2]].to_radians(),
                v[c[1]].to_radians(),
                v[c[0]].to_radians(),
            )
        })
        .collect();
    let mut t = Vec::new();
    let mut h = Vec::new();
    for &s in &scales {
        let m = MeshModel::new(g.clone(), MeshResolution::medium().refined(s)).unwrap();
        h.push(cell_size(&m));
        let t0 = std::time::Instant::now();
        let v: Vec<f64> = m
            .evaluate_poses(&poses)
            .into_iter()
            .map(|r| r.unwrap().torques.propeller_nm)
            .collect();
        eprintln!(
            "scale {s:.4}: {} cells ({} x {} x {}), {:.1} s wall for {} poses",
            m.grid().cells(),
            m.grid().n_r(),
            m.grid().n_theta(),
            m.grid().n_phi,
            t0.elapsed().as_secs_f64(),
            poses.len()
        );
        t.push(v);
    }
    let l = t.len();
    let fem: Vec<f64> = rows.iter().map(|v| v[c[3]]).collect();
    let peak = fem.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let (ha, hb) = (h[l - 2], h[l - 1]);
    let rfac = (ha / hb).powf(order) - 1.0;
    let ext: Vec<f64> = (0..poses.len())
        .map(|k| t[l - 1][k] + (t[l - 1][k] - t[l - 2][k]) / rfac)
        .collect();
    println!(
        "h ratios: {:?}",
        h.windows(2).map(|w| w[0] / w[1]).collect::<Vec<_>>()
    );
    println!(
        "alpha,theta_h,twist,{},order,extrapolated,fem",
        scales
            .iter()
            .map(|s| format!("s{s:.3}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    for k in 0..poses.len() {
        let v = &rows[k];
        let p = if l >= 3 {
            let (a, b, cc) = (t[l - 3][k], t[l - 2][k], t[l - 1][k]);
            ((a - b) / (b - cc)).ln() / (h[l - 3] / h[l - 2]).ln()
        } else {
            f64::NAN
        };
        let levels: Vec<String> = t.iter().map(|x| format!("{:.5}", x[k])).collect();
        println!(
            "{},{},{},{},{p:.2},{:.5},{:.5}",
            v[c[0]],
            v[c[1]],
            v[c[2]],
            levels.join(","),
            ext[k],
            fem[k]
        );
    }
    let rms = |x: &[f64]| {
        100.0
            * (x.iter()
                .zip(&fem)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                / fem.len() as f64)
                .sqrt()
            / peak
    };
    let pk = |x: &[f64]| x.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for (s, x) in scales.iter().zip(&t) {
        println!(
            "scale {s:.3}: RMS {:.2} % of the FEM peak, peak {:.4} (FEM {:.4}, {:+.1} %)",
            rms(x),
            pk(x),
            peak,
            100.0 * (pk(x) / peak - 1.0)
        );
    }
    println!(
        "extrapolated (order {order}): RMS {:.2} %, peak {:.4} ({:+.1} %)",
        rms(&ext),
        pk(&ext),
        100.0 * (pk(&ext) / peak - 1.0)
    );
    for q in [1.25, 1.5, 2.0] {
        let f = (ha / hb).powf(q) - 1.0;
        let e: Vec<f64> = (0..poses.len())
            .map(|k| t[l - 1][k] + (t[l - 1][k] - t[l - 2][k]) / f)
            .collect();
        println!(
            "extrapolated (order {q}): RMS {:.2} %, peak {:.4} ({:+.1} %)",
            rms(&e),
            pk(&e),
            100.0 * (pk(&e) / peak - 1.0)
        );
    }
    if l >= 3 {
        // the order measured on the family: ‖T1 − T2‖/‖T2 − T3‖ = (h1^p − h2^p)/(h2^p − h3^p)
        let d = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let q = d(&t[l - 3], &t[l - 2]) / d(&t[l - 2], &t[l - 1]);
        let f = |p: f64| {
            (h[l - 3].powf(p) - h[l - 2].powf(p)) / (h[l - 2].powf(p) - h[l - 1].powf(p)) - q
        };
        let (mut lo, mut hi) = (0.05, 6.0);
        for _ in 0..100 {
            let m = 0.5 * (lo + hi);
            if f(m) > 0.0 {
                hi = m
            } else {
                lo = m
            }
        }
        let p = 0.5 * (lo + hi);
        let fp = (ha / hb).powf(p) - 1.0;
        let e: Vec<f64> = (0..poses.len())
            .map(|k| t[l - 1][k] + (t[l - 1][k] - t[l - 2][k]) / fp)
            .collect();
        println!("measured order p = {p:.3} (difference ratio {q:.3}); extrapolated with it: RMS {:.2} %, peak {:.4} ({:+.1} %)", rms(&e), pk(&e), 100.0 * (pk(&e) / peak - 1.0));
        for (k, v) in rows.iter().enumerate() {
            println!(
                "  {},{},{}: {:.5} fem {:.5}",
                v[c[0]], v[c[1]], v[c[2]], e[k], fem[k]
            );
        }
        // T = T0 + a·h + b·h² through the three finest levels
        let hs = [h[l - 3], h[l - 2], h[l - 1]];
        let e: Vec<f64> = (0..poses.len())
            .map(|k| {
                let y = [t[l - 3][k], t[l - 2][k], t[l - 1][k]];
                // Lagrange extrapolation to h = 0 of a quadratic in h
                (0..3)
                    .map(|i| {
                        let mut w = 1.0;
                        for j in 0..3 {
                            if j != i {
                                w *= (0.0 - hs[j]) / (hs[i] - hs[j]);
                            }
                        }
                        w * y[i]
                    })
                    .sum()
            })
            .collect();
        println!(
            "extrapolated (h and h², three levels): RMS {:.2} %, peak {:.4} ({:+.1} %)",
            rms(&e),
            pk(&e),
            100.0 * (pk(&e) / peak - 1.0)
        );
    }
}
