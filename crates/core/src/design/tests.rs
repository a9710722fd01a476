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

/// Every numeric key of the resolved prototype (defaults filled in), with its dotted name.
fn numeric_keys() -> Vec<String> {
    fn walk(prefix: &str, t: &toml::Table, out: &mut Vec<String>) {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Float(_) | toml::Value::Integer(_) => out.push(key),
                toml::Value::Table(inner) if inner.contains_key("value") => out.push(key),
                toml::Value::Table(inner) => walk(&key, inner, out),
                _ => {}
            }
        }
    }
    let d = Design::from_toml_str(PROTO).unwrap();
    let toml::Value::Table(t) = toml::Value::try_from(&d).unwrap() else {
        panic!("a design serialises to a table")
    };
    let mut out = Vec::new();
    walk("", &t, &mut out);
    out
}

#[test]
fn every_physical_value_has_a_finite_range() {
    let keys = numeric_keys();
    assert!(keys.len() > 40, "{keys:?}");
    // Values the file may omit (defaults) are added under their table by the override.
    for key in &keys {
        for v in [1e308, -1e308, 1e30, -1e30] {
            let e = Design::from_toml_str_with(PROTO, &[(key.clone(), toml::Value::Float(v))])
                .expect_err(&format!("{key} = {v} must be refused"));
            assert!(e.to_string().contains(key.as_str()), "{key} = {v}: {e}");
        }
    }
}

#[test]
fn an_overridden_value_cites_the_override_not_a_line() {
    let o = parse_override("motor.resistance_ohm=1e308").unwrap();
    let e = Design::from_toml_str_with(PROTO, &[o]).unwrap_err();
    assert!(e.is_override(), "{e}");
    assert_eq!(e.line(), None, "{e}");
    assert!(
        e.to_string().starts_with("override `motor.resistance_ohm`"),
        "{e}"
    );
    // the same value in the file is reported at its line
    let src = PROTO.replace("value = 1.5293582663", "value = 1e308");
    let e = Design::from_toml_str(&src).unwrap_err();
    assert!(!e.is_override());
    let line = PROTO
        .lines()
        .position(|l| l.starts_with("resistance_ohm"))
        .unwrap()
        + 1;
    assert_eq!(e.line(), Some(line), "{e}");
}

#[test]
fn magnetic_geometry_ranges() {
    let refused = |set: &str, key: &str, why: &str| {
        let e = Design::from_toml_str_with(PROTO, &[parse_override(set).unwrap()]).unwrap_err();
        let s = e.to_string();
        assert!(s.contains(key) && s.contains(why), "{set}: {s}");
    };
    let accepted = |set: &str| {
        Design::from_toml_str_with(PROTO, &[parse_override(set).unwrap()])
            .unwrap_or_else(|e| panic!("{set}: {e}"));
    };
    refused(
        "magnetics.air_gap_mm=1e-12",
        "magnetics.air_gap_mm",
        "sphere_radius_mm",
    );
    refused(
        "magnetics.air_gap_mm=1e9",
        "magnetics.air_gap_mm",
        "sphere_radius_mm",
    );
    accepted("magnetics.air_gap_mm=0.1");
    accepted("magnetics.air_gap_mm=10");
    refused(
        "magnetics.flux_leakage_factor=1e3",
        "flux_leakage_factor",
        "leakage",
    );
    accepted("magnetics.flux_leakage_factor=1");
    refused(
        "magnetics.remanence_t=3",
        "magnetics.remanence_t",
        "permanent magnet",
    );
    // limbs wider than the pole face are physically valid (they reach over the magnets); only
    // limbs as wide as the pitch, which would touch their neighbours, are refused
    let d = Design::from_toml_str(PROTO).unwrap();
    let face = d
        .magnetics
        .as_ref()
        .unwrap()
        .pole_face_span_rad()
        .to_degrees();
    accepted(&format!("magnetics.limb_span_deg={}", face + 1.0));
    accepted("magnetics.limb_span_deg=89.999");
    refused(
        "magnetics.limb_span_deg=90",
        "magnetics.limb_span_deg",
        "wider than the pitch",
    );
}
