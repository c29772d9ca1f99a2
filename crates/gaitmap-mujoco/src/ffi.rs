//! Raw bindgen output for the MuJoCo headers and our C shim (checked in under `bindings/`,
//! one file per MuJoCo version; `build.rs` picks the one of the headers). Nothing here is safe to
//! call directly: go through [`super::Model`] and [`super::Simulation`].
#![allow(
    non_upper_case_globals,
    non_camel_case_types,
    non_snake_case,
    dead_code,
    unused_imports,
    unsafe_op_in_unsafe_fn,
    clippy::all
)]

include!(env!("GAITMAP_BINDINGS"));
