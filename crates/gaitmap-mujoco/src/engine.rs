//! Which MuJoCo this build runs on, as runs record it, and the Rust-side differences
//! between the versions gaitmap builds against (the C side's are in `compat.h`).
//!
//! The engine is chosen at build time (`build.rs`): Debian's MuJoCo 2.2.2, the default, or
//! a MuJoCo >= 3 (cfg `mujoco3`, from the PyPI wheel through `scripts/mujoco3`). A run's
//! identity names its engine (gaitmap's `RunSpec::engine`), so runs of two engines
//! never count as one another's.
//!
//! Differences, each with the versions it concerns:
//! - the version number: 2.x and 3.x give `mj_version()` as 222 / 321, 4.x as 4002000
//!   ([`version_triple`]);
//! - the virtual file system: filled in place up to 3.1, by `mj_addBufferVFS` from 3.1.2
//!   on (`compat.h`);
//! - flags such as `jnt_limited`: an `mjtByte` (unsigned char) in 2.x and 3.x, a C `bool`
//!   in 4.x ([`is_set`]);
//! - a connector geom (a segment or arrow of the renderer's decor): `mjv_makeConnector`
//!   with six numbers in 2.x, `mjv_connector` with two points from 3.0 ([`connector`]);
//! - `mjvCamera` gained fields (3.x: `orthographic`): the renderer starts from
//!   `mjv_defaultCamera` and sets its own (`offscreen.rs`);
//! - enum constants: bindgen names them by their C names (`mjGEOM_SPHERE`) on both, as the
//!   enums are declared differently (`build.rs`).

/// The default engine's version: Debian 12's `libmujoco-dev`. Runs made on it leave the
/// engine out of their files, as every run did before there was a second engine.
pub const DEFAULT_VERSION: &str = "2.2.2";

/// This build's engine as a run records it: `None` on the default engine, else
/// `"mujoco X.Y.Z"` (the linked library's version).
pub fn tag() -> Option<String> {
    tag_of(&super::version_string())
}

fn tag_of(version: &str) -> Option<String> {
    (version != DEFAULT_VERSION).then(|| format!("mujoco {version}"))
}

/// An engine tag as people read it: `mujoco 2.2.2` for the default engine's `None`.
pub fn describe(tag: Option<&str>) -> String {
    tag.map_or_else(|| format!("mujoco {DEFAULT_VERSION}"), str::to_string)
}

/// `mj_version()`'s number as (major, minor, patch).
pub fn version_triple(number: i32) -> (i32, i32, i32) {
    if number >= 1_000_000 {
        (number / 1_000_000, number / 1000 % 1000, number % 1000)
    } else {
        (number / 100, number / 10 % 10, number % 10)
    }
}

/// Whether a flag of the model is set, whichever type the version gives it.
pub(super) fn is_set(flag: impl Flag) -> bool {
    flag.set()
}

/// A model flag: an `mjtByte` (MuJoCo 2.x and 3.x) or a C `bool` (4.x).
pub(super) trait Flag {
    fn set(self) -> bool;
}

impl Flag for u8 {
    fn set(self) -> bool {
        self != 0
    }
}

impl Flag for bool {
    fn set(self) -> bool {
        self
    }
}

/// Makes `geom` (initialised) a connector of `kind` and `width` from `from` to `to`.
pub(super) fn connector(
    geom: &mut super::ffi::mjvGeom,
    kind: u32,
    width: f64,
    from: [f64; 3],
    to: [f64; 3],
) {
    // SAFETY: geom is a valid, initialised mjvGeom; the points are 3 numbers each, read
    // before the call returns.
    #[cfg(mujoco3)]
    unsafe {
        super::ffi::mjv_connector(geom, kind as i32, width, from.as_ptr(), to.as_ptr());
    }
    #[cfg(not(mujoco3))]
    unsafe {
        super::ffi::mjv_makeConnector(
            geom,
            kind as i32,
            width,
            from[0],
            from[1],
            from[2],
            to[0],
            to[1],
            to[2],
        );
    }
}

/// Whether this build is against MuJoCo >= 3 (the cfg `build.rs` sets).
pub const MODERN: bool = cfg!(mujoco3);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_engine_is_left_out_and_others_are_named() {
        assert_eq!(tag_of("2.2.2"), None);
        assert_eq!(tag_of("4.2.0").as_deref(), Some("mujoco 4.2.0"));
        assert_eq!(describe(None), "mujoco 2.2.2");
        assert_eq!(describe(Some("mujoco 3.3.1")), "mujoco 3.3.1");
    }

    #[test]
    fn both_numberings_of_the_version() {
        assert_eq!(version_triple(222), (2, 2, 2));
        assert_eq!(version_triple(321), (3, 2, 1));
        assert_eq!(version_triple(4_002_000), (4, 2, 0));
        assert_eq!(version_triple(4_010_003), (4, 10, 3));
    }

    #[test]
    fn the_tag_follows_the_linked_library() {
        let (major, _, _) = version_triple(super::super::library_version());
        assert_eq!(MODERN, major >= 3);
        assert_eq!(
            tag().is_none(),
            super::super::version_string() == DEFAULT_VERSION
        );
    }
}
