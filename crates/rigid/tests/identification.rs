//! Identification of the bushing friction coefficient from the paper's speed loss (about
//! 100 r/min at α = 30°, Table V). The design file's μ is identified with the network's whole
//! field load (the workspace test `tests/bushing.rs`); here, with the FEM fit, whose fork torque
//! is about a fifth of the network's, the bisection still reaches the target loss, and needs a
//! larger μ than the file's for it (less moment on the journal, so more μ for the same friction).
use crate::common::{design, RPM};
use rmct_rigid::{identify_bushing_friction, RigidOptions};

#[test]
fn fem_fit_identification_reaches_the_100_rpm_loss_with_a_larger_mu() {
    let d = design();
    let id = identify_bushing_friction(
        &d,
        &d.fem_fit_law(),
        30f64.to_radians(),
        6.44,
        100.0 / RPM,
        0.01,
        RigidOptions::default(),
    )
    .unwrap();
    assert!((id.loss_rad_per_s * RPM - 100.0).abs() < 1.0);
    assert!(
        id.friction_coefficient > 1.5 * d.bushing.friction_coefficient.value,
        "identified {} vs file {}",
        id.friction_coefficient,
        d.bushing.friction_coefficient.value
    );
    // without the load term the rigid model loses far less (projection and ripple only)
    assert!(id.loss_without_load_friction_rad_per_s * RPM < 20.0);
}
