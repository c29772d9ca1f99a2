//! Which version of gaitmap's file formats a file is written in: the `schema_version` of a
//! sweep folder's `sweep.toml` and of a run's `meta.json` and `done.json`.
//!
//! Files written before the field existed have none and are read as they always were (the
//! format of version 1 is theirs with the field added). A file of a newer version than this
//! build knows is refused with one line naming the file and both versions, before the rest
//! of it is parsed: a newer format may have fields this build would misread, and a run
//! folder of it must never be taken for a damaged one and redone. What the files hold is
//! [`crate::logs`]' and [`crate::config`]'s business; this module only reads the version.

use std::path::{Path, PathBuf};

use serde::Deserialize;

/// The version of the file formats this build writes, and the newest it reads.
pub const SCHEMA_VERSION: u32 = 1;

/// The key of the version in every file that carries it.
pub const KEY: &str = "schema_version";

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SchemaError {
    #[error(
        "{} has schema_version {found}, newer than the {SCHEMA_VERSION} this gaitmap ({}) reads: use a newer gaitmap",
        path.display(), env!("CARGO_PKG_VERSION")
    )]
    Newer { path: PathBuf, found: u64 },
    #[error(
        "{} has schema_version {value}: it must be a whole number from 1 (this gaitmap writes {SCHEMA_VERSION})",
        path.display()
    )]
    Invalid { path: PathBuf, value: String },
}

/// The only field a version check reads; the others are skipped unparsed.
#[derive(Deserialize)]
struct Versioned<V> {
    schema_version: Option<V>,
}

/// The `schema_version` of the JSON text of `path`, checked: None for a file written
/// before the field existed, or one that is not JSON at all (its reader says why).
pub fn check_json(text: &str, path: &Path) -> Result<Option<u32>, SchemaError> {
    let Ok(v) = serde_json::from_str::<Versioned<serde_json::Value>>(text) else {
        return Ok(None);
    };
    let value = v.schema_version.map(|v| (v.as_u64(), v.to_string()));
    check(value, path)
}

/// The `schema_version` of the TOML text of `path`, checked (see [`check_json`]).
pub fn check_toml(text: &str, path: &Path) -> Result<Option<u32>, SchemaError> {
    let Ok(v) = toml::from_str::<Versioned<toml::Value>>(text) else {
        return Ok(None);
    };
    let value = v.schema_version.map(|v| {
        let number = v.as_integer().and_then(|n| u64::try_from(n).ok());
        (number, v.to_string())
    });
    check(value, path)
}

/// A version read as a whole number (None when it is not one) and as written.
fn check(value: Option<(Option<u64>, String)>, path: &Path) -> Result<Option<u32>, SchemaError> {
    let Some((number, written)) = value else {
        return Ok(None);
    };
    match number {
        Some(n) if n > u64::from(SCHEMA_VERSION) => Err(SchemaError::Newer {
            path: path.to_path_buf(),
            found: n,
        }),
        Some(n) if n >= 1 => Ok(u32::try_from(n).ok()),
        _ => Err(SchemaError::Invalid {
            path: path.to_path_buf(),
            value: written,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absent_known_newer_and_bad_versions() {
        let p = Path::new("runs/x/done.json");
        assert_eq!(check_json(r#"{"run": {}}"#, p), Ok(None));
        assert_eq!(
            check_json(r#"{"schema_version": 1, "x": 2}"#, p),
            Ok(Some(1))
        );
        // Not JSON: the reader of the file says what is wrong with it.
        assert_eq!(check_json("{", p), Ok(None));
        let newer = check_json(r#"{"schema_version": 7, "unknown": []}"#, p).unwrap_err();
        assert_eq!(
            newer.to_string(),
            format!(
                "runs/x/done.json has schema_version 7, newer than the 1 this gaitmap ({}) reads: \
                 use a newer gaitmap",
                env!("CARGO_PKG_VERSION")
            )
        );
        for bad in ["0", "-1", "1.5", "\"1\""] {
            let e = check_json(&format!(r#"{{"schema_version": {bad}}}"#), p).unwrap_err();
            assert!(matches!(e, SchemaError::Invalid { .. }), "{bad}: {e}");
        }
        let t = Path::new("sweep.toml");
        assert_eq!(check_toml("[sweep]\nruns = 1\n", t), Ok(None));
        assert_eq!(check_toml("schema_version = 1\n[sweep]\n", t), Ok(Some(1)));
        assert!(matches!(
            check_toml("schema_version = 2\n[sweep]\nnew_key = 1\n", t),
            Err(SchemaError::Newer { found: 2, .. })
        ));
        assert!(matches!(
            check_toml("schema_version = \"one\"\n", t),
            Err(SchemaError::Invalid { .. })
        ));
    }
}
