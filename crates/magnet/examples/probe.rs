//! Calibration helper: finds flux_leakage_factor for a 0.23 N·m peak and prints the predictions.
use rmct_core::{design::Design, AngleState, CouplingLaw, FemFit};
use rmct_magnet::{Geometry, ReluctanceNetwork};

fn peak(net: &ReluctanceNetwork, alpha: f64, th: f64) -> f64 {
    (0..=90)
        .map(|i| {
            -net.evaluate(&AngleState::from_twist(
                (i as f64 * 0.5).to_radians(),
                th,
                alpha,
            ))
            .unwrap()
            .torques
            .motor_nm
        })
        .fold(f64::MIN, f64::max)
}

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml")).unwrap();
    let mut geo = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let mut k = geo.flux_leakage_factor;
    for _ in 0..8 {
        geo.flux_leakage_factor = k;
        let p = peak(&ReluctanceNetwork::from_geometry(geo.clone()), 0.0, 0.0);
        println!("k {k:.6} peak {p:.6}");
        if (p - 0.23).abs() < 1e-6 {
            break;
        }
        k *= (0.23 / p).sqrt();
    }
    geo.flux_leakage_factor = k;
    let net = ReluctanceNetwork::from_geometry(geo);
    let h = 1e-4;
    let kst = (net
        .evaluate(&AngleState::from_twist(h, 0.0, 0.0))
        .unwrap()
        .torques
        .propeller_nm
        - net
            .evaluate(&AngleState::from_twist(-h, 0.0, 0.0))
            .unwrap()
            .torques
            .propeller_nm)
        / (2.0 * h);
    println!("stiffness {kst:.4}");
    let p0 = peak(&net, 0.0, 0.0);
    let ths: Vec<f64> = (0..9).map(|i| (i as f64 * 10.0).to_radians()).collect();
    let p30: Vec<f64> = ths
        .iter()
        .map(|&t| peak(&net, 30f64.to_radians(), t))
        .collect();
    println!(
        "p30/p0 per theta_h: {:?}",
        p30.iter()
            .map(|x| (x / p0 * 1000.0).round() / 1000.0)
            .collect::<Vec<_>>()
    );
    println!(
        "mean ratio {:.4}",
        p30.iter().sum::<f64>() / p30.len() as f64 / p0
    );
    let fit = FemFit::default();
    for al in [0.0f64, 15.0, 30.0] {
        let mut s2 = 0.0;
        let n = 360;
        for i in 0..n {
            let st = AngleState::from_twist((i as f64).to_radians(), 0.0, al.to_radians());
            let a = net.evaluate(&st).unwrap().torques.motor_nm;
            let b = fit.torques(&st).motor_nm;
            s2 += (a - b).powi(2);
        }
        println!("alpha {al}: rms vs eq15 {:.4}", (s2 / n as f64).sqrt());
    }
    for i in 0..=15 {
        let dl = i as f64 * 3.0;
        let s = net
            .evaluate(&AngleState::from_twist(dl.to_radians(), 0.0, 0.0))
            .unwrap();
        println!(
            "d {dl} T {:.4} fit {:.4} Bm {:.3} Bs {:.3}",
            -s.torques.motor_nm,
            0.23 * (4.0 * dl.to_radians()).sin(),
            s.magnet_min_b_t,
            s.steel_max_b_t
        );
    }
}
