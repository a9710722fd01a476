//! Exploration: energy balance ΔW′ = ∫ T dθh (Maxwell stress) over one azimuthal cell.
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::{Geometry, MeshModel, MeshResolution};

fn main() {
    let d = Design::from_toml_str(include_str!("../../../geometry/fem_n4.toml")).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let m = MeshModel::new(g, MeshResolution::coarse()).unwrap();
    let cell = 6f64.to_radians();
    for (a, tw) in [(0.0f64, 15.0f64), (0.0, 25.0), (30.0, 15.0)] {
        let at = |th: f64| AngleState {
            theta_m_rad: tw.to_radians(),
            theta_h_rad: th,
            alpha_rad: a.to_radians(),
        };
        let n = 4;
        let mut integral = 0.0;
        let mut w = Vec::new();
        for k in 0..=n {
            let th = -0.5 * cell + cell * k as f64 / n as f64;
            let r = m.evaluate(&at(th)).unwrap();
            let wt = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            integral += wt * r.torques.propeller_nm;
            w.push(r.coenergy_j);
        }
        integral *= cell / n as f64 / 3.0;
        let dw = w[n] - w[0];
        println!(
            "α {a} tw {tw}: ΔW' {dw:.6} ∫T {integral:.6} ({:+.2} %)",
            100.0 * (dw - integral) / integral
        );
    }
}
