//! How numbers and flags are spelled in gaitmap's CSV files, as serde adapters for the
//! row types: floats in Rust's shortest round-trip form (`0.05`, `3`, never `3.0` or
//! `5e-2`), flags as `1`/`0`, wall-clock seconds to the millisecond. Readers accept what
//! serde's parsers accept (any float syntax).

use serde::Serializer;

/// An f64 as Rust's `Display` writes it.
pub fn float<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(x)
}

/// An optional f64 as Rust's `Display` writes it, or an empty field.
#[allow(clippy::ref_option)] // serde's serialize_with passes the field by reference
pub fn option_float<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match x {
        Some(x) => s.collect_str(x),
        None => s.serialize_none(),
    }
}

/// A list of f64, each as Rust's `Display` writes it (one field each).
pub fn floats<S: Serializer>(xs: &[f64], s: S) -> Result<S::Ok, S::Error> {
    struct Shown(f64);
    impl serde::Serialize for Shown {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            s.collect_str(&self.0)
        }
    }
    s.collect_seq(xs.iter().map(|&x| Shown(x)))
}

/// Seconds with three decimals (`12.345`), or an empty field.
#[allow(clippy::ref_option)] // serde's serialize_with passes the field by reference
pub fn option_millis<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match x {
        Some(x) => s.collect_str(&format_args!("{x:.3}")),
        None => s.serialize_none(),
    }
}

/// A flag as `1` or `0`.
pub fn flag<S: Serializer>(b: &bool, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_u8(u8::from(*b))
}

/// The CSV header of a row type whose fields may be structs of their own (a row carrying
/// gaitmap's `archive::Measures`, a trace row carrying its sample): the names of `sample`'s
/// scalar fields in order, a nested struct's fields standing in place of the struct. The
/// csv crate writes such rows field by field but cannot name their columns itself.
pub fn column_names<T: serde::Serialize>(sample: &T) -> Vec<&'static str> {
    let mut names = Vec::new();
    sample
        .serialize(Column {
            names: &mut names,
            key: "",
        })
        .expect("a row type serialises");
    names
}

/// Serialises one field: a scalar names its column, a struct recurses into its fields.
struct Column<'a> {
    names: &'a mut Vec<&'static str>,
    key: &'static str,
}

/// Why a row type has no header: it is not made of structs and scalars.
#[derive(Debug)]
struct NotARow(String);

impl std::fmt::Display for NotARow {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NotARow {}

impl serde::ser::Error for NotARow {
    fn custom<M: std::fmt::Display>(message: M) -> Self {
        NotARow(message.to_string())
    }
}

/// The scalar serialisations: each names the field's column.
macro_rules! scalar_columns {
    ($($method:ident: $t:ty),*) => {
        $(fn $method(self, _: $t) -> Result<(), NotARow> {
            self.names.push(self.key);
            Ok(())
        })*
    };
}

impl<'a> Serializer for Column<'a> {
    type Ok = ();
    type Error = NotARow;
    type SerializeSeq = serde::ser::Impossible<(), NotARow>;
    type SerializeTuple = serde::ser::Impossible<(), NotARow>;
    type SerializeTupleStruct = serde::ser::Impossible<(), NotARow>;
    type SerializeTupleVariant = serde::ser::Impossible<(), NotARow>;
    type SerializeMap = serde::ser::Impossible<(), NotARow>;
    type SerializeStruct = Self;
    type SerializeStructVariant = serde::ser::Impossible<(), NotARow>;

    scalar_columns!(
        serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_f32: f32, serialize_f64: f64, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8], serialize_unit_struct: &'static str
    );

    fn serialize_none(self) -> Result<(), NotARow> {
        self.names.push(self.key);
        Ok(())
    }
    fn serialize_some<T: serde::Serialize + ?Sized>(self, value: &T) -> Result<(), NotARow> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), NotARow> {
        self.names.push(self.key);
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<(), NotARow> {
        self.names.push(self.key);
        Ok(())
    }
    fn serialize_newtype_struct<T: serde::Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), NotARow> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: serde::Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), NotARow> {
        Err(NotARow("an enum variant with data".into()))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, NotARow> {
        Err(NotARow(format!("`{}` is a list", self.key)))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, NotARow> {
        Err(NotARow(format!("`{}` is a tuple", self.key)))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, NotARow> {
        Err(NotARow(format!("`{}` is a tuple", self.key)))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, NotARow> {
        Err(NotARow("an enum variant with data".into()))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, NotARow> {
        Err(NotARow(format!("`{}` is a map", self.key)))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, NotARow> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, NotARow> {
        Err(NotARow("an enum variant with data".into()))
    }
}

impl serde::ser::SerializeStruct for Column<'_> {
    type Ok = ();
    type Error = NotARow;
    fn serialize_field<T: serde::Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NotARow> {
        value.serialize(Column {
            names: self.names,
            key,
        })
    }
    fn end(self) -> Result<(), NotARow> {
        Ok(())
    }
}
