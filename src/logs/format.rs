//! How numbers and flags are spelled in gaitmap's CSV files, as serde adapters for the
//! row types: floats in Rust's shortest round-trip form (`0.05`, `3`, never `3.0` or
//! `5e-2`), flags as `1`/`0`, wall-clock seconds to the millisecond. Readers accept what
//! serde's parsers accept (any float syntax; flags also as `true`/`false`).

use serde::{Deserialize, Deserializer, Serializer};

/// An f64 as Rust's `Display` writes it.
pub fn float<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(x)
}

/// An optional f64 as Rust's `Display` writes it, or an empty field.
#[allow(clippy::ref_option)] // serde's serialize_with passes the field by reference
pub(crate) fn option_float<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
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
pub(crate) fn option_millis<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match x {
        Some(x) => s.collect_str(&format_args!("{x:.3}")),
        None => s.serialize_none(),
    }
}

/// A flag as `1` or `0`.
pub fn flag<S: Serializer>(b: &bool, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_u8(u8::from(*b))
}

/// `1`/`0` (or `true`/`false`) as a flag.
pub(crate) fn read_flag<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
    let text = String::deserialize(d)?;
    match text.trim() {
        "1" | "true" => Ok(true),
        "0" | "false" => Ok(false),
        other => Err(serde::de::Error::custom(format!(
            "{other:?} is not a flag (1 or 0)"
        ))),
    }
}
