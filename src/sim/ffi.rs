//! Raw bindgen output for the MuJoCo 2.2 headers and our C shim. Nothing here is safe to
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

include!(concat!(env!("OUT_DIR"), "/mujoco_bindings.rs"));
