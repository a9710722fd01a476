//! The mesh level with saturating steel (the Roschke law the fast network uses), on the coarse
//! mesh of the prototype (`geometry/chocron2014.toml`, AISI 430 as shipped): the linear limit,
//! the energy balance of the Maxwell stress against the co-energy, and the saturation trend of
//! the fast network.
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::{Geometry, MeshModel, MeshResolution, ReluctanceNetwork, Steel};

const PROTOTYPE: &str = include_str!("../../../geometry/chocron2014.toml");

fn prototype() -> Geometry {
    let d = Design::from_toml_str(PROTOTYPE).unwrap();
    Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap()
}

fn with_steel(steel: Steel) -> Geometry {
    let mut g = prototype();
    g.steel = steel;
    g
}

fn pose(twist_deg: f64) -> AngleState {
    AngleState::from_twist(twist_deg.to_radians(), 0.0, 0.0)
}

#[test]
fn prototype_ships_with_saturating_steel() {
    assert!(!prototype().steel.is_linear());
    assert_eq!(prototype().steel, Steel::aisi_430());
}

#[test]
fn linear_limit_of_the_roschke_law() {
    // μr = 1 + (μi − 1 + c_a·b)/(1 + c_b·b + bⁿ), b = |B|/B_μmax: with B_μmax far above the
    // working flux (≤ 2 T) the law is μi to 1 + 999·(0.02)^8.3 ≈ 1 + 10⁻¹¹ at c_a = c_b = 0, and
    // within c_a·b/μi ≈ 2·10⁻³ with the AISI 430 c_a, c_b. The first gives the linear answer to
    // the solver's tolerance (both solved to the relative residual 10⁻⁶; the saturation
    // iteration's first solve is a loose one, then a tight one from it, so not to the bit)
    let s = pose(10.0);
    let lin = MeshModel::new(
        with_steel(Steel::Constant { mu_r: 1000.0 }),
        MeshResolution::coarse(),
    )
    .unwrap()
    .with_tolerance(1e-6)
    .evaluate(&s)
    .unwrap();
    let flat = Steel::Roschke {
        mu_i: 1000.0,
        b_mu_max_t: 100.0,
        c_a: 0.0,
        c_b: 0.0,
        n: 8.3,
    };
    let sat = MeshModel::new(with_steel(flat), MeshResolution::coarse())
        .unwrap()
        .with_tolerance(1e-6)
        .evaluate(&s)
        .unwrap();
    let t = lin.torques.propeller_nm;
    assert!(t > 0.05, "{t}");
    assert!(sat.steel_max_b_t > 0.5, "{}", sat.steel_max_b_t);
    assert!(
        (sat.torques.propeller_nm - t).abs() < 1e-6 * t,
        "{} vs {t}",
        sat.torques.propeller_nm
    );
    assert!(
        (sat.coenergy_j - lin.coenergy_j).abs() < 1e-6 * lin.coenergy_j.abs(),
        "{} vs {}",
        sat.coenergy_j,
        lin.coenergy_j
    );
    // a law that still varies a little: the iteration runs (more than one solve) and lands on
    // the linear answer to the law's own variation
    let slight = Steel::Roschke {
        mu_i: 1000.0,
        b_mu_max_t: 1000.0,
        c_a: 970.0,
        c_b: 1.2,
        n: 8.3,
    };
    let r = MeshModel::new(with_steel(slight), MeshResolution::coarse())
        .unwrap()
        .evaluate(&s)
        .unwrap();
    assert!(r.saturation_iterations > 1, "{}", r.saturation_iterations);
    let dt = (r.torques.propeller_nm - t) / t;
    eprintln!(
        "slightly varying law: {} solves, torque {dt:+.2e} relative",
        r.saturation_iterations
    );
    assert!(dt.abs() < 1e-3, "{dt}");
}

/// ΔW′ against ∫T dθh over one azimuthal cell (Simpson, 5 poses), as for linear steel in
/// tests/mesh.rs; returns ΔW′/∫T dθh − 1.
fn energy_balance(m: &MeshModel, twist_deg: f64) -> (f64, f64) {
    let cell = m.grid().dphi();
    let at = |th: f64| AngleState {
        theta_m_rad: twist_deg.to_radians(),
        theta_h_rad: th,
        alpha_rad: 0.0,
    };
    let n = 4;
    let (mut integral, mut w, mut bmax) = (0.0, Vec::new(), 0.0f64);
    for k in 0..=n {
        let r = m.evaluate(&at(cell * (k as f64 / n as f64 - 0.5))).unwrap();
        let weight = match k {
            0 | 4 => 1.0,
            1 | 3 => 4.0,
            _ => 2.0,
        };
        integral += weight * r.torques.propeller_nm * cell / (3.0 * n as f64);
        w.push(r.coenergy_j);
        bmax = bmax.max(r.steel_max_b_t);
    }
    assert!(integral > 0.002, "{integral}");
    ((w[n] - w[0]) / integral - 1.0, bmax)
}

#[test]
fn energy_balance_with_saturating_steel() {
    // the torque from the Maxwell stress in the gap against the co-energy's change, the
    // co-energy with the steel's nonlinear part Σ f·V′·(w′(B) − B²/(2μ0μr)) (module doc): two
    // estimators of one discrete field, equal to the discretisation error: within 8 % as for
    // linear steel (tests/mesh.rs), and within 6 points of linear steel's own error at the same
    // pose. With B_r = 1.6 T the limbs saturate deeper. (Measured: linear −4.3 %, Roschke
    // −2.8 % at 1.2 T and −0.5 % at 1.6 T; without the nonlinear part the balance misses by
    // −10 % and −27 %.)
    let lin = MeshModel::new(
        with_steel(Steel::Constant { mu_r: 1000.0 }),
        MeshResolution::coarse(),
    )
    .unwrap();
    let (err_lin, _) = energy_balance(&lin, 20.0);
    for br in [1.2, 1.6] {
        let mut g = prototype();
        g.remanence_t = br;
        let m = MeshModel::new(g, MeshResolution::coarse()).unwrap();
        let (err, bmax) = energy_balance(&m, 20.0);
        eprintln!(
            "B_r {br} T, twist 20°: ΔW′ against ∫T dθh {:+.2} % (linear steel {:+.2} %), max |B| {bmax:.2} T",
            100.0 * err,
            100.0 * err_lin
        );
        assert!(bmax > 1.3, "not saturating: {bmax}");
        assert!(err.abs() < 0.08, "B_r {br}: {err}");
        assert!((err - err_lin).abs() < 0.06, "B_r {br}: {err} vs {err_lin}");
    }
}

#[test]
fn saturation_trend_agrees_with_the_fast_network() {
    // with linear steel the torque scales as B_r² (the field is linear in the sources); with
    // saturating steel T/B_r² falls once the steel saturates. Both levels, the prototype at
    // twist 20°, α = 0: T/B_r² at B_r = 1.8 T over its value at the shipped 1.2 T, and the
    // saturating torque over the linear steel's (μr = 1000) at each B_r. (At B_r = 0.4 T the
    // Roschke μr is still rising, 274 at B = 0 to its peak near 0.5 T, so T/B_r² first rises.)
    let twist = pose(20.0);
    let mesh = |g: &Geometry| {
        MeshModel::new(g.clone(), MeshResolution::coarse())
            .unwrap()
            .evaluate(&twist)
            .unwrap()
            .torques
            .propeller_nm
    };
    let net = |g: &Geometry| {
        ReluctanceNetwork::from_geometry(g.clone())
            .evaluate(&twist)
            .unwrap()
            .torques
            .propeller_nm
    };
    let mut loss = Vec::new();
    for (name, level) in [
        ("mesh", &mesh as &dyn Fn(&Geometry) -> f64),
        ("network", &net),
    ] {
        let at = |br: f64, steel: Steel| {
            let mut g = with_steel(steel);
            g.remanence_t = br;
            level(&g) / (br * br)
        };
        let linear = Steel::Constant { mu_r: 1000.0 };
        let (s12, s18) = (at(1.2, Steel::aisi_430()), at(1.8, Steel::aisi_430()));
        let (l12, l18) = (at(1.2, linear), at(1.8, linear));
        eprintln!(
            "{name}: T/B_r² 1.8 T over 1.2 T {:.4} (linear steel {:.4}); saturating over linear {:.4} at 1.2 T, {:.4} at 1.8 T",
            s18 / s12,
            l18 / l12,
            s12 / l12,
            s18 / l18
        );
        assert!(
            (l18 / l12 - 1.0).abs() < 1e-4,
            "linear steel: {}",
            l18 / l12
        );
        assert!(s18 / s12 < 0.97, "{name}: {}", s18 / s12);
        assert!(s18 / l18 < s12 / l12, "{name}");
        loss.push(1.0 - s18 / s12);
    }
    // the loss to saturation from 1.2 to 1.8 T: the mesh, which resolves the flux crowding at
    // the limb roots and tips, loses more than the network's lumped limbs, within a factor 3
    assert!(loss[0] > loss[1] && loss[0] < 3.0 * loss[1], "{loss:?}");
}
