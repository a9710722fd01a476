//! Design files: the bundled prototype loads; bad input gives one clear error with key and line.
use super::*;

const PROTO: &str = include_str!("../../../../geometry/chocron2014.toml");

#[test]
fn prototype_loads_and_carries_sources() {
    let d = Design::from_toml_str(PROTO).unwrap();
    assert_eq!(d.fem_fit.pole_count, 4);
    assert!(d
        .sources()
        .iter()
        .any(|(k, _, s)| k == "propeller.inertia_z_kg_m2" && s.contains("eq. 19")));
    // I_z3 from eq. 19 with the small-signal stiffness of the FEM fit: f_n = sqrt(K/I)/2pi = 32.9 Hz
    let k =
        crate::CouplingLaw::stiffness_nm_per_rad(&d.fem_fit_law(), &crate::AngleState::default());
    let f = (k / d.propeller.inertia_z_kg_m2.value).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((f - 32.9).abs() < 0.01, "{f}");
}

#[test]
fn unknown_key_names_line() {
    let src = PROTO.replace("inductance_h =", "inductanse_h =");
    let e = Design::from_toml_str(&src).unwrap_err();
    let line = PROTO
        .lines()
        .position(|l| l.starts_with("inductance_h"))
        .unwrap()
        + 1;
    assert_eq!(e.line(), Some(line), "{e}");
    assert!(e.to_string().contains("inductanse_h"), "{e}");
}

#[test]
fn syntax_error_names_line() {
    let src = PROTO.replace("pole_count = 4", "pole_count = = 4");
    let e = Design::from_toml_str(&src).unwrap_err();
    let line = PROTO
        .lines()
        .position(|l| l.starts_with("pole_count"))
        .unwrap()
        + 1;
    assert_eq!(e.line(), Some(line), "{e}");
}

#[test]
fn negative_inertia_and_nan_are_rejected_with_key_and_line() {
    // negate the motor inertia, whatever its identified value
    let src = PROTO.replacen(
        "\ninertia_kg_m2 = { value = ",
        "\ninertia_kg_m2 = { value = -",
        1,
    );
    let e = Design::from_toml_str(&src).unwrap_err();
    assert!(e.to_string().contains("motor.inertia_kg_m2"), "{e}");
    let line = PROTO
        .lines()
        .position(|l| l.starts_with("inertia_kg_m2"))
        .unwrap()
        + 1;
    assert_eq!(e.line(), Some(line));
    let src = PROTO.replace(
        "value = 1.0e-3, source = \"assumed: L/R",
        "value = nan, source = \"assumed: L/R",
    );
    let e = Design::from_toml_str(&src).unwrap_err();
    assert!(
        e.to_string().contains("motor.inductance_h") && e.to_string().contains("finite"),
        "{e}"
    );
}

#[test]
fn overrides_replace_sourced_values_and_reject_unknown_keys() {
    let (k, v) = parse_override("motor.resistance_ohm=2.5").unwrap();
    let d = Design::from_toml_str_with(PROTO, &[(k, v)]).unwrap();
    assert_eq!(d.motor.resistance_ohm.value, 2.5);
    assert!(d.motor.resistance_ohm.source.is_some());
    let bad = parse_override("motor.resistanse_ohm=2.5").unwrap();
    assert!(Design::from_toml_str_with(PROTO, &[bad]).is_err());
    let bad = parse_override("nosuch.table=1").unwrap();
    assert!(Design::from_toml_str_with(PROTO, &[bad]).is_err());
    let odd = parse_override("fem_fit.pole_count=5").unwrap();
    assert!(Design::from_toml_str_with(PROTO, &[odd])
        .unwrap_err()
        .to_string()
        .contains("even"));
}
