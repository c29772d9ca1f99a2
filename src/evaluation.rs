//! The continuous evaluation protocol of docs/experiment.md, "Evaluation": one simulation
//! kept alive across gaits, a pre-evaluation period, then sampled evaluation periods;
//! tilted and unstable detection (docs/experiment.md, "Evaluation": MuJoCo's BADQACC,
//! BADQPOS, BADQVEL, CONTACTFULL, CNSTRFULL warnings, or a non-finite sample). Time is
//! counted in steps, never read from MuJoCo's `time`, which a reset sets back to 0.

use std::sync::Arc;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::behaviour::{Behaviour, BehaviourConfig, Sample, describe, unwrap_angle};
use crate::controller::{Controller, GenomeError, PhaseUnit};
use crate::morphology::Robot;
use gaitmap_mujoco::{Model, SimError, SimState, Simulation};

/// Timing of one evaluation and the tilt limit; defaults are the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvaluationConfig {
    /// Control period T, s.
    pub period_s: f64,
    pub pre_evaluation_periods: u32,
    pub evaluation_periods: u32,
    pub samples_per_period: u32,
    /// Tilted: the torso's up axis is further than this from vertical at the last sample.
    pub tilt_limit_deg: f64,
}

impl Default for EvaluationConfig {
    fn default() -> Self {
        EvaluationConfig {
            period_s: 1.0,
            pre_evaluation_periods: 1,
            evaluation_periods: 4,
            samples_per_period: 4,
            tilt_limit_deg: 60.0,
        }
    }
}

impl EvaluationConfig {
    /// The descriptor settings that follow from this timing.
    pub fn behaviour(&self, base: BehaviourConfig) -> BehaviourConfig {
        BehaviourConfig {
            sample_interval_s: self.period_s / f64::from(self.samples_per_period),
            samples_per_period: self.samples_per_period as usize,
            ..base
        }
    }

    /// Physics steps of one evaluation at time step `dt`.
    pub(crate) fn steps_per_evaluation(&self, dt_s: f64) -> Result<u64, EvalError> {
        let (period, _) = self.step_counts(dt_s)?;
        Ok(u64::from(period) * u64::from(self.pre_evaluation_periods + self.evaluation_periods))
    }

    /// Steps per period and per sample interval; both must be whole numbers.
    fn step_counts(&self, dt_s: f64) -> Result<(u32, u32), EvalError> {
        let bad = || EvalError::Timing {
            period_s: self.period_s,
            samples_per_period: self.samples_per_period,
            timestep_s: dt_s,
        };
        let per_period = self.period_s / dt_s;
        let rounded = per_period.round();
        if self.samples_per_period == 0
            || self.evaluation_periods == 0
            || (per_period - rounded).abs() > 1e-6
            || rounded < 1.0
        {
            return Err(bad());
        }
        let per_period = rounded as u32;
        if !per_period.is_multiple_of(self.samples_per_period) {
            return Err(bad());
        }
        Ok((per_period, per_period / self.samples_per_period))
    }
}

#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Genome(#[from] GenomeError),
    #[error(
        "a period of {period_s} s with {samples_per_period} samples is not a whole number of {timestep_s} s time steps per sample"
    )]
    Timing {
        period_s: f64,
        samples_per_period: u32,
        timestep_s: f64,
    },
    #[error("the model has no body named {0:?} (the torso, the body reference point)")]
    NoTorso(String),
}

/// One sample of the body reference point as MuJoCo reports it, for traces.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TracePoint {
    /// Simulated time since the simulation was created (counted in steps), s.
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    /// ZYX Euler angles of the torso, rad; yaw unwrapped within the evaluation.
    pub yaw: f64,
    pub pitch: f64,
    pub roll: f64,
    pub qw: f64,
    pub qx: f64,
    pub qy: f64,
    pub qz: f64,
}

impl TracePoint {
    fn is_finite(&self) -> bool {
        [self.x, self.y, self.z, self.yaw, self.pitch, self.roll]
            .iter()
            .all(|v| v.is_finite())
    }
}

/// The outcome of evaluating one genome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Evaluation {
    #[serde(flatten)]
    pub behaviour: Behaviour,
    /// The torso was more than the tilt limit from upright at the last sample.
    pub tilted: bool,
    /// MuJoCo found the state unstable (and reset it) or dropped contacts or constraints
    /// during this evaluation, or a sample is not finite: its numbers mean nothing.
    pub unstable: bool,
}

/// The torso's orientation from MuJoCo's quaternion (w, x, y, z), already unit length.
fn orientation(q: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// ZYX Euler angles (yaw, pitch, roll) of a unit quaternion (w, x, y, z).
pub(crate) fn euler_zyx(q: [f64; 4]) -> (f64, f64, f64) {
    let (roll, pitch, yaw) = orientation(q).euler_angles();
    (yaw, pitch, roll)
}

/// z component of the torso's up axis: cos of its angle from vertical.
fn up_z(q: [f64; 4]) -> f64 {
    (orientation(q) * Vector3::z()).z
}

/// Evaluates gaits one after the other on one live simulation.
pub struct Evaluator {
    robot_name: String,
    controller: Controller,
    sim: Simulation,
    torso: usize,
    cfg: EvaluationConfig,
    behaviour_cfg: BehaviourConfig,
    steps_per_period: u32,
    steps_per_sample: u32,
    dt_s: f64,
    /// Samples of the last evaluation (reused buffers).
    trace: Vec<TracePoint>,
    samples: Vec<Sample>,
    unstable_total: u64,
}

impl Evaluator {
    pub fn new(
        robot: &Robot,
        model: Arc<Model>,
        cfg: EvaluationConfig,
        behaviour: BehaviourConfig,
        phase_unit: PhaseUnit,
    ) -> Result<Evaluator, EvalError> {
        let dt_s = model.timestep_s();
        let (steps_per_period, steps_per_sample) = cfg.step_counts(dt_s)?;
        let torso = model
            .body_id(robot.torso())
            .map_err(|_| EvalError::NoTorso(robot.torso().to_string()))?;
        let controller = Controller::new(robot, &model, cfg.period_s, phase_unit)?;
        let sim = Simulation::new(model)?;
        let n = (cfg.evaluation_periods * cfg.samples_per_period + 1) as usize;
        Ok(Evaluator {
            robot_name: robot.name.clone(),
            controller,
            sim,
            torso,
            cfg,
            behaviour_cfg: cfg.behaviour(behaviour),
            steps_per_period,
            steps_per_sample,
            dt_s,
            trace: Vec::with_capacity(n),
            samples: Vec::with_capacity(n),
            unstable_total: 0,
        })
    }

    /// The evaluation protocol's timing.
    pub fn config(&self) -> &EvaluationConfig {
        &self.cfg
    }

    pub fn genome_len(&self) -> usize {
        self.controller.genome_len()
    }

    /// Physics steps taken so far.
    pub fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// Evaluations so far that were unstable ([`Evaluation::unstable`]).
    pub fn unstable_evaluations(&self) -> u64 {
        self.unstable_total
    }

    /// The samples of the last evaluation.
    pub fn trace(&self) -> &[TracePoint] {
        &self.trace
    }

    /// The simulation's state and the unstable count, to continue this evaluator's runs
    /// elsewhere ([`Evaluator::restore`]).
    pub fn state(&self) -> (SimState, u64) {
        (self.sim.state(), self.unstable_total)
    }

    /// Continues from a [`Evaluator::state`] of an evaluator of the same robot and model.
    pub fn restore(&mut self, sim: &SimState, unstable_total: u64) -> Result<(), EvalError> {
        self.sim.set_state(sim)?;
        self.unstable_total = unstable_total;
        Ok(())
    }

    /// Puts the robot back into its initial standing pose.
    pub fn reset(&mut self) -> Result<(), EvalError> {
        self.sim.reset()?;
        Ok(())
    }

    pub(crate) fn simulation(&self) -> &Simulation {
        &self.sim
    }

    fn record(&mut self) {
        let p = self.sim.body_position(self.torso);
        let q = self.sim.body_quaternion(self.torso);
        let (yaw, pitch, roll) = euler_zyx(q);
        let yaw = self
            .trace
            .last()
            .map_or(yaw, |prev| unwrap_angle(prev.yaw, yaw));
        self.trace.push(TracePoint {
            t: self.sim.steps() as f64 * self.dt_s,
            x: p[0],
            y: p[1],
            z: p[2],
            yaw,
            pitch,
            roll,
            qw: q[0],
            qx: q[1],
            qy: q[2],
            qz: q[3],
        });
    }

    /// Runs one evaluation of `genome` from wherever the previous one left the robot.
    pub fn evaluate(&mut self, genome: &[f64]) -> Result<Evaluation, EvalError> {
        self.evaluate_observed(genome, |_, _| {})
    }

    /// [`Evaluator::evaluate`], with `observer` shown the simulation after every physics
    /// step, with the number of steps of this evaluation done so far (1 ..= steps of an
    /// evaluation). The observer only reads, so the evaluation is the same bit for bit;
    /// this is how a gait is filmed exactly as it was evaluated.
    pub(crate) fn evaluate_observed(
        &mut self,
        genome: &[f64],
        mut observer: impl FnMut(&Simulation, u32),
    ) -> Result<Evaluation, EvalError> {
        let gait = self.controller.gait(&self.robot_name, genome)?;
        self.sim.clear_warnings();
        self.trace.clear();
        let pre = self.steps_per_period * self.cfg.pre_evaluation_periods;
        let total = pre + self.steps_per_period * self.cfg.evaluation_periods;
        if pre == 0 {
            self.record();
        }
        for k in 0..total {
            gait.set_points(f64::from(k) * self.dt_s, self.sim.ctrl_mut());
            self.sim.step(1)?;
            let done = k + 1;
            observer(&self.sim, done);
            if done >= pre && (done - pre).is_multiple_of(self.steps_per_sample) && done > 0 {
                self.record();
            }
        }
        let unstable = self.sim.unstable() || !self.trace.iter().all(TracePoint::is_finite);
        if unstable {
            self.unstable_total += 1;
        }
        let last = self.trace.last().expect("at least one sample is taken");
        let tilted =
            up_z([last.qw, last.qx, last.qy, last.qz]) < self.cfg.tilt_limit_deg.to_radians().cos();
        self.samples.clear();
        self.samples.extend(self.trace.iter().map(|p| Sample {
            x_m: p.x,
            y_m: p.y,
            yaw_rad: p.yaw,
            pitch_rad: p.pitch,
            height_m: p.z,
        }));
        // The first sample is taken at the end of the pre-evaluation period (x_0).
        let behaviour = describe(&self.samples, &self.behaviour_cfg);
        Ok(Evaluation {
            behaviour,
            tilted,
            unstable,
        })
    }
}

/// One row of a trace file (`gaitmap eval --trace`): a sample and where it was taken.
/// Written and read by position under the header [`TraceRow::columns`] (the sample's
/// fields stand in place of `point`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TraceRow {
    pub evaluation: usize,
    pub sample: usize,
    pub point: TracePoint,
}

impl TraceRow {
    pub fn new(evaluation: usize, sample: usize, p: &TracePoint) -> TraceRow {
        TraceRow {
            evaluation,
            sample,
            point: *p,
        }
    }

    /// The header of a trace file: `evaluation,sample,t,x,y,z,yaw,pitch,roll,qw,qx,qy,qz`.
    pub fn columns() -> Vec<&'static str> {
        crate::spelling::column_names(&TraceRow::default())
    }
}

/// What `gaitmap eval` computes: `evaluations` consecutive evaluations of one genome from
/// the robot's initial pose, with every sample.
pub fn evaluate_repeatedly(
    evaluator: &mut Evaluator,
    genome: &[f64],
    evaluations: usize,
) -> Result<(Vec<Evaluation>, Vec<TraceRow>), EvalError> {
    evaluator.reset()?;
    // Grown as evaluations come: `evaluations` may be a user's number.
    let mut results = Vec::new();
    let mut rows = Vec::new();
    for e in 0..evaluations {
        results.push(evaluator.evaluate(genome)?);
        rows.extend(
            evaluator
                .trace()
                .iter()
                .enumerate()
                .map(|(i, p)| TraceRow::new(e, i, p)),
        );
    }
    Ok((results, rows))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::neutral_genome;
    use crate::morphology::{robot, to_mjcf};

    fn evaluator(r: &Robot) -> Evaluator {
        let model = Arc::new(Model::from_xml(&r.name, &to_mjcf(r)).unwrap());
        Evaluator::new(
            r,
            model,
            EvaluationConfig::default(),
            BehaviourConfig::default(),
            PhaseUnit::Period,
        )
        .unwrap()
    }

    #[test]
    fn samples_are_taken_after_the_pre_evaluation_period_at_four_hertz() {
        let r = robot("robot2").unwrap();
        let mut ev = evaluator(&r);
        ev.evaluate(&neutral_genome(&r)).unwrap();
        let t: Vec<f64> = ev.trace().iter().map(|p| p.t).collect();
        assert_eq!(t.len(), 17);
        for (i, ti) in t.iter().enumerate() {
            assert_eq!(*ti, 1.0 + 0.25 * i as f64);
        }
        assert_eq!(ev.steps(), 640);
        // The next evaluation continues the clock (no reset between gaits).
        ev.evaluate(&neutral_genome(&r)).unwrap();
        assert_eq!(ev.trace()[0].t, 6.0);
    }

    #[test]
    fn an_observer_sees_every_step_and_changes_nothing() {
        let r = robot("robot3").unwrap();
        let genome: Vec<f64> = (0..r.genome_len())
            .map(|i| ((i * 37 % 11) as f64 / 5.0) - 1.0)
            .collect();
        let mut plain = evaluator(&r);
        let mut observed = evaluator(&r);
        let mut seen = Vec::new();
        for _ in 0..2 {
            let a = plain.evaluate(&genome).unwrap();
            seen.clear();
            let b = observed
                .evaluate_observed(&genome, |sim, done| seen.push((done, sim.steps())))
                .unwrap();
            assert_eq!(a, b);
            assert_eq!(plain.trace(), observed.trace());
        }
        assert_eq!(seen.len(), 640);
        assert_eq!(
            seen[0],
            (1, 641),
            "after the first step of the second evaluation"
        );
        assert_eq!(seen[639], (640, 1280));
    }

    #[test]
    fn an_exploding_simulation_is_flagged_unstable_and_the_run_goes_on() {
        // Servos far too stiff for the time step, with no damping: the explicit position
        // gain blows the state up until MuJoCo reports BADQACC and resets it.
        let mut r = robot("robot2").unwrap();
        for servo in r.legged_mut().unwrap().servos_mut() {
            servo.kp = 1e7;
            servo.no_load_speed_rad_s = f64::INFINITY;
            servo.armature = 0.0;
            servo.stall_torque_nm = 1e9;
        }
        let mut ev = evaluator(&r);
        let mut g = neutral_genome(&r);
        g[3] = -1.0;
        g[4] = 1.0;
        let first = ev.evaluate(&g).unwrap();
        assert!(first.unstable, "{first:?}");
        assert_eq!(ev.unstable_evaluations(), 1);
        // MuJoCo's time went back to 0 at the reset; our step count did not.
        assert!(ev.simulation().time_s() < ev.steps() as f64 / 128.0);
        assert_eq!(ev.steps(), 640);
        let times: Vec<f64> = ev.trace().iter().map(|p| p.t).collect();
        assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
        // The same simulation goes on with the next gait, from MuJoCo's reset state (the
        // initial pose at the origin), without an error.
        let next = ev.evaluate(&neutral_genome(&r));
        assert!(next.is_ok(), "{next:?}");
        assert_eq!(ev.trace()[0].t, 6.0);
        assert!(ev.trace()[0].x.abs() < 1e-3 && ev.trace()[0].y.abs() < 1e-3);
    }

    #[test]
    fn a_flipped_robot_is_tilted() {
        let r = robot("robot3").unwrap();
        let mut ev = evaluator(&r);
        // Turn the robot on its back: a half turn about x of the free joint's quaternion.
        let q = ev.sim.qpos_mut();
        q[2] = 0.2;
        q[3..7].copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
        ev.sim.forward().unwrap();
        let e = ev.evaluate(&neutral_genome(&r)).unwrap();
        assert!(e.tilted);
        let mut upright = evaluator(&r);
        assert!(!upright.evaluate(&neutral_genome(&r)).unwrap().tilted);
    }

    #[test]
    fn euler_angles_of_known_rotations() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // 90° about z: yaw π/2.
        let (yaw, pitch, roll) = euler_zyx([h, 0.0, 0.0, h]);
        assert!(
            (yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12
                && pitch.abs() < 1e-12
                && roll.abs() < 1e-12
        );
        // 30° about y: pitch π/6.
        let a = std::f64::consts::FRAC_PI_6 / 2.0;
        let (yaw, pitch, roll) = euler_zyx([a.cos(), 0.0, a.sin(), 0.0]);
        assert!(
            yaw.abs() < 1e-12
                && (pitch - std::f64::consts::FRAC_PI_6).abs() < 1e-12
                && roll.abs() < 1e-12
        );
    }

    #[test]
    fn timing_that_is_not_whole_steps_is_refused() {
        let cfg = EvaluationConfig {
            samples_per_period: 5,
            ..Default::default()
        };
        assert!(matches!(
            cfg.steps_per_evaluation(1.0 / 128.0),
            Err(EvalError::Timing { .. })
        ));
        assert_eq!(
            EvaluationConfig::default()
                .steps_per_evaluation(1.0 / 128.0)
                .unwrap(),
            640
        );
    }
}
