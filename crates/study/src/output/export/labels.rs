//! Readable names of result columns for `summary.md` and the plots: the unit from the name's
//! SI suffix (`stiffness_nm_per_rad` → `stiffness [N·m/rad]`), numbers to 4 significant digits,
//! and the columns that tell design points apart.

use super::table::ResultsTable;

/// Name suffixes and their units, longest first (the project's naming rule: a unit suffix on
/// every quantity).
const UNITS: [(&str, &str); 24] = [
    ("_nm_s2_per_rad2", "N·m·s²/rad²"),
    ("_nm_s_per_rad", "N·m·s/rad"),
    ("_deg_per_s2", "deg/s²"),
    ("_pct_per_k", "%/K"),
    ("_kg_per_m3", "kg/m³"),
    ("_nm_per_rad", "N·m/rad"),
    ("_rad_per_s", "rad/s"),
    ("_kg_m2", "kg·m²"),
    ("_ohm", "Ω"),
    ("_rpm", "r/min"),
    ("_deg", "deg"),
    ("_pct", "%"),
    ("_nm", "N·m"),
    ("_hz", "Hz"),
    ("_mm", "mm"),
    ("_kg", "kg"),
    ("_m", "m"),
    ("_t", "T"),
    ("_n", "N"),
    ("_v", "V"),
    ("_s", "s"),
    ("_a", "A"),
    ("_w", "W"),
    ("_c", "°C"),
];

/// (the name without its unit suffix and without a `section.` prefix, the unit) of column
/// `name`: `magnetics.air_gap_mm` → (`air_gap`, `Some("mm")`), `slip_margin` → (`slip_margin`,
/// `None`).
pub fn split(name: &str) -> (&str, Option<&'static str>) {
    let short = name.rsplit('.').next().unwrap_or(name);
    for (suffix, unit) in UNITS {
        if let Some(stem) = short.strip_suffix(suffix) {
            if !stem.is_empty() {
                return (stem, Some(unit));
            }
        }
    }
    (short, None)
}

/// An axis or header label: `stiffness [N·m/rad]`, `pole_count`.
pub fn label(name: &str) -> String {
    match split(name) {
        (stem, Some(unit)) => format!("{stem} [{unit}]"),
        (stem, None) => stem.to_string(),
    }
}

/// `name = value unit` for a legend or a design's name: `pole_count = 6`, `alpha = 30 deg`.
pub fn assignment(name: &str, cell: &str) -> String {
    let v = sig4(cell);
    match split(name) {
        (stem, Some(unit)) => format!("{stem} = {v} {unit}"),
        (stem, None) => format!("{stem} = {v}"),
    }
}

/// A number cell to 4 significant digits (integers and non-numbers as written): `0.1738`,
/// `36.67`, `1.234e-5`, `4`.
pub fn sig4(cell: &str) -> String {
    let Ok(v) = cell.parse::<f64>() else {
        return cell.to_string();
    };
    if !v.is_finite() || v == 0.0 || (v.fract() == 0.0 && v.abs() < 1e6) {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if (-3..5).contains(&e) {
        let decimals = (3 - e).max(0) as usize;
        let s = format!("{v:.decimals$}");
        // rounding up can add a digit (9.9996 → 10.000): one decimal fewer
        if s.trim_start_matches('-')
            .replace('.', "")
            .trim_start_matches('0')
            .len()
            > 4
            && decimals > 0
        {
            format!("{v:.prec$}", prec = decimals - 1)
        } else {
            s
        }
    } else {
        format!("{v:.3e}")
    }
}

/// A parameter cell (an input, exact as written): as written when it has at most 4
/// significant digits (`6.44`, not `6.440`), else [`sig4`] (`36.666667` → `36.67`).
pub fn param4(cell: &str) -> String {
    let digits = cell
        .split(['e', 'E'])
        .next()
        .unwrap_or("")
        .chars()
        .filter(char::is_ascii_digit)
        .collect::<String>();
    if cell.parse::<f64>().is_ok()
        && digits.trim_start_matches('0').trim_end_matches('0').len() <= 4
    {
        cell.to_string()
    } else {
        sig4(cell)
    }
}

/// The parameter columns that vary over the table's rows and are not a function of an earlier
/// one (a zipped sweep's companions, such as the limb span that follows the pole count): the
/// columns that name a design point.
pub fn distinguishing_columns(t: &ResultsTable) -> Vec<usize> {
    let params = t.param_columns();
    let mut keep: Vec<usize> = Vec::new();
    for &c in &params {
        let varies = t
            .rows
            .iter()
            .any(|r| r.get(c) != t.rows.first().and_then(|f| f.get(c)));
        if varies && !keep.iter().any(|&k| is_function_of(t, c, k)) {
            keep.push(c);
        }
    }
    keep
}

/// Whether column `c`'s cell is the same on every two rows that agree on column `of`.
pub fn is_function_of(t: &ResultsTable, c: usize, of: usize) -> bool {
    let mut seen: Vec<(&str, &str)> = Vec::new();
    for r in &t.rows {
        let (k, v) = (r.get(of).map_or("", |s| s), r.get(c).map_or("", |s| s));
        match seen.iter().find(|p| p.0 == k) {
            Some(p) if p.1 != v => return false,
            Some(_) => {}
            None => seen.push((k, v)),
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_and_significant_digits() {
        assert_eq!(label("stiffness_nm_per_rad"), "stiffness [N·m/rad]");
        assert_eq!(label("magnetics.air_gap_mm"), "air_gap [mm]");
        assert_eq!(label("operating.alpha_deg"), "alpha [deg]");
        assert_eq!(label("magnetics.pole_count"), "pole_count");
        assert_eq!(label("slip_margin"), "slip_margin");
        assert_eq!(label("steel_max_b_t"), "steel_max_b [T]");
        assert_eq!(sig4("0.17376191498390753"), "0.1738");
        assert_eq!(sig4("36.666667"), "36.67");
        assert_eq!(sig4("1.0151860326225475"), "1.015");
        assert_eq!(sig4("9.99996"), "10.00");
        assert_eq!(sig4("-0.000012346"), "-1.235e-5");
        assert_eq!(sig4("6"), "6");
        assert_eq!(sig4("0"), "0");
        assert_eq!(sig4("1234.56"), "1235");
        assert_eq!(assignment("operating.alpha_deg", "30"), "alpha = 30 deg");
        assert_eq!(param4("6.44"), "6.44");
        assert_eq!(param4("36.666667"), "36.67");
        assert_eq!(param4("0.8"), "0.8");
    }
}
