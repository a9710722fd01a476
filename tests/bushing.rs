//! The journal bushing at A (`[bushing] length_m`, `position_m`, `shaft_length_m`): the design
//! file's μ is the one that explains the paper's speed loss (about 100 r/min at α = 30°,
//! 6.44 V, Table V) with the network's whole field load, the two dynamic models agree on that
//! loss, and nonsense journal geometry is refused with one line naming the file, line and key.

mod common;

use rmct_core::units::rpm_to_rad_per_s;
use rmct_core::{Design, Scenario, Simulator};
use rmct_reduced::{ReducedModel, ReducedOptions};
use rmct_rigid::identify::steady_state;
use rmct_rigid::{identify_bushing_friction, RigidModel, RigidOptions};
use rmct_study::model::models::{build_coupling, CouplingKind};

const DESIGN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/geometry/chocron2014.toml");
const RPM: f64 = 60.0 / std::f64::consts::TAU;

fn design() -> Design {
    Design::from_toml_str(&std::fs::read_to_string(DESIGN).unwrap()).unwrap()
}

/// Re-identifying μ with the network's field load reproduces the file's value (a physical,
/// dry-contact μ), and the loss grows with α (0 at α = 0: the coupling torque lies along z3).
#[test]
fn the_file_mu_explains_the_100_rpm_loss_with_a_physical_coefficient() {
    let d = design();
    let law = build_coupling(&d, CouplingKind::Reluctance).unwrap();
    let id = identify_bushing_friction(
        &d,
        law.as_ref(),
        30f64.to_radians(),
        6.44,
        rpm_to_rad_per_s(100.0),
        0.005,
        RigidOptions::default(),
    )
    .unwrap();
    let mu = d.bushing.friction_coefficient.value;
    assert!(
        (id.friction_coefficient - mu).abs() < 0.02,
        "{} vs {mu}",
        id.friction_coefficient
    );
    assert!((0.05..=0.5).contains(&mu));
    assert!((id.loss_rad_per_s * RPM - 100.0).abs() < 2.0);
    let rigid = RigidModel::new(&d, RigidOptions::default()).unwrap();
    let loss = |a: f64| {
        let s = steady_state(
            &rigid,
            law.as_ref(),
            a.to_radians(),
            6.44,
            id.reference_speed_rad_per_s,
        )
        .unwrap();
        (id.reference_speed_rad_per_s - s.motor_speed_rad_per_s) * RPM
    };
    let (l10, l20) = (loss(10.0), loss(20.0));
    assert!(0.0 < l10 && l10 < l20 && l20 < 100.0, "{l10} {l20}");
}

/// The reduced model with the journal's quasi-static load (`ReducedModel::with_bushing`) loses
/// the rigid model's speed at α = 30° within 5 %.
#[test]
fn reduced_and_rigid_models_agree_on_the_journal_loss() {
    let d = design();
    let law = build_coupling(&d, CouplingKind::Reluctance).unwrap();
    let j = d.bushing.journal().unwrap();
    let reduced = ReducedModel::new(&d, ReducedOptions::default())
        .unwrap()
        .with_bushing(j);
    let mean = |a: f64| {
        let run = reduced.simulate(law.as_ref(), &Scenario::step(6.44, a.to_radians(), 3.0));
        run.unwrap().mean(2.5, 3.0, |s| s.omega_m_rad_per_s)
    };
    let reduced_loss = (mean(0.0) - mean(30.0)) * RPM;
    let rigid = RigidModel::new(&d, RigidOptions::default()).unwrap();
    let w0 = steady_state(&rigid, law.as_ref(), 0.0, 6.44, rpm_to_rad_per_s(885.0)).unwrap();
    let w30 = steady_state(
        &rigid,
        law.as_ref(),
        30f64.to_radians(),
        6.44,
        w0.motor_speed_rad_per_s,
    )
    .unwrap();
    let rigid_loss = (w0.motor_speed_rad_per_s - w30.motor_speed_rad_per_s) * RPM;
    assert!(
        ((reduced_loss - rigid_loss) / rigid_loss).abs() < 0.05,
        "reduced {reduced_loss} vs rigid {rigid_loss} r/min"
    );
}

fn refused(from: &str, to: &str, key: &str) {
    let text = std::fs::read_to_string(DESIGN).unwrap();
    assert!(text.contains(from), "{from}");
    common::check_refuses(&text.replacen(from, to, 1), to, key);
}

#[test]
fn a_sleeve_longer_than_the_shaft_is_refused() {
    refused(
        "length_m = { value = 0.010,",
        "length_m = { value = 0.080,",
        "bushing.length_m",
    );
}

#[test]
fn a_zero_bore_is_refused() {
    refused(
        "radius_m = { value = 3.0e-3,",
        "radius_m = { value = 0.0,",
        "bushing.radius_m",
    );
}
