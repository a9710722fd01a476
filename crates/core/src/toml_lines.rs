//! Locating a dotted key in TOML text, for error messages that name the line.
//!
//! A leaf module (it uses nothing of the crate), so that [`crate::error`] and [`crate::design`]
//! both depend on it and not on each other.

/// 1-based line of the dotted key `key` (e.g. `motor.inertia_kg_m2`) in `source`, from the
/// spans of toml's own parser ([`toml::de::DeTable`]): the line where the deepest part of the
/// key that exists is written (its `[table]` header, its `name =` assignment, a dotted `a.b =`
/// assignment or a key of an inline `{ value = … }` table; a quoted key may hold dots). A source
/// with syntax errors is parsed with recovery, so the keys before the error are found.
pub fn line_of_key(source: &str, key: &str) -> Option<usize> {
    let (root, _errors) = toml::de::DeTable::parse_recoverable(source);
    let parts: Vec<&str> = key.split('.').collect();
    let mut table = root.get_ref();
    let mut best = None;
    let mut i = 0;
    while i < parts.len() {
        // the longest run of parts that is one key: a quoted key may hold dots
        // (`"fem_fit.amplitude_nm" = …` under `[sweep]`)
        let Some((j, k, v)) = (i + 1..=parts.len()).rev().find_map(|j| {
            let name = parts[i..j].join(".");
            table
                .iter()
                .find(|(k, _)| k.get_ref().as_ref() == name)
                .map(|(k, v)| (j, k, v))
        }) else {
            break;
        };
        best = Some(line_of_offset(source, k.span().start));
        match v.get_ref() {
            toml::de::DeValue::Table(t) => table = t,
            _ => break,
        }
        i = j;
    }
    best
}

/// 1-based line of a byte offset.
pub fn line_of_offset(source: &str, offset: usize) -> usize {
    source[..offset.min(source.len())]
        .bytes()
        .filter(|&b| b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_keys_under_headers() {
        let src = "name = \"x\"\n[motor]\n# c\nresistance_ohm = 1\ninertia_kg_m2 = { value = 1 }\n[fork]\ninertia_y_kg_m2 = 2\n";
        assert_eq!(line_of_key(src, "motor.inertia_kg_m2"), Some(5));
        assert_eq!(line_of_key(src, "fork.inertia_y_kg_m2"), Some(7));
        assert_eq!(line_of_key(src, "fork"), Some(6));
        assert_eq!(line_of_key(src, "name"), Some(1));
        assert_eq!(line_of_key(src, "motor.missing"), Some(2));
        assert_eq!(line_of_key(src, "nothing.here"), None);
        // dotted assignments, the value key of an inline table, a header after a dotted table
        let src = "a.b = 1\n[m]\nx = { value = 2,\n  source = \"s\" }\n";
        assert_eq!(line_of_key(src, "a.b"), Some(1));
        assert_eq!(line_of_key(src, "m.x.source"), Some(4));
        // a quoted key holding a dot
        let src = "[sweep]\n\"fem_fit.amplitude_nm\" = { steps = 3 }\n";
        assert_eq!(
            line_of_key(src, "sweep.fem_fit.amplitude_nm.steps"),
            Some(2)
        );
        // a source with a syntax error further down: the keys above it are found
        let src = "[motor]\nresistance_ohm = 1\n[fork\n";
        assert_eq!(line_of_key(src, "motor.resistance_ohm"), Some(2));
    }
}
