//! A numeric design value with an optional record of where it comes from.
//!
//! In a design file a value is either a plain number (`resistance_ohm = 1.53`) or a table carrying
//! its origin (`resistance_ohm = { value = 1.53, source = "identified from Fig. 10" }`).

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// A design value [SI unit named by the field] and its origin.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The value, in the unit named by the field.
    pub value: f64,
    /// Where the value comes from (measured, paper equation, identified, estimated).
    pub source: Option<String>,
}

impl Param {
    /// A value without a recorded source.
    pub fn new(value: f64) -> Self {
        Self {
            value,
            source: None,
        }
    }

    /// A value with its source.
    pub fn sourced(value: f64, source: &str) -> Self {
        Self {
            value,
            source: Some(source.to_string()),
        }
    }
}

impl From<f64> for Param {
    fn from(value: f64) -> Self {
        Self::new(value)
    }
}

impl std::ops::Deref for Param {
    type Target = f64;
    fn deref(&self) -> &f64 {
        &self.value
    }
}

impl Serialize for Param {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match &self.source {
            None => s.serialize_f64(self.value),
            Some(src) => {
                let mut m = s.serialize_map(Some(2))?;
                m.serialize_entry("value", &self.value)?;
                m.serialize_entry("source", src)?;
                m.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for Param {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Param;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a table { value = <number>, source = \"...\" }")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Param, E> {
                Ok(Param::new(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Param, E> {
                Ok(Param::new(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Param, E> {
                Ok(Param::new(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Param, A::Error> {
                let (mut value, mut source) = (None, None);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "value" => value = Some(map.next_value::<f64>()?),
                        "source" => source = Some(map.next_value::<String>()?),
                        other => return Err(de::Error::unknown_field(other, &["value", "source"])),
                    }
                }
                let value = value.ok_or_else(|| de::Error::missing_field("value"))?;
                Ok(Param { value, source })
            }
        }
        d.deserialize_any(V)
    }
}
