//! One spelling per enum variant: the serde name is the only table.
//!
//! An enum whose variants are written in files or on the command line (`fem-fit`, `grid`,
//! `stiffness_nm_per_rad`, …) derives `Serialize` and `Deserialize` with its renames, lists its
//! variants once in [`Named::ALL`], and gets [`Named::name`] (the serde name, as a
//! `&'static str`), [`Named::from_name`] (the inverse, through serde) and [`Named::expected`]
//! (`a, b or c`, for error messages) from here. A leaf module: it depends on serde only.

use serde::de::value::{Error as DeError, StrDeserializer};
use serde::de::{DeserializeOwned, IntoDeserializer};
use serde::ser::{self, Impossible, Serialize};
use std::fmt;

/// An enum of unit variants named by serde.
pub trait Named: Copy + Serialize + DeserializeOwned + 'static {
    /// Every variant, in the order used for listing them.
    const ALL: &'static [Self];

    /// The variant's serde name, as written in files and on the command line.
    fn name(&self) -> &'static str {
        variant_name(self)
    }

    /// The variant named `s` (exactly its serde name), if any.
    fn from_name(s: &str) -> Option<Self> {
        let d: StrDeserializer<'_, DeError> = s.into_deserializer();
        Self::deserialize(d).ok()
    }

    /// Every name, for an error message: `a, b or c`.
    fn expected() -> String {
        let names: Vec<&str> = Self::ALL.iter().map(|v| v.name()).collect();
        match names.split_last() {
            None => String::new(),
            Some((last, [])) => last.to_string(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        }
    }
}

/// The serde name of a unit variant (`#[serde(rename…)]` applied).
///
/// # Panics
/// If `v` does not serialise as a unit variant: a programming error of the type, caught by the
/// round-trip test every [`Named`] type has.
pub fn variant_name<T: Serialize + ?Sized>(v: &T) -> &'static str {
    match v.serialize(VariantName) {
        Ok(name) => name,
        Err(e) => panic!("{e}"),
    }
}

/// Not a unit variant.
#[derive(Debug)]
pub struct NotAUnitVariant(String);

impl fmt::Display for NotAUnitVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "not a unit variant: {}", self.0)
    }
}

impl std::error::Error for NotAUnitVariant {}

impl ser::Error for NotAUnitVariant {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        Self(msg.to_string())
    }
}

/// A serializer that accepts only a unit variant and returns its name.
struct VariantName;

fn refuse<T>(what: &str) -> Result<T, NotAUnitVariant> {
    Err(NotAUnitVariant(what.to_string()))
}

impl ser::Serializer for VariantName {
    type Ok = &'static str;
    type Error = NotAUnitVariant;
    type SerializeSeq = Impossible<&'static str, NotAUnitVariant>;
    type SerializeTuple = Impossible<&'static str, NotAUnitVariant>;
    type SerializeTupleStruct = Impossible<&'static str, NotAUnitVariant>;
    type SerializeTupleVariant = Impossible<&'static str, NotAUnitVariant>;
    type SerializeMap = Impossible<&'static str, NotAUnitVariant>;
    type SerializeStruct = Impossible<&'static str, NotAUnitVariant>;
    type SerializeStructVariant = Impossible<&'static str, NotAUnitVariant>;

    fn serialize_unit_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
    ) -> Result<&'static str, NotAUnitVariant> {
        Ok(variant)
    }

    fn serialize_bool(self, _: bool) -> Result<&'static str, NotAUnitVariant> {
        refuse("bool")
    }
    fn serialize_i8(self, _: i8) -> Result<&'static str, NotAUnitVariant> {
        refuse("i8")
    }
    fn serialize_i16(self, _: i16) -> Result<&'static str, NotAUnitVariant> {
        refuse("i16")
    }
    fn serialize_i32(self, _: i32) -> Result<&'static str, NotAUnitVariant> {
        refuse("i32")
    }
    fn serialize_i64(self, _: i64) -> Result<&'static str, NotAUnitVariant> {
        refuse("i64")
    }
    fn serialize_u8(self, _: u8) -> Result<&'static str, NotAUnitVariant> {
        refuse("u8")
    }
    fn serialize_u16(self, _: u16) -> Result<&'static str, NotAUnitVariant> {
        refuse("u16")
    }
    fn serialize_u32(self, _: u32) -> Result<&'static str, NotAUnitVariant> {
        refuse("u32")
    }
    fn serialize_u64(self, _: u64) -> Result<&'static str, NotAUnitVariant> {
        refuse("u64")
    }
    fn serialize_f32(self, _: f32) -> Result<&'static str, NotAUnitVariant> {
        refuse("f32")
    }
    fn serialize_f64(self, _: f64) -> Result<&'static str, NotAUnitVariant> {
        refuse("f64")
    }
    fn serialize_char(self, _: char) -> Result<&'static str, NotAUnitVariant> {
        refuse("char")
    }
    fn serialize_str(self, _: &str) -> Result<&'static str, NotAUnitVariant> {
        refuse("str")
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<&'static str, NotAUnitVariant> {
        refuse("bytes")
    }
    fn serialize_none(self) -> Result<&'static str, NotAUnitVariant> {
        refuse("none")
    }
    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<&'static str, NotAUnitVariant> {
        refuse("some")
    }
    fn serialize_unit(self) -> Result<&'static str, NotAUnitVariant> {
        refuse("unit")
    }
    fn serialize_unit_struct(self, name: &'static str) -> Result<&'static str, NotAUnitVariant> {
        refuse(name)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        _: &T,
    ) -> Result<&'static str, NotAUnitVariant> {
        refuse(name)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: &T,
    ) -> Result<&'static str, NotAUnitVariant> {
        refuse(variant)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, NotAUnitVariant> {
        refuse("seq")
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, NotAUnitVariant> {
        refuse("tuple")
    }
    fn serialize_tuple_struct(
        self,
        name: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, NotAUnitVariant> {
        refuse(name)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, NotAUnitVariant> {
        refuse(variant)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, NotAUnitVariant> {
        refuse("map")
    }
    fn serialize_struct(
        self,
        name: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, NotAUnitVariant> {
        refuse(name)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, NotAUnitVariant> {
        refuse(variant)
    }
}

/// Checks a [`Named`] type: every variant's name reads back to the variant through serde
/// (the name table and the parser agree), names are distinct and non-empty, and
/// [`Named::expected`] lists them all. For the tests of each type; panics with the offender.
pub fn assert_names_round_trip<T: Named + PartialEq + fmt::Debug>() {
    let mut seen = std::collections::BTreeSet::new();
    for v in T::ALL {
        let name = v.name();
        assert!(!name.is_empty(), "{v:?} has an empty name");
        assert!(seen.insert(name), "two variants are named `{name}`");
        assert_eq!(T::from_name(name).as_ref(), Some(v), "`{name}` reads back");
        assert!(
            T::expected().contains(name),
            "{} lacks {name}",
            T::expected()
        );
    }
    assert_eq!(T::from_name("no-such-variant"), None);
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::{Deserialize, Serialize};

    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    #[serde(rename_all = "kebab-case")]
    enum Demo {
        FemFit,
        #[serde(rename = "two_words")]
        TwoWords,
        Plain,
    }

    impl Named for Demo {
        const ALL: &'static [Self] = &[Demo::FemFit, Demo::TwoWords, Demo::Plain];
    }

    #[test]
    fn names_are_the_serde_renames_and_read_back() {
        assert_eq!(Demo::FemFit.name(), "fem-fit");
        assert_eq!(Demo::TwoWords.name(), "two_words");
        assert_eq!(Demo::from_name("plain"), Some(Demo::Plain));
        assert_eq!(Demo::from_name("Plain"), None);
        assert_eq!(Demo::expected(), "fem-fit, two_words or plain");
        assert_names_round_trip::<Demo>();
    }

    #[test]
    fn every_named_enum_of_core_round_trips() {
        assert_names_round_trip::<crate::CouplingKind>();
        assert_names_round_trip::<crate::Projection>();
        assert_names_round_trip::<crate::design::magnetics::SteelModel>();
        // the spellings files already use
        assert_eq!(crate::CouplingKind::FemFit.name(), "fem-fit");
        assert_eq!(crate::Projection::Energy.as_str(), "energy");
        assert_eq!(
            "tabel".parse::<crate::CouplingKind>().unwrap_err(),
            "unknown coupling `tabel` (expected fem-fit, reluctance or table)"
        );
    }

    #[test]
    #[should_panic(expected = "not a unit variant")]
    fn a_value_that_is_no_unit_variant_is_refused() {
        variant_name(&1.5f64);
    }
}
