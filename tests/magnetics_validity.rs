//! The fast network's range of `magnetics.limb_span_deg` (docs/design-file.md): up to the
//! pole-face span its stiffness at alignment is never negative (the aligned state is stable, or
//! neutral in the dead band of narrow limbs); beyond it, where the limb tip overhangs the magnets,
//! its flux tubes give a stiffness that falls and turns negative (89.999° at N = 4). Those designs
//! are valid (limbs narrower than the pitch): the network refuses them with
//! `Error::OutsideNetwork`, and the studies evaluate them at the mesh level.

use rmct_core::{AngleState, Design};
use rmct_magnet::{Geometry, ReluctanceNetwork};

const PROTO: &str = include_str!("../geometry/chocron2014.toml");

/// Stiffness at alignment, α = 0: ∂T_h/∂δ by central difference over ±0.5° of twist [N·m/rad].
fn stiffness(g: &Geometry) -> f64 {
    let net = ReluctanceNetwork::from_geometry(g.clone());
    let h = 0.5_f64.to_radians();
    let t = |d: f64| {
        net.evaluate(&AngleState::from_twist(d, 0.0, 0.0))
            .unwrap()
            .torques
            .propeller_nm
    };
    (t(h) - t(-h)) / (2.0 * h)
}

#[test]
fn stiffness_at_alignment_is_never_negative_up_to_the_pole_face_span_only() {
    let d = Design::from_toml_str(PROTO).unwrap();
    let m = d.magnetics.as_ref().unwrap();
    let face_deg = m.pole_face_span_rad().to_degrees();
    let base = Geometry::from_design(m).unwrap();
    let with_span = |deg: f64| Geometry {
        limb_span_rad: deg.to_radians(),
        ..base.clone()
    };
    let mut rows = Vec::new();
    for deg in [
        10.0,
        30.0,
        50.0,
        60.0,
        face_deg - 1e-6,
        75.0,
        80.0,
        85.0,
        89.999,
    ] {
        rows.push((deg, stiffness(&with_span(deg))));
    }
    eprintln!("limb span [deg] vs stiffness [N.m/rad]: {rows:?}");
    // Valid spans never give a negative stiffness (beyond numerical zero): narrow limbs deep
    // inside the pole face give a dead band (no torque until an edge nears a pole-face edge),
    // wider ones a clear positive stiffness, largest at the pole-face span.
    let k_face = rows[4].1;
    for &(deg, k) in &rows {
        if deg <= face_deg {
            assert!(
                k > -1e-6,
                "span {deg}: stiffness {k} < 0 within the valid range"
            );
            assert!(
                k <= k_face + 1e-9,
                "span {deg}: {k} > {k_face} at the pole-face span"
            );
        }
        if (50.0..=face_deg).contains(&deg) {
            assert!(k > 0.1, "span {deg}: stiffness {k}");
        }
    }
    // Beyond it the limb overhangs the magnets: the stiffness falls, and at the pitch it is
    // negative (the aligned state is unstable).
    assert!(rows[5].1 < k_face && rows[6].1 < rows[5].1, "{rows:?}");
    let at_pitch = rows.last().unwrap().1;
    assert!(at_pitch < 0.0, "89.999 deg: stiffness {at_pitch}");
    // the design is valid; the network refuses what it cannot represent instead of giving that
    // stiffness, from just beyond the pole-face span
    for deg in [face_deg + 1e-3, 89.999] {
        let o =
            rmct_core::design::parse_override(&format!("magnetics.limb_span_deg={deg}")).unwrap();
        let wide = Design::from_toml_str_with(PROTO, &[o]).unwrap();
        assert!(
            matches!(
                ReluctanceNetwork::from_design(&wide),
                Err(rmct_magnet::Error::OutsideNetwork { .. })
            ),
            "{deg}"
        );
    }
    let o =
        rmct_core::design::parse_override(&format!("magnetics.limb_span_deg={}", face_deg - 1e-6))
            .unwrap();
    assert!(
        ReluctanceNetwork::from_design(&Design::from_toml_str_with(PROTO, &[o]).unwrap()).is_ok()
    );
}
