//! The torque maps a study row uses against the direct reluctance network: the static metrics
//! of `studies/magnet_count.toml` within 1 % of the direct network's, and the
//! interpolation error of the one-α slice map behind docs/models.md's figures.
use rmct_core::design::Design;
use rmct_core::{AngleState, CouplingLaw, CouplingTorques};
use rmct_magnet::ReluctanceNetwork;
use rmct_study::model::metrics::{static_metrics, static_metrics_refined};
use rmct_study::StaticOptions;

const PROTO: &str = include_str!("../../../geometry/chocron2014.toml");

/// The network evaluated directly at every query (no map).
#[derive(Debug)]
struct Direct(ReluctanceNetwork);

impl CouplingLaw for Direct {
    fn name(&self) -> &str {
        "direct"
    }
    fn pole_count(&self) -> u32 {
        self.0.pole_count() as u32
    }
    fn torques(&self, s: &AngleState) -> CouplingTorques {
        self.0.evaluate(s).unwrap().torques
    }
    fn energy_j(&self, s: &AngleState) -> f64 {
        -self.0.evaluate(s).unwrap().coenergy_j
    }
    fn energy_consistent(&self) -> bool {
        true
    }
}

fn design(overrides: &[(&str, f64)]) -> Design {
    let o: Vec<_> = overrides
        .iter()
        .map(|(k, v)| rmct_core::design::parse_override(&format!("{k}={v}")).unwrap())
        .collect();
    Design::from_toml_str_with(PROTO, &o).unwrap()
}

/// The six designs of studies/magnet_count.toml (pole count, limb span, magnet thickness).
fn magnet_count_designs() -> Vec<Design> {
    [
        (2.0, 110.0, 16.0),
        (4.0, 55.0, 8.0),
        (6.0, 36.666667, 5.333333),
        (8.0, 27.5, 4.0),
        (10.0, 22.0, 3.2),
        (12.0, 18.333333, 2.666667),
    ]
    .iter()
    .map(|&(n, l, t)| {
        design(&[
            ("magnetics.pole_count", n),
            ("magnetics.limb_span_deg", l),
            ("magnetics.magnet_thickness_mm", t),
        ])
    })
    .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-12)
}

/// Relative errors (stiffness, slip torque, ripple in points of %) of the row's map against
/// the direct network.
fn metric_errors(d: &Design, alpha_deg: f64, o: &StaticOptions) -> [f64; 3] {
    let alpha = alpha_deg.to_radians();
    let map = rmct_study::model::models::build_coupling_static(
        d,
        rmct_study::model::models::CouplingKind::Reluctance,
        alpha,
    )
    .unwrap();
    let direct = Direct(ReluctanceNetwork::from_design(d).unwrap());
    let net = rmct_study::model::models::NetworkLaw::new(d).unwrap();
    let (m, x) = (
        static_metrics_refined(map.as_ref(), &net, alpha, o),
        static_metrics(&direct, alpha, o),
    );
    [
        rel(m.stiffness_nm_per_rad, x.stiffness_nm_per_rad),
        rel(m.slip_torque_nm, x.slip_torque_nm),
        (m.torque_ripple_pct - x.torque_ripple_pct).abs(),
    ]
}

/// The metrics of magnet_count.toml (stiffness, slip torque) from the row's torque map
/// stay within 1 % of the direct network's, at α = 0 and 30°, and the ripple within 0.5 points.
#[test]
fn magnet_count_metrics_within_one_percent_of_the_direct_network() {
    let o = StaticOptions::default();
    for d in magnet_count_designs() {
        for alpha_deg in [0.0, 30.0] {
            let [k, slip, ripple] = metric_errors(&d, alpha_deg, &o);
            let n = d.magnetics.as_ref().unwrap().pole_count;
            eprintln!("N = {n}, alpha {alpha_deg}: stiffness {k:.2e}, slip {slip:.2e}, ripple {ripple:.3} pts");
            assert!(k < 0.01, "N = {n}, alpha {alpha_deg}: stiffness off by {k}");
            assert!(
                slip < 0.01,
                "N = {n}, alpha {alpha_deg}: slip torque off by {slip}"
            );
            assert!(
                ripple < 0.5,
                "N = {n}, alpha {alpha_deg}: ripple off by {ripple} points"
            );
        }
    }
}

/// Exploration behind the choice of the static map's grid (docs/models.md): the metric errors
/// of one-α slices of several grids against the direct network, over the magnet_count designs
/// and the corners of studies/gap_limb_magnet_1000.toml. `cargo test --release -p rmct-study
/// --test map_accuracy -- --ignored --nocapture`.
#[test]
#[ignore]
fn static_map_grid_exploration() {
    let o = StaticOptions::default();
    let mut designs: Vec<(String, Design, f64)> = Vec::new();
    for d in magnet_count_designs() {
        let n = d.magnetics.as_ref().unwrap().pole_count;
        designs.push((format!("N{n} a0"), d.clone(), 0.0));
        designs.push((format!("N{n} a30"), d, 30.0));
    }
    for g in [0.8, 2.6] {
        for l in [40.0, 58.0] {
            for t in [5.0, 10.0] {
                designs.push((
                    format!("g{g} l{l} t{t}"),
                    design(&[
                        ("magnetics.air_gap_mm", g),
                        ("magnetics.limb_span_deg", l),
                        ("magnetics.magnet_thickness_mm", t),
                    ]),
                    30.0,
                ));
            }
        }
    }
    let refined = std::env::var("RMCT_MAP_PLAIN").is_err();
    let grids = [(72, 8), (36, 6), (36, 4), (24, 4), (18, 4), (12, 4)];
    let mut worst = vec![[0.0f64; 3]; grids.len()];
    for (name, d, alpha_deg) in &designs {
        let alpha = alpha_deg.to_radians();
        let net = ReluctanceNetwork::from_design(d).unwrap();
        let x = static_metrics(&Direct(net.clone()), alpha, &o);
        let law = rmct_study::model::models::NetworkLaw::new(d).unwrap();
        for (gi, &(nt, nh)) in grids.iter().enumerate() {
            if alpha == 0.0 && nh != grids[gi].1 {
                continue;
            }
            let map = rmct_magnet::TorqueMap::slice(&net, alpha, nt, nh).unwrap();
            let m = if refined {
                static_metrics_refined(&map, &law, alpha, &o)
            } else {
                static_metrics(&map, alpha, &o)
            };
            let e = [
                rel(m.stiffness_nm_per_rad, x.stiffness_nm_per_rad),
                rel(m.slip_torque_nm, x.slip_torque_nm),
                (m.torque_ripple_pct - x.torque_ripple_pct).abs(),
            ];
            for c in 0..3 {
                worst[gi][c] = worst[gi][c].max(e[c]);
            }
            eprintln!("{name} {nt}x{nh}: stiffness {:.2e} slip {:.2e} ripple {:.3} pts (direct ripple {:.2} %)", e[0], e[1], e[2], x.torque_ripple_pct);
        }
    }
    for (gi, g) in grids.iter().enumerate() {
        eprintln!(
            "worst {g:?}: stiffness {:.2e} slip {:.2e} ripple {:.3} pts",
            worst[gi][0], worst[gi][1], worst[gi][2]
        );
    }
}

/// The static rows' slice (`TorqueMap::propeller_slice`: propeller torque alone, the mirror
/// nodes (−δ, −θh) copied) against the network solved at every node: to 1e-8 of the peak (the
/// symmetry holds to ~4e-13 away from the θh = 0 column, to 3e-9 on its tie poses), over the magnet_count designs (N = 2 to 12) and the corners of
/// gap_limb_magnet_1000.toml at α = ±30°, 12.5° and 0.
#[test]
fn mirror_built_slice_equals_the_network_at_its_nodes() {
    let mut designs = magnet_count_designs();
    for (g, l, t) in [(0.8, 40.0, 5.0), (2.6, 58.0, 10.0), (0.8, 58.0, 6.1)] {
        designs.push(design(&[
            ("magnetics.air_gap_mm", g),
            ("magnetics.limb_span_deg", l),
            ("magnetics.magnet_thickness_mm", t),
        ]));
    }
    for d in &designs {
        let net = ReluctanceNetwork::from_design(d).unwrap();
        let n = net.pole_count();
        let pitch = 2.0 * std::f64::consts::PI / n as f64;
        for alpha_deg in [30.0, -30.0, 0.0, 12.5] {
            let alpha = f64::to_radians(alpha_deg);
            let slice = rmct_magnet::TorqueMap::propeller_slice(&net, alpha, 36, 4).unwrap();
            let mut got = Vec::new();
            let mut want = Vec::new();
            for k in 0..4 {
                for i in 0..36 {
                    let s = AngleState::from_twist(
                        pitch * i as f64 / 36.0,
                        pitch * k as f64 / 4.0,
                        alpha,
                    );
                    got.push(slice.torques(&s).propeller_nm);
                    // the slice is built at |α| and answers ±α with it
                    let at = AngleState {
                        alpha_rad: alpha.abs(),
                        ..s
                    };
                    want.push(net.evaluate(&at).unwrap().torques.propeller_nm);
                }
            }
            let peak = want.iter().fold(1e-30f64, |m, x| m.max(x.abs()));
            for (idx, (a, b)) in got.iter().zip(&want).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-8 * peak,
                    "N = {n}, alpha {alpha_deg}, node {idx}: {a} vs {b}"
                );
            }
        }
    }
}
