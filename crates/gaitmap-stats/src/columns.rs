//! Reading CSV rows by column name: which columns a row type requires, which it may
//! lack, and why a row does not read, in words for people. Every typed CSV file of
//! gaitmap (its logs and `effects.csv`) and every table of runs is read this way.

use serde::{Deserialize, Serialize};

/// Why a CSV row does not deserialise, in words for people: its line and, by header
/// name, the column and the value that is wrong, or the column the header lacks.
pub fn row_error(
    e: &csv::Error,
    headers: &csv::StringRecord,
    record: &csv::StringRecord,
) -> String {
    let line = e
        .position()
        .or(record.position())
        .map_or(0, csv::Position::line);
    match e.kind() {
        csv::ErrorKind::Deserialize { err, .. } => match err.field() {
            Some(i) => format!(
                "line {line}: {} `{}` is not valid ({})",
                headers.get(i as usize).unwrap_or("?"),
                record.get(i as usize).unwrap_or(""),
                err.kind()
            ),
            // Missing columns are found from the header before any row is read
            // ([`missing_columns`]); what is left has no field to name.
            None => format!("line {line}: {}", err.kind()),
        },
        _ => format!("line {line}: {e}"),
    }
}

/// A CSV row type read by column name: which of its columns a file may lack (the fields
/// serde fills in when absent: `#[serde(default)]` and `Option`s). The other columns are
/// required, and a file's header is checked for them before any row is read
/// ([`missing_columns`]); a unit test checks each list against serde's own behaviour.
pub trait Columns: for<'de> Deserialize<'de> {
    const OPTIONAL: &'static [&'static str];
}

/// The required columns of `T` that `headers` lacks, as one message (e.g. "it has no
/// columns `x`, `y`"), or None when none is missing.
pub fn missing_columns<T: Columns>(headers: &csv::StringRecord) -> Option<String> {
    let missing: Vec<String> = field_names::<T>()
        .into_iter()
        .filter(|c| !T::OPTIONAL.contains(&c.as_str()) && !headers.iter().any(|h| h == c))
        .map(|c| format!("`{c}`"))
        .collect();
    match missing.len() {
        0 => None,
        1 => Some(format!("it has no column {}", missing[0])),
        _ => Some(format!("it has no columns {}", missing.join(", "))),
    }
}

/// The columns of `T` that serde lets a file lack: for each column, `sample` written as
/// CSV without it and read back. For the tests of [`Columns::OPTIONAL`].
/// (For the tests of row types.)
pub fn optional_by_serde<T: Columns + Serialize>(sample: &T) -> Vec<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(sample).unwrap();
    let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let headers = reader.headers().unwrap().clone();
    let record = reader.records().next().unwrap().unwrap();
    (0..headers.len())
        .filter(|&drop| {
            let keep = |r: &csv::StringRecord| -> csv::StringRecord {
                r.iter()
                    .enumerate()
                    .filter(|&(i, _)| i != drop)
                    .map(|(_, f)| f)
                    .collect()
            };
            keep(&record)
                .deserialize::<T>(Some(&keep(&headers)))
                .is_ok()
        })
        .map(|i| headers[i].to_string())
        .collect()
}

/// The field names of a row type, in order, as serde sees them (its CSV header).
pub fn field_names<T: for<'de> Deserialize<'de>>() -> Vec<String> {
    use serde::de::{self, Visitor};
    struct Names(Vec<String>);
    impl<'de> de::Deserializer<'de> for &mut Names {
        type Error = de::value::Error;
        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
            Err(de::Error::custom("only structs have field names"))
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _name: &'static str,
            fields: &'static [&'static str],
            _visitor: V,
        ) -> Result<V::Value, Self::Error> {
            self.0 = fields
                .iter()
                .map(std::string::ToString::to_string)
                .collect();
            Err(de::Error::custom("names collected"))
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
            identifier ignored_any
        }
    }
    let mut names = Names(Vec::new());
    let _ = T::deserialize(&mut names);
    names.0
}
