//! gaitmap: MAP-Elites over walking gaits of legged robots simulated in MuJoCo, and the
//! multi-objective analysis of the paper "Multi-objective Analysis of MAP-Elites
//! Performance". docs/experiment.md describes the experiment as gaitmap runs it; modules
//! follow its sections:
//!
//! config ─▶ sweep ─▶ run ─▶ evaluation ─▶ archive ─▶ logs ─▶ stats
//! with `morphology` (robot → MJCF), `controller` (genome → set points), `sim` (MuJoCo)
//! and `behaviour` (samples → descriptors, fitness) beneath the evaluation; `reference`
//! holds the paper's own published results to compare with.

pub mod archive;
pub mod behaviour;
pub mod bench;
pub mod commands;
pub mod compare;
pub mod config;
pub mod controller;
pub mod evaluation;
pub mod fsutil;
pub mod identity;
pub mod interrupt;
pub mod logs;
pub mod model;
pub mod morphology;
pub mod mutation;
pub mod probe;
pub mod provenance;
pub mod reference;
pub mod registry;
pub mod render;
pub mod report;
pub mod run;
pub mod selection;
pub mod sim;
pub mod spelling;
pub mod stats;
pub mod sweep;
pub mod variation;
