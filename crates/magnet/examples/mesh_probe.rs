//! Exploration: the mesh level at a few FEM poses (prints; not part of the suite).
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::{Geometry, MeshModel, MeshResolution};
use std::time::Instant;

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let which = std::env::args().nth(1).unwrap_or("coarse".into());
    let res = match which.as_str() {
        "medium" => MeshResolution::medium(),
        "fine" => MeshResolution::fine(),
        _ => MeshResolution::coarse(),
    };
    let m = MeshModel::new(g, res).unwrap();
    println!(
        "cells {} (r {} θ {} φ {})",
        m.grid().cells(),
        m.grid().n_r(),
        m.grid().n_theta(),
        m.grid().n_phi
    );
    if std::env::args().nth(2).is_some() {
        if std::env::args().nth(2).as_deref() == Some("scan") {
            scan(&m)
        } else {
            fd_check(&m)
        };
        return;
    }
    for (a, th, tw) in [
        (0.0, 0.0, 5.0),
        (0.0, 0.0, 10.0),
        (0.0, 0.0, 20.0),
        (30.0, 0.0, 10.0),
        (30.0, 0.0, 20.0),
    ] {
        let s =
            AngleState::from_twist(f64::to_radians(tw), f64::to_radians(th), f64::to_radians(a));
        let t0 = Instant::now();
        let r = m.evaluate(&s).unwrap();
        println!(
            "α {a} θh {th} tw {tw}: prop {:.4} motor {:.4} fork {:.4} W' {:.5} it {} {:.2}s",
            r.torques.propeller_nm,
            r.torques.motor_nm,
            r.torques.fork_nm,
            r.coenergy_j,
            r.iterations,
            t0.elapsed().as_secs_f64()
        );
    }
}

#[allow(dead_code)]
fn fd_check(m: &MeshModel) {
    let h = 0.2f64.to_radians();
    for (a, tw) in [(0.0f64, 10.0f64), (30.0, 10.0)] {
        let tm = tw.to_radians();
        let st = |th: f64| AngleState {
            theta_m_rad: tm,
            theta_h_rad: th,
            alpha_rad: a.to_radians(),
        };
        let w = |th: f64| m.evaluate(&st(th)).unwrap().coenergy_j;
        let t = m.evaluate(&st(0.0)).unwrap();
        let fd = (w(h) - w(-h)) / (2.0 * h);
        println!(
            "α {a} tw {tw}: maxwell prop {:.4}  dW'/dθh {:.4}",
            t.torques.propeller_nm, fd
        );
    }
}

#[allow(dead_code)]
pub fn scan(m: &MeshModel) {
    for k in -4..=4 {
        let th = (k as f64 * 0.5f64).to_radians();
        let s = AngleState {
            theta_m_rad: 10f64.to_radians(),
            theta_h_rad: th,
            alpha_rad: 0.0,
        };
        let r = m.evaluate(&s).unwrap();
        println!(
            "θh {:.1}: W' {:.6} prop {:.4}",
            k as f64 * 0.5,
            r.coenergy_j,
            r.torques.propeller_nm
        );
    }
}
