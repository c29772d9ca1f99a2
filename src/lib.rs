//! gaitmap: MAP-Elites over walking gaits of legged robots simulated in MuJoCo, and the
//! multi-objective analysis of the paper "Multi-objective Analysis of MAP-Elites
//! Performance". docs/experiment.md describes the experiment as gaitmap runs it; modules
//! follow its sections:
//!
//! config ─▶ sweep ─▶ run ─▶ evaluation ─▶ archive ─▶ logs ─▶ stats
//! with `morphology` (robot → MJCF), `controller` (genome → set points), `sim` (MuJoCo)
//! and `behaviour` (samples → descriptors, fitness) beneath the evaluation; `reference`
//! holds the paper's own published results to compare with.
//!
//! One evaluation of a gait, as `gaitmap eval` makes it: robot3's neutral genome (every
//! joint at its middle set point, no motion) stands still.
//!
//! ```
//! use std::sync::Arc;
//!
//! use gaitmap::behaviour::BehaviourConfig;
//! use gaitmap::controller::neutral_genome;
//! use gaitmap::evaluation::{EvaluationConfig, Evaluator};
//! use gaitmap::morphology::{robot, to_mjcf};
//! use gaitmap::sim::Model;
//!
//! let robot3 = robot("robot3").expect("a built-in robot");
//! let model = Arc::new(Model::from_xml(&robot3.name, &to_mjcf(&robot3))?);
//! let mut evaluator = Evaluator::new(
//!     &robot3,
//!     model,
//!     EvaluationConfig::default(),
//!     BehaviourConfig::default(),
//!     Default::default(), // the phase genes' unit: periods
//! )?;
//! let standing = evaluator.evaluate(&neutral_genome(&robot3))?;
//! assert!(!standing.tilted && !standing.unstable);
//! assert!(standing.behaviour.forward_speed.abs() < 0.05, "a still gait stays put");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// The modules' documentation is for the people who maintain them, and links the private
// items it is about.
#![allow(rustdoc::private_intra_doc_links)]

pub mod archive;
pub mod behaviour;
pub mod bench;
pub mod cma_es;
pub mod commands;
pub mod compare;
pub mod config;
pub mod controller;
pub mod emitter;
pub mod evaluation;
pub mod footage;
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
pub mod report;
pub mod run;
pub mod schema;
pub mod selection;
/// The MuJoCo layer (the crate `gaitmap-mujoco`), under the name the modules grew up with.
pub use gaitmap_mujoco as sim;
/// How numbers are spelled in every file gaitmap writes (from `gaitmap-stats`).
pub use gaitmap_stats::spelling;
pub mod stats;
pub mod sweep;
pub mod variation;
