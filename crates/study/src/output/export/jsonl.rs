//! One result row as a JSON object on one line:
//! `{"point":0,"params":{…},"metrics":{…},"error":null}`, keys in column order, undefined
//! metrics as `null`. Written by serde_json; floats in the shortest round-trip form of
//! [`fmt_f64`] (the CSV's), so a value has the same digits in both files.

use super::rows::fmt_f64;
use crate::evaluate::PointResult;
use crate::spec::study::Study;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

/// serde_json's compact formatter with [`fmt_f64`] for floats (non-finite ones are written
/// as `null` by serde_json before they reach it).
struct ShortestFloats;

impl serde_json::ser::Formatter for ShortestFloats {
    fn write_f64<W: ?Sized + std::io::Write>(&mut self, w: &mut W, x: f64) -> std::io::Result<()> {
        w.write_all(fmt_f64(x).as_bytes())
    }
}

/// A parameter cell as JSON: integers, floats, strings and booleans as themselves, any other
/// TOML value as the string of its TOML text.
struct Cell<'a>(&'a toml::Value);

impl Serialize for Cell<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            toml::Value::Integer(i) => s.serialize_i64(*i),
            toml::Value::Float(f) => s.serialize_f64(*f),
            toml::Value::String(t) => s.serialize_str(t),
            toml::Value::Boolean(b) => s.serialize_bool(*b),
            other => s.serialize_str(&other.to_string()),
        }
    }
}

/// Keys and values in column order.
struct Ordered<I>(std::cell::Cell<Option<I>>);

impl<K: Serialize, V: Serialize, I: Iterator<Item = (K, V)>> Serialize for Ordered<I> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(None)?;
        for (k, v) in self.0.take().into_iter().flatten() {
            map.serialize_entry(&k, &v)?;
        }
        map.end()
    }
}

fn ordered<K, V, I: Iterator<Item = (K, V)>>(it: I) -> Ordered<I> {
    Ordered(std::cell::Cell::new(Some(it)))
}

#[derive(Serialize)]
struct Line<'a, P: Serialize, M: Serialize> {
    point: usize,
    params: P,
    metrics: M,
    error: Option<&'a str>,
    /// Only when there is one, so that other rows keep their bytes.
    #[serde(skip_serializing_if = "Option::is_none")]
    note: Option<&'a str>,
}

/// The row as one JSON line (with the newline).
pub fn json_line(study: &Study, row: &PointResult) -> String {
    let line = Line {
        point: row.point,
        params: ordered(study.columns.iter().zip(row.values.iter().map(Cell))),
        metrics: ordered(
            study
                .metrics
                .iter()
                .map(|m| m.name())
                .zip(row.metrics.iter()),
        ),
        error: row.error.as_deref(),
        note: row.note.as_deref(),
    };
    let mut out = Vec::with_capacity(256);
    let mut ser = serde_json::Serializer::with_formatter(&mut out, ShortestFloats);
    line.serialize(&mut ser)
        .expect("a row serializes: string keys, plain values");
    out.push(b'\n');
    String::from_utf8(out).expect("serde_json writes UTF-8")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_the_csv_digits_and_non_finite_is_null() {
        let mut out = Vec::new();
        let mut ser = serde_json::Serializer::with_formatter(&mut out, ShortestFloats);
        let v = ordered(
            [
                ("a", 1e-5),
                ("b", 0.1 + 0.2),
                ("c", f64::NAN),
                ("d", 3.0),
                ("e", 1e300),
            ]
            .into_iter(),
        );
        v.serialize(&mut ser).unwrap();
        let text = String::from_utf8(out).unwrap();
        let want = format!(
            "{{\"a\":{},\"b\":{},\"c\":null,\"d\":3,\"e\":{}}}",
            fmt_f64(1e-5),
            fmt_f64(0.1 + 0.2),
            fmt_f64(1e300)
        );
        assert_eq!(text, want);
        // and it is JSON
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["b"].as_f64(), Some(0.1 + 0.2));
    }
}
