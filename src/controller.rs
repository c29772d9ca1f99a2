//! The open-loop gait controller of docs/experiment.md, "Controller and genome": genome →
//! one periodic set point per joint.
//!
//! A genome is a flat vector of genes laid out unit by unit (see
//! [`crate::morphology::ControlUnit`]): a left/right pair has `phase, phase_diff, duty, v0,
//! v1`; a midline joint `phase, duty, v0, v1`. This module knows the layout and the
//! waveform; it does not step the simulation or judge gaits.

use serde::{Deserialize, Serialize};

use crate::morphology::{ControlUnit, Robot};
use gaitmap_mujoco::{Model, SimError};

/// Smallest duty cycle; D is kept in [ε, 1 − ε] so the waveform never divides by zero.
pub(crate) const DUTY_EPSILON: f64 = 1e-3;

/// What a phase gene (φ, Δφ) is measured in, an open point of the paper
/// (docs/experiment.md, "The unit of a phase gene"): only the phase modulo one period
/// matters, so the unit decides how far a mutation of size σ moves it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseUnit {
    /// A gene of 1 is one period (the reading of earlier versions).
    #[default]
    Period,
    /// A gene of 2π is one period: the same σ moves a phase 2π × less.
    Radian,
}

impl PhaseUnit {
    pub const NAMES: [&'static str; 2] = ["period", "radian"];

    pub fn name(self) -> &'static str {
        match self {
            PhaseUnit::Period => "period",
            PhaseUnit::Radian => "radian",
        }
    }

    /// The gene value of one period.
    pub fn period(self) -> f64 {
        match self {
            PhaseUnit::Period => 1.0,
            PhaseUnit::Radian => std::f64::consts::TAU,
        }
    }

    /// `genome` (laid out as `layout`) with its phase genes rewritten from this unit into
    /// `to`: the same gait, another spelling of it. Other genes are untouched.
    pub fn convert(self, to: PhaseUnit, layout: &[Gene], genome: &mut [f64]) {
        if self == to {
            return;
        }
        let scale = to.period() / self.period();
        for (x, gene) in genome.iter_mut().zip(layout) {
            if gene.kind.is_phase() {
                *x *= scale;
            }
        }
    }
}

impl std::str::FromStr for PhaseUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "period" => Ok(PhaseUnit::Period),
            "radian" => Ok(PhaseUnit::Radian),
            _ => Err(format!(
                "unknown phase unit {s:?} (known: {})",
                PhaseUnit::NAMES.join(", ")
            )),
        }
    }
}

impl std::fmt::Display for PhaseUnit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The controller's settings (the `[controller]` section of a configuration), left out of
/// the serialised run settings while they hold their defaults so that earlier runs keep
/// their identity and seals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSettings {
    /// What φ and Δφ are measured in.
    pub phase_unit: PhaseUnit,
}

impl ControllerSettings {
    pub fn is_default(&self) -> bool {
        *self == ControllerSettings::default()
    }
}

/// What a gene means, which decides how mutation treats it (docs/experiment.md,
/// "MAP-Elites": v0/v1 are bounded, phases and d are not).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GeneKind {
    Phase,
    PhaseDiff,
    Duty,
    V0,
    V1,
}

impl GeneKind {
    /// Whether the gene lives in [−1, 1] (the extreme values); the others are unbounded.
    pub fn is_bounded(self) -> bool {
        matches!(self, GeneKind::V0 | GeneKind::V1)
    }
    /// Whether the gene is a phase (φ or Δφ), measured in a [`PhaseUnit`].
    pub fn is_phase(self) -> bool {
        matches!(self, GeneKind::Phase | GeneKind::PhaseDiff)
    }
    fn suffix(self) -> &'static str {
        match self {
            GeneKind::Phase => "phase",
            GeneKind::PhaseDiff => "phase_diff",
            GeneKind::Duty => "duty",
            GeneKind::V0 => "v0",
            GeneKind::V1 => "v1",
        }
    }
    /// The neutral genome's value (docs/experiment.md, "Controller and genome"): d = 0.5,
    /// everything else 0.
    pub fn neutral(self) -> f64 {
        if self == GeneKind::Duty { 0.5 } else { 0.0 }
    }
}

/// One named gene of a robot's genome.
#[derive(Debug, Clone, PartialEq)]
pub struct Gene {
    pub name: String,
    pub kind: GeneKind,
}

/// Names and kinds of a robot's genes, in genome order.
pub fn genome_layout(robot: &Robot) -> Vec<Gene> {
    let mut genes = Vec::new();
    for unit in robot.control_units() {
        let (name, kinds): (&str, &[GeneKind]) = match &unit {
            ControlUnit::Pair { name, .. } => (
                name,
                &[
                    GeneKind::Phase,
                    GeneKind::PhaseDiff,
                    GeneKind::Duty,
                    GeneKind::V0,
                    GeneKind::V1,
                ],
            ),
            ControlUnit::Midline { name, .. } => (
                name,
                &[GeneKind::Phase, GeneKind::Duty, GeneKind::V0, GeneKind::V1],
            ),
        };
        for &kind in kinds {
            genes.push(Gene {
                name: format!("{name}.{}", kind.suffix()),
                kind,
            });
        }
    }
    genes
}

/// The neutral genome: standing still (all set points 0).
pub fn neutral_genome(robot: &Robot) -> Vec<f64> {
    genome_layout(robot)
        .iter()
        .map(|g| g.kind.neutral())
        .collect()
}

/// The triangle wrap of docs/experiment.md, "Controller and genome" mapping an unbounded d
/// onto D ∈ [0, 1] without jumps: D = d − ⌊d⌋ when ⌊d⌋ is even, ⌈d⌉ − d otherwise. (⌊d⌋ + 1
/// stands for ⌈d⌉ so that the odd integers themselves map to 1, their limit from both
/// sides, not to 0.)
pub(crate) fn wrap_duty(d: f64) -> f64 {
    let fl = d.floor();
    if (fl as i64).rem_euclid(2) == 0 {
        d - fl
    } else {
        fl + 1.0 - d
    }
}

/// Set point in [−1, 1] units at phase position τ ∈ [0, 1) (docs/experiment.md, "Controller
/// and genome"): rising from v0 to v1 over the duty cycle D, falling back over the rest.
pub(crate) fn waveform(tau: f64, duty: f64, v0: f64, v1: f64) -> f64 {
    if tau < duty {
        v0 + (v1 - v0) * tau / duty
    } else {
        v1 - (v1 - v0) * (tau - duty) / (1.0 - duty)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct JointWave {
    actuator: usize,
    phase: f64,
    duty: f64,
    v0_rad: f64,
    v1_rad: f64,
}

/// How a robot's genome reaches its actuators: actuator index and half-range of every
/// joint of every unit. Built once per model.
#[derive(Debug, Clone)]
pub(crate) struct Controller {
    /// Per unit: the actuators it drives, left first for pairs.
    units: Vec<Vec<(usize, f64)>>,
    gene_names: Vec<String>,
    nu: usize,
    period_s: f64,
    /// The gene value of one period ([`PhaseUnit::period`]).
    phase_period: f64,
}

/// Errors in the genome handed to the controller.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GenomeError {
    #[error("genome has {got} genes but {robot} needs {expected}")]
    WrongLength {
        robot: String,
        expected: usize,
        got: usize,
    },
    #[error("gene {index} ({name}) is not a finite number")]
    NotFinite { index: usize, name: String },
}

impl Controller {
    pub fn new(
        robot: &Robot,
        model: &Model,
        period_s: f64,
        phase_unit: PhaseUnit,
    ) -> Result<Controller, SimError> {
        let half_range = |joint: &str| -> Result<(usize, f64), SimError> {
            let a = model.actuator_id(joint)?;
            let [lo, hi] = model.actuator_ctrl_range(a);
            Ok((a, (hi - lo) / 2.0))
        };
        let mut units = Vec::new();
        for unit in robot.control_units() {
            units.push(match unit {
                ControlUnit::Pair { left, right, .. } => {
                    vec![half_range(&left)?, half_range(&right)?]
                }
                ControlUnit::Midline { joint, .. } => vec![half_range(&joint)?],
            });
        }
        Ok(Controller {
            units,
            gene_names: genome_layout(robot).into_iter().map(|g| g.name).collect(),
            nu: model.nu(),
            period_s,
            phase_period: phase_unit.period(),
        })
    }

    pub fn genome_len(&self) -> usize {
        self.gene_names.len()
    }

    /// Decodes a genome into per-joint waves; checked once per evaluation.
    pub fn gait(&self, robot_name: &str, genome: &[f64]) -> Result<Gait, GenomeError> {
        if genome.len() != self.genome_len() {
            return Err(GenomeError::WrongLength {
                robot: robot_name.to_string(),
                expected: self.genome_len(),
                got: genome.len(),
            });
        }
        if let Some(index) = genome.iter().position(|g| !g.is_finite()) {
            return Err(GenomeError::NotFinite {
                index,
                name: self.gene_names[index].clone(),
            });
        }
        let mut waves = Vec::with_capacity(self.nu);
        let mut g = genome;
        let mut first_gene = 0;
        for unit in &self.units {
            // Pair: phase, phase_diff, duty, v0, v1; midline: phase, duty, v0, v1.
            let (phases, shape, used) = match unit.len() {
                2 => ([g[0], g[0] + g[1]], &g[2..5], 5),
                _ => ([g[0], g[0]], &g[1..4], 4),
            };
            let duty = wrap_duty(shape[0]).clamp(DUTY_EPSILON, 1.0 - DUTY_EPSILON);
            for (side, (&(actuator, half), phase)) in unit.iter().zip(phases).enumerate() {
                // In periods: a radian gene of 2π is one period. (The period unit divides
                // by 1, which leaves every bit of the value as it was.)
                let mut phase = phase / self.phase_period;
                if !phase.is_finite() {
                    // φ + Δφ overflowed (two genes near 1e308): each gene's place in the
                    // period first, then their sum. Only then, so that an ordinary gait's
                    // phase keeps every bit it had.
                    let place = |x: f64| {
                        let p = x / self.phase_period;
                        p - p.floor()
                    };
                    phase = place(g[0]) + place(g[1]);
                }
                let wave = JointWave {
                    actuator,
                    phase: phase - phase.floor(),
                    duty,
                    v0_rad: shape[1] * half,
                    v1_rad: shape[2] * half,
                };
                // MuJoCo zeroes a non-finite control (BADCTRL) and the robot would stand
                // still, scored as a valid gait.
                if ![wave.phase, wave.v0_rad, wave.v1_rad]
                    .iter()
                    .all(|x| x.is_finite())
                {
                    let index = first_gene + if side == 0 { 0 } else { 1 };
                    return Err(GenomeError::NotFinite {
                        index,
                        name: self.gene_names[index].clone(),
                    });
                }
                waves.push(wave);
            }
            g = &g[used..];
            first_gene += used;
        }
        Ok(Gait {
            waves,
            period_s: self.period_s,
        })
    }
}

/// A decoded genome: everything needed to compute set points at any time.
#[derive(Debug, Clone)]
pub(crate) struct Gait {
    waves: Vec<JointWave>,
    period_s: f64,
}

impl Gait {
    /// Writes every joint's set point (radians) at time `t_s` since the gait started.
    pub(crate) fn set_points(&self, t_s: f64, ctrl: &mut [f64]) {
        let cycles = t_s / self.period_s;
        for w in &self.waves {
            let x = cycles - w.phase;
            let tau = x - x.floor();
            ctrl[w.actuator] = waveform(tau, w.duty, w.v0_rad, w.v1_rad);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::morphology::{robot, to_mjcf};
    use approx::assert_abs_diff_eq;

    #[test]
    fn duty_wrap_is_a_triangle() {
        // Hand values from the paper's "Wrapping d onto [0, 1]" figure.
        for (d, want) in [
            (0.3, 0.3),
            (1.3, 0.7),
            (2.3, 0.3),
            (-0.3, 0.3),
            (-1.3, 0.7),
            (1.0, 1.0),
            (2.0, 0.0),
        ] {
            assert_abs_diff_eq!(wrap_duty(d), want, epsilon = 1e-12);
        }
        // Continuous across the integers.
        for k in -4..4 {
            let x = f64::from(k);
            assert_abs_diff_eq!(wrap_duty(x - 1e-9), wrap_duty(x + 1e-9), epsilon = 1e-8);
        }
    }

    #[test]
    fn waveform_rises_over_duty_and_falls_back() {
        assert_abs_diff_eq!(waveform(0.0, 0.25, -1.0, 1.0), -1.0);
        assert_abs_diff_eq!(waveform(0.125, 0.25, -1.0, 1.0), 0.0);
        assert_abs_diff_eq!(waveform(0.25, 0.25, -1.0, 1.0), 1.0);
        assert_abs_diff_eq!(waveform(0.625, 0.25, -1.0, 1.0), 0.0);
        assert_abs_diff_eq!(waveform(1.0 - 1e-12, 0.25, -1.0, 1.0), -1.0, epsilon = 1e-9);
    }

    fn controller(name: &str) -> (Robot, Controller) {
        let r = robot(name).unwrap();
        let m = Model::from_xml(name, &to_mjcf(&r)).unwrap();
        let c = Controller::new(&r, &m, 1.0, PhaseUnit::Period).unwrap();
        (r, c)
    }

    #[test]
    fn layout_names_every_gene_once() {
        for name in crate::morphology::ROBOT_NAMES {
            let r = robot(name).unwrap();
            let layout = genome_layout(&r);
            assert_eq!(layout.len(), r.genome_len());
            let mut names: Vec<_> = layout.iter().map(|g| g.name.clone()).collect();
            names.sort();
            names.dedup();
            assert_eq!(names.len(), layout.len(), "{name}: duplicate gene names");
        }
    }

    #[test]
    fn neutral_genome_sets_every_joint_to_zero() {
        let (r, c) = controller("robot5");
        let gait = c.gait("robot5", &neutral_genome(&r)).unwrap();
        let mut ctrl = vec![9.0; 14];
        for t in [0.0, 0.3, 0.77, 5.5] {
            gait.set_points(t, &mut ctrl);
            assert!(ctrl.iter().all(|&x| x == 0.0), "{ctrl:?}");
        }
    }

    #[test]
    fn pair_shares_shape_and_differs_by_phase_diff() {
        let (r, c) = controller("robot2");
        let mut g = neutral_genome(&r);
        // front_hip: phase 0.1, phase_diff 0.5, duty 0.5, v0 -1, v1 1.
        g[..5].copy_from_slice(&[0.1, 0.5, 0.5, -1.0, 1.0]);
        let gait = c.gait("robot2", &g).unwrap();
        let mut ctrl = vec![0.0; 6];
        let m = Model::from_xml("robot2", &to_mjcf(&r)).unwrap();
        let left = m.actuator_id("front_left_hip").unwrap();
        let right = m.actuator_id("front_right_hip").unwrap();
        let half = m.actuator_ctrl_range(left)[1];
        // At t = 0.1 the left joint is at tau = 0 (v0); the right one half a cycle later.
        gait.set_points(0.1, &mut ctrl);
        assert_abs_diff_eq!(ctrl[left], -half, epsilon = 1e-12);
        assert_abs_diff_eq!(ctrl[right], half, epsilon = 1e-12);
        gait.set_points(0.6, &mut ctrl);
        assert_abs_diff_eq!(ctrl[left], half, epsilon = 1e-12);
        assert_abs_diff_eq!(ctrl[right], -half, epsilon = 1e-12);
    }

    /// A radian phase gene of 2π·x is the period gene x: the same set points at every
    /// time, for φ and Δφ alike; a genome converted between the units is the same gait.
    #[test]
    fn a_radian_phase_is_a_period_phase_times_two_pi() {
        let r = robot("robot2").unwrap();
        let m = Model::from_xml("robot2", &to_mjcf(&r)).unwrap();
        let layout = genome_layout(&r);
        let in_periods = Controller::new(&r, &m, 1.0, PhaseUnit::Period).unwrap();
        let in_radians = Controller::new(&r, &m, 1.0, PhaseUnit::Radian).unwrap();
        let mut g = neutral_genome(&r);
        // front_hip: phase 0.1, phase_diff 0.35, duty 0.3, v0 -0.8, v1 0.6; the next unit
        // a phase of 1.7 periods (only its fraction matters).
        g[..6].copy_from_slice(&[0.1, 0.35, 0.3, -0.8, 0.6, 1.7]);
        let mut r_genome = g.clone();
        PhaseUnit::Period.convert(PhaseUnit::Radian, &layout, &mut r_genome);
        let tau = std::f64::consts::TAU;
        assert_abs_diff_eq!(r_genome[0], 0.1 * tau, epsilon = 1e-15);
        assert_abs_diff_eq!(r_genome[1], 0.35 * tau, epsilon = 1e-15);
        assert_eq!(r_genome[2..5], g[2..5], "duty and extremes are no phases");
        let (a, b) = (
            in_periods.gait("robot2", &g).unwrap(),
            in_radians.gait("robot2", &r_genome).unwrap(),
        );
        let (mut ca, mut cb) = (vec![0.0; m.nu()], vec![0.0; m.nu()]);
        for i in 0..40 {
            let t = f64::from(i) * 0.0625;
            a.set_points(t, &mut ca);
            b.set_points(t, &mut cb);
            for (x, y) in ca.iter().zip(&cb) {
                assert_abs_diff_eq!(x, y, epsilon = 1e-9);
            }
        }
        // The same numbers read in the other unit are another gait.
        let c = in_radians.gait("robot2", &g).unwrap();
        c.set_points(0.3, &mut cb);
        a.set_points(0.3, &mut ca);
        assert!(ca.iter().zip(&cb).any(|(x, y)| (x - y).abs() > 1e-3));
        let mut back = r_genome.clone();
        PhaseUnit::Radian.convert(PhaseUnit::Period, &layout, &mut back);
        for (x, y) in back.iter().zip(&g) {
            assert_abs_diff_eq!(x, y, epsilon = 1e-15);
        }
        assert_eq!("radian".parse::<PhaseUnit>().unwrap(), PhaseUnit::Radian);
        assert!(
            "degree"
                .parse::<PhaseUnit>()
                .unwrap_err()
                .contains("period, radian")
        );
    }

    /// Genes near the largest float give finite set points or a named error, never a NaN
    /// control (which MuJoCo zeroes: the robot would stand, scored as a gait).
    #[test]
    fn huge_genes_give_finite_set_points() {
        let (r, c) = controller("robot2");
        let mut g = neutral_genome(&r);
        g[0] = 1e308;
        g[1] = 1e308;
        g[3] = -1e308;
        g[4] = 1e308;
        let m = Model::from_xml("robot2", &to_mjcf(&r)).unwrap();
        let gait = c.gait("robot2", &g).unwrap();
        let mut ctrl = vec![0.0; m.nu()];
        for t in [0.0, 0.37, 2.5] {
            gait.set_points(t, &mut ctrl);
            assert!(ctrl.iter().all(|x| x.is_finite()), "{ctrl:?}");
        }
        // The phases' places in the period add up as the genes' would: 1e308 is a whole
        // number of periods, so both legs of the pair start at phase 0, at v0.
        gait.set_points(0.0, &mut ctrl);
        for joint in ["front_left_hip", "front_right_hip"] {
            let a = m.actuator_id(joint).unwrap();
            let half = m.actuator_ctrl_range(a)[1];
            assert_eq!(ctrl[a], -1e308 * half, "{joint}");
        }
    }

    #[test]
    fn wrong_genomes_are_rejected_with_names() {
        let (r, c) = controller("robot3");
        assert_eq!(
            c.gait("robot3", &[0.0; 5]).unwrap_err(),
            GenomeError::WrongLength {
                robot: "robot3".into(),
                expected: 24,
                got: 5
            }
        );
        let mut g = neutral_genome(&r);
        g[7] = f64::NAN;
        let e = c.gait("robot3", &g).unwrap_err();
        assert!(e.to_string().contains("front_knee.duty"), "{e}");
    }
}
