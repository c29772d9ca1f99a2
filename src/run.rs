//! One MAP-Elites run (SPEC §5): an initial population from the neutral genome, then
//! uniform parent selection, mutation, continuous evaluation and insertion until the
//! budget or the tilted early stop; the map's measures after every evaluation.
//!
//! [`map_elites`] is the loop itself, reporting each evaluation to a callback;
//! [`run_in_dir`] runs it into a run folder through [`crate::logs`]. Which runs to make
//! and in what order is [`crate::sweep`]'s business.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::archive::{Archive, Grid};
use crate::config::{ConfigError, RunSettings};
use crate::controller::{genome_layout, neutral_genome};
use crate::evaluation::{EvalError, Evaluator};
use crate::identity::{RunOutcome, RunSpec, Step, StopReason};
use crate::logs::{self, LogError};
use crate::model::{ModelError, compile};
use crate::morphology::{Robot, RobotError, load};
use crate::mutation::{MutationError, Mutator};
use crate::sim::{Model, SimError};

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Mutation(#[from] MutationError),
    #[error(transparent)]
    Eval(#[from] EvalError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Log(#[from] LogError),
    #[error(transparent)]
    Robot(#[from] RobotError),
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The run's identity names another robot, or another version of it.
    #[error("run {0}")]
    OtherRobot(String),
    /// The caller's `on_step` ended the run early, for this reason.
    #[error("run stopped: {0}")]
    Stopped(String),
}

/// A robot (a built-in name or a description file, see [`crate::morphology::load`]) and
/// its compiled, checked model, shared read-only by every run of that robot.
pub fn compile_robot(reference: &str) -> Result<(Robot, Arc<Model>), RunError> {
    let r = load(reference)?;
    let model = compile(&r)?;
    Ok((r, model))
}

/// The grid of a run.
pub fn grid(spec: &RunSpec, settings: &RunSettings) -> Grid {
    Grid {
        resolution: spec.resolution as usize,
        turn_rate_extent: settings.map_elites.turn_rate_extent,
        forward_speed_extent: settings.map_elites.forward_speed_extent,
    }
}

/// The MAP-Elites loop of SPEC §5 on one evaluator (one live simulation for the whole
/// run). `on_step` sees every evaluation in order; an error from it ends the run.
///
/// The random stream is one Pcg64 seeded with `spec.seed`, drawn in a fixed order
/// (parent index, then the mutation's draws), so the run depends on nothing else.
/// Unstable evaluations are logged but not inserted. While the map is empty (e.g. every
/// initial genome was unstable) new genomes keep coming from the initial population's
/// operator.
pub fn map_elites(
    spec: &RunSpec,
    settings: &RunSettings,
    robot: &Robot,
    evaluator: &mut Evaluator,
    mut on_step: impl FnMut(&Step) -> Result<(), RunError>,
) -> Result<RunOutcome, RunError> {
    spec.validate()?;
    settings.validate()?;
    if spec.robot != robot.name || spec.robot_hash != robot.source.hash {
        return Err(RunError::OtherRobot(format!(
            "{} is of robot {} ({}), not {} ({})",
            spec.name(),
            spec.robot,
            spec.robot_hash,
            robot.name,
            robot.source.hash
        )));
    }
    let me = &settings.map_elites;
    let layout = genome_layout(robot);
    let neutral = neutral_genome(robot);
    let initial = Mutator::new(me.initial_mutation, me.initial_sigma, &layout)?;
    let mutator = Mutator::new(spec.mutation, spec.sigma, &layout)?;
    let mut rng = Pcg64::seed_from_u64(spec.seed);
    let mut archive = Archive::new(grid(spec, settings));
    let mut child = Vec::with_capacity(layout.len());
    let mut tilted_in_a_row = 0u64;
    let mut unstable = 0u64;
    let mut stop_reason = StopReason::Budget;
    let mut evaluations = 0u64;
    let steps_before = evaluator.steps();

    for evaluation in 1..=me.evaluations {
        if evaluation <= me.initial_population || archive.is_empty() {
            initial.mutate(&neutral, &mut child, &mut rng)?;
        } else {
            let pick = rng.random_range(0..archive.filled());
            let parent = archive.nth_elite(pick).expect("pick < filled cells");
            mutator.mutate(&parent.genome, &mut child, &mut rng)?;
        }
        let result = evaluator.evaluate(&child)?;
        let b = &result.behaviour;
        let (cell, inserted) = if result.unstable {
            unstable += 1;
            (archive.grid().cell(b.turn_rate, b.forward_speed), false)
        } else {
            let ins = archive.insert(&child, b.turn_rate, b.forward_speed, b.fitness);
            (ins.cell, ins.inserted)
        };
        evaluations = evaluation;
        on_step(&Step {
            evaluation,
            genome: &child,
            measures: archive.measures(),
            result,
            cell,
            inserted,
        })?;
        tilted_in_a_row = if result.tilted {
            tilted_in_a_row + 1
        } else {
            0
        };
        if me.tilted_stop > 0 && tilted_in_a_row >= me.tilted_stop {
            stop_reason = StopReason::Tilted;
            break;
        }
    }
    Ok(RunOutcome {
        evaluations,
        stop_reason,
        measures: archive.measures(),
        max_fitness: archive.max_fitness(),
        unstable_evaluations: unstable,
        physics_steps: evaluator.steps() - steps_before,
        archive,
    })
}

/// Runs `spec` into `dir` (which must exist and hold no finished run): streams
/// `progress.csv`, then writes `archive.csv`, `meta.json` and, last, `done.json`, each
/// through a temporary name. `on_step` sees every evaluation after it is logged (progress
/// bars, benchmarks, a sweep's check that it still owns the folder); an error from it
/// ends the run before anything more is written. Returns the completion marker.
pub(crate) fn run_in_dir(
    spec: &RunSpec,
    settings: &RunSettings,
    robot: &Robot,
    model: Arc<Model>,
    dir: &Path,
    on_step: &(dyn Fn(&Step) -> Result<(), RunError> + Sync),
) -> Result<logs::Done, RunError> {
    let started = std::time::SystemTime::now();
    let clock = Instant::now();
    let mut evaluator = Evaluator::new(
        robot,
        model,
        settings.evaluation,
        settings.behaviour.behaviour_config(&settings.evaluation),
    )?;
    let mut progress = logs::ProgressLog::create(dir)?;
    let outcome = map_elites(spec, settings, robot, &mut evaluator, |step| {
        progress.write(step)?;
        on_step(step)
    })?;
    progress.finish()?;
    logs::write_archive(dir, &outcome.archive, &genome_layout(robot))?;
    let wall_s = clock.elapsed().as_secs_f64();
    logs::write_meta(
        dir,
        spec,
        settings,
        &robot.source,
        started,
        std::time::SystemTime::now(),
    )?;
    let done = logs::Done::new(spec, settings, &outcome, wall_s, dir)?;
    done.write(dir)?;
    Ok(done)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::behaviour::BehaviourConfig;
    use crate::evaluation::EvaluationConfig;
    use crate::mutation::MutationOperator;

    fn spec(mutation: MutationOperator) -> RunSpec {
        RunSpec {
            robot: "robot2".into(),
            robot_hash: crate::morphology::robots::builtin_hash("robot2").unwrap(),
            resolution: 5,
            sigma: 0.2,
            mutation,
            factors: Default::default(),
            run: 0,
            seed: 11,
        }
    }

    #[test]
    fn a_short_run_is_deterministic_and_its_measures_are_consistent() {
        let settings = RunSettings {
            map_elites: crate::config::MapElitesSettings {
                evaluations: 12,
                initial_population: 6,
                ..Default::default()
            },
            ..Default::default()
        };
        let (robot, model) = compile_robot("robot2").unwrap();
        let go = || {
            let mut ev = Evaluator::new(
                &robot,
                model.clone(),
                EvaluationConfig::default(),
                BehaviourConfig::default(),
            )
            .unwrap();
            let mut steps = Vec::new();
            let out = map_elites(
                &spec(MutationOperator::SomeHard),
                &settings,
                &robot,
                &mut ev,
                |s| {
                    steps.push((s.evaluation, s.measures, s.result, s.genome.to_vec()));
                    Ok(())
                },
            )
            .unwrap();
            (out, steps)
        };
        let (a, sa) = go();
        let (b, sb) = go();
        assert_eq!(a.evaluations, b.evaluations);
        assert_eq!(a.measures, b.measures);
        assert_eq!(sa.len() as u64, a.evaluations);
        for (x, y) in sa.iter().zip(&sb) {
            assert_eq!(x.1, y.1);
            assert_eq!(x.2.behaviour.fitness, y.2.behaviour.fitness);
            assert_eq!(x.3, y.3, "the same genomes in the same order");
        }
        for (i, (evaluation, m, _, _)) in sa.iter().enumerate() {
            assert_eq!(*evaluation, i as u64 + 1);
            assert!((m.reliability - m.precision * m.coverage).abs() < 1e-12);
        }
        assert_eq!(a.physics_steps, a.evaluations * 640);
        assert!(a.archive.filled() >= 1);
    }
}
