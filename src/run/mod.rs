//! One MAP-Elites run (docs/experiment.md, "MAP-Elites"): an initial population from the
//! neutral genome, then batches from the run's emitters (by default the paper's uniform
//! parent selection and mutation), continuous evaluation and insertion until the budget
//! or the tilted early stop; the map's measures after every evaluation.
//!
//! [`map_elites`] is the loop itself, reporting each evaluation to a callback;
//! [`run_in_dir`] runs it into a run folder through [`crate::logs`], with a
//! [`checkpoint`] every 500 evaluations that a killed run resumes from. Which runs to make
//! and in what order is [`crate::sweep`]'s business.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use rand::SeedableRng;
use rand_pcg::Pcg64;

use crate::archive::{Archive, Grid};
use crate::config::{ConfigError, RunSettings};
use crate::controller::{genome_layout, neutral_genome};
use crate::emitter::{Batch, EmitterError, Outcome, Scheduler};
use checkpoint::Checkpoint;

pub mod checkpoint;
use crate::evaluation::{EvalError, Evaluator};
use crate::identity::{RunOutcome, RunSpec, Step, StopReason};
use crate::logs::{self, LogError};
use crate::model::{ModelError, compile};
use crate::morphology::{Robot, RobotError, load};
use crate::mutation::MutationError;
use crate::variation::gaussian::GaussianMutation;
use gaitmap_mujoco::{Model, SimError};

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Mutation(#[from] MutationError),
    #[error(transparent)]
    Emitter(#[from] EmitterError),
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
    /// The run's identity names another engine than this build's.
    #[error("run {0}")]
    OtherEngine(String),
    /// A checkpoint that does not fit its run.
    #[error("the checkpoint of run {0}")]
    Checkpoint(String),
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
    grid_at(settings, spec.resolution as usize)
}

/// The configured map's extents at `resolution` × `resolution` cells.
pub fn grid_at(settings: &RunSettings, resolution: usize) -> Grid {
    Grid {
        resolution,
        turn_rate_extent: settings.map_elites.turn_rate_extent,
        forward_speed_extent: settings.map_elites.forward_speed_extent,
    }
}

/// The MAP-Elites loop of docs/experiment.md, "MAP-Elites" on one evaluator (one live
/// simulation for the whole run). `on_step` sees every evaluation in order; an error from
/// it ends the run.
///
/// After the initial population, candidates come in batches from the run's emitters
/// (`map_elites.emitter`, [`crate::emitter`]; the default is the paper's parent selection
/// and variation operator, one child a batch), which are told what became of each. The
/// random stream is one Pcg64 seeded with `spec.seed`, drawn in a fixed order (the
/// emitters' draws, batch by batch), so the run depends on nothing else.
/// Unstable evaluations are logged but not inserted. While the map is empty (e.g. every
/// initial genome was unstable) new genomes keep coming from the initial population's
/// operator.
pub fn map_elites(
    spec: &RunSpec,
    settings: &RunSettings,
    robot: &Robot,
    evaluator: &mut Evaluator,
    on_step: impl FnMut(&Step) -> Result<(), RunError>,
) -> Result<RunOutcome, RunError> {
    map_elites_from(spec, settings, robot, evaluator, None, on_step, |_, _| {
        Ok(())
    })
}

/// Makes a run's [`Checkpoint`] from the loop as it stands and the run folder's
/// [`checkpoint::Stamp`].
type MakeCheckpoint<'a> = dyn Fn(checkpoint::Stamp) -> Checkpoint + 'a;

/// [`map_elites`], going on from `resume` (a checkpoint of this run: the map, the
/// streams, the emitters and the simulation as they were) when given, and showing
/// `on_batch` the evaluations so far and a maker of checkpoints after every complete
/// batch.
pub(crate) fn map_elites_from(
    spec: &RunSpec,
    settings: &RunSettings,
    robot: &Robot,
    evaluator: &mut Evaluator,
    resume: Option<&Checkpoint>,
    mut on_step: impl FnMut(&Step) -> Result<(), RunError>,
    mut on_batch: impl FnMut(u64, &MakeCheckpoint) -> Result<(), RunError>,
) -> Result<RunOutcome, RunError> {
    spec.validate()?;
    settings.validate()?;
    check_robot_and_engine(spec, robot)?;
    let me = &settings.map_elites;
    let initial = Initial::new(settings, robot)?;
    let mut l = Loop::new(spec, settings, robot, evaluator)?;
    if let Some(c) = resume {
        l.resume(spec, c, evaluator)?;
    }
    while l.evaluations < me.evaluations {
        let from_map = l.evaluations >= me.initial_population && !l.archive.is_empty();
        l.batch.clear();
        if from_map {
            l.emitters.ask(&l.archive, &mut l.rng, &mut l.batch)?;
        } else {
            initial.genome(l.batch.push(None), &mut l.rng)?;
        }
        // A batch the budget or the early stop cut short is not told.
        if !l.evaluate_batch(settings, evaluator, &mut on_step)? {
            break;
        }
        if from_map {
            l.emitters
                .tell(&l.archive, &l.batch, &l.outcomes, &mut l.rng)?;
        } else {
            l.emitters.observe(&l.outcomes[0]);
        }
        if l.stop_reason == StopReason::Tilted || l.evaluations == me.evaluations {
            break;
        }
        on_batch(l.evaluations, &|stamp| l.checkpoint(evaluator, stamp))?;
    }
    Ok(l.outcome(evaluator))
}

/// The loop's state between two batches: what a checkpoint holds.
struct Loop {
    rng: Pcg64,
    archive: Archive,
    emitters: Scheduler,
    batch: Batch,
    outcomes: Vec<Outcome>,
    tilted_in_a_row: u64,
    unstable: u64,
    evaluations: u64,
    stop_reason: StopReason,
    /// The evaluator's physics steps when the run began.
    steps_before: u64,
}

impl Loop {
    /// A run's start: its stream seeded with its seed, an empty map, its emitters.
    fn new(
        spec: &RunSpec,
        settings: &RunSettings,
        robot: &Robot,
        evaluator: &Evaluator,
    ) -> Result<Loop, RunError> {
        let me = &settings.map_elites;
        let layout = genome_layout(robot);
        let archive = Archive::new(grid(spec, settings));
        let cells = archive.grid().cells();
        let setup = me.emitter_setup(spec.mutation, spec.sigma, &layout, cells);
        Ok(Loop {
            rng: Pcg64::seed_from_u64(spec.seed),
            emitters: Scheduler::new(&me.emitter, me.emitters, setup, spec.seed)?,
            archive,
            batch: Batch::default(),
            outcomes: Vec::new(),
            tilted_in_a_row: 0,
            unstable: 0,
            evaluations: 0,
            stop_reason: StopReason::Budget,
            steps_before: evaluator.steps(),
        })
    }

    /// Puts the loop and `evaluator` where checkpoint `c` of this run left them.
    fn resume(
        &mut self,
        spec: &RunSpec,
        c: &Checkpoint,
        evaluator: &mut Evaluator,
    ) -> Result<(), RunError> {
        let bad = |why: String| RunError::Checkpoint(format!("{}: {why}", spec.name()));
        checkpoint::fill(&mut self.archive, &c.elites).map_err(bad)?;
        self.emitters.restore(c.turn, &c.emitters)?;
        evaluator.restore(&c.sim, c.unstable_total)?;
        self.rng = c.rng.clone();
        self.evaluations = c.evaluations;
        self.tilted_in_a_row = c.tilted_in_a_row;
        self.unstable = c.unstable;
        self.steps_before = c.steps_before;
        Ok(())
    }

    /// Evaluates the batch's candidates in order, inserting each and showing it to
    /// `on_step`, until the budget or the tilted early stop; whether it got through all.
    fn evaluate_batch(
        &mut self,
        settings: &RunSettings,
        evaluator: &mut Evaluator,
        on_step: &mut impl FnMut(&Step) -> Result<(), RunError>,
    ) -> Result<bool, RunError> {
        let me = &settings.map_elites;
        self.outcomes.clear();
        for k in 0..self.batch.len() {
            let genome = self.batch.genome(k);
            let result = evaluator.evaluate(genome)?;
            let b = &result.behaviour;
            let outcome = Outcome::insert(
                &mut self.archive,
                genome,
                [b.turn_rate, b.forward_speed],
                b.fitness,
                result.unstable,
            );
            self.unstable += u64::from(result.unstable);
            self.outcomes.push(outcome);
            self.evaluations += 1;
            on_step(&Step {
                evaluation: self.evaluations,
                genome,
                measures: self.archive.measures(),
                result,
                cell: outcome.insertion.cell,
                inserted: outcome.insertion.inserted,
            })?;
            self.tilted_in_a_row = if result.tilted {
                self.tilted_in_a_row + 1
            } else {
                0
            };
            if me.tilted_stop > 0 && self.tilted_in_a_row >= me.tilted_stop {
                self.stop_reason = StopReason::Tilted;
                break;
            }
            if self.evaluations == me.evaluations {
                break;
            }
        }
        Ok(self.outcomes.len() == self.batch.len())
    }

    /// The checkpoint of the loop as it stands, with the run folder's `stamp`.
    fn checkpoint(&self, evaluator: &Evaluator, stamp: checkpoint::Stamp) -> Checkpoint {
        let (turn, emitters) = self.emitters.save();
        let (sim, unstable_total) = evaluator.state();
        Checkpoint {
            schema_version: crate::schema::SCHEMA_VERSION,
            run: stamp.run.to_string(),
            evaluations: self.evaluations,
            tilted_in_a_row: self.tilted_in_a_row,
            unstable: self.unstable,
            steps_before: self.steps_before,
            unstable_total,
            progress_bytes: stamp.progress_bytes,
            rng: self.rng.clone(),
            elites: checkpoint::elites(&self.archive),
            turn,
            emitters,
            sim,
            wall_s: stamp.wall_s,
        }
    }

    fn outcome(self, evaluator: &Evaluator) -> RunOutcome {
        RunOutcome {
            evaluations: self.evaluations,
            stop_reason: self.stop_reason,
            measures: self.archive.measures(),
            max_fitness: self.archive.max_fitness(),
            unstable_evaluations: self.unstable,
            physics_steps: evaluator.steps() - self.steps_before,
            emitters: self.emitters.state(),
            archive: self.archive,
        }
    }
}

/// The run's robot is the one `spec` names, in the version it names, and this build's
/// engine is the one it names.
fn check_robot_and_engine(spec: &RunSpec, robot: &Robot) -> Result<(), RunError> {
    let build = gaitmap_mujoco::engine::tag();
    if spec.engine != build {
        return Err(RunError::OtherEngine(format!(
            "{} is to be made with {}, but this gaitmap is built with {}",
            spec.name(),
            gaitmap_mujoco::engine::describe(spec.engine.as_deref()),
            gaitmap_mujoco::engine::describe(build.as_deref())
        )));
    }
    if spec.robot == robot.name && spec.robot_hash == robot.source.hash {
        return Ok(());
    }
    Err(RunError::OtherRobot(format!(
        "{} is of robot {} ({}), not {} ({})",
        spec.name(),
        spec.robot,
        spec.robot_hash,
        robot.name,
        robot.source.hash
    )))
}

/// The initial population: the neutral genome mutated by the initial operator.
struct Initial {
    neutral: Vec<f64>,
    mutation: GaussianMutation,
}

impl Initial {
    fn new(settings: &RunSettings, robot: &Robot) -> Result<Initial, RunError> {
        let me = &settings.map_elites;
        Ok(Initial {
            neutral: neutral_genome(robot),
            mutation: GaussianMutation::new(
                me.initial_mutation,
                me.initial_sigma,
                me.some_k,
                &genome_layout(robot),
            )?,
        })
    }

    /// A genome of the initial population into `child`.
    fn genome(&self, child: &mut Vec<f64>, rng: &mut Pcg64) -> Result<(), RunError> {
        Ok(self.mutation.mutate(&self.neutral, child, rng)?)
    }
}

/// One attempt at the run `spec` in `dir`, from `resume` or from the start: the progress
/// log streamed (taken up from the checkpoint's) and a checkpoint every
/// [`checkpoint::EVERY`] evaluations.
fn attempt(
    spec: &RunSpec,
    settings: &RunSettings,
    robot: &Robot,
    evaluator: &mut Evaluator,
    dir: &Path,
    resume: Option<&Checkpoint>,
    on_step: &(dyn Fn(&Step) -> Result<(), RunError> + Sync),
) -> Result<RunOutcome, RunError> {
    let kept = checkpoint::progress(dir);
    let key = checkpoint::run_key(spec, settings);
    let progress = std::cell::RefCell::new(match resume {
        Some(c) => logs::ProgressLog::resume(dir, &kept, c.progress_bytes)?,
        None => {
            checkpoint::remove(dir)?;
            logs::ProgressLog::create(dir)?
        }
    });
    let mut last = resume.map_or(0, |c| c.evaluations);
    let (clock, wall_before) = (Instant::now(), resume.map_or(0.0, |c| c.wall_s));
    let outcome = map_elites_from(
        spec,
        settings,
        robot,
        evaluator,
        resume,
        |step| {
            progress.borrow_mut().write(step)?;
            on_step(step)
        },
        |evaluations, make| {
            if evaluations >= last + checkpoint::EVERY {
                let state = make(checkpoint::Stamp {
                    run: &key,
                    progress_bytes: progress.borrow_mut().keep(&kept)?,
                    wall_s: wall_before + clock.elapsed().as_secs_f64(),
                });
                checkpoint::write(dir, &state)?;
                last = evaluations;
            }
            Ok(())
        },
    )?;
    progress.into_inner().finish()?;
    Ok(outcome)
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
    let new_evaluator = || {
        Evaluator::new(
            robot,
            model.clone(),
            settings.evaluation,
            settings.behaviour.behaviour_config(&settings.evaluation),
            settings.controller.phase_unit,
        )
    };
    // A checkpoint of this run resumes it; one that turns out not to fit is dropped and the
    // run starts again from nothing.
    let mut resume = checkpoint::read(dir, &checkpoint::run_key(spec, settings));
    let outcome = loop {
        let mut evaluator = new_evaluator()?;
        match attempt(
            spec,
            settings,
            robot,
            &mut evaluator,
            dir,
            resume.as_ref(),
            on_step,
        ) {
            Err(RunError::Checkpoint(_) | RunError::Emitter(EmitterError::State { .. }))
                if resume.is_some() =>
            {
                resume = None;
            }
            made => break made?,
        }
    };
    checkpoint::remove(dir)?;
    logs::write_archive(dir, &outcome.archive, &genome_layout(robot))?;
    if settings.map_elites.emitter != crate::emitter::EMITTERS[0].name {
        logs::write_emitters(dir, &outcome.emitters)?;
    }
    // A resumed run's time is the checkpoint's (its earlier processes' up to it) and this one's.
    let wall_s = resume.as_ref().map_or(0.0, |c| c.wall_s) + clock.elapsed().as_secs_f64();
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

    fn default_evaluator(robot: &Robot, model: &Arc<Model>) -> Evaluator {
        Evaluator::new(
            robot,
            model.clone(),
            EvaluationConfig::default(),
            BehaviourConfig::default(),
            crate::controller::PhaseUnit::Period,
        )
        .unwrap()
    }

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
            engine: gaitmap_mujoco::engine::tag(),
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
            let mut ev = default_evaluator(&robot, &model);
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

    /// The initial population is the same whatever the variant; from the map on, each
    /// variation and selection makes other children than the paper's loop.
    #[test]
    fn variants_share_the_initial_population_and_differ_after_it() {
        let (robot, model) = compile_robot("robot2").unwrap();
        let genomes = |variation: &str, selection: &str| {
            let settings = RunSettings {
                map_elites: crate::config::MapElitesSettings {
                    evaluations: 30,
                    initial_population: 10,
                    variation: variation.into(),
                    selection: selection.into(),
                    ..Default::default()
                },
                ..Default::default()
            };
            let mut ev = default_evaluator(&robot, &model);
            let mut genomes = Vec::new();
            // A fine map, so that the selection has several elites to choose from.
            let fine = RunSpec {
                resolution: 40,
                ..spec(MutationOperator::AllHard)
            };
            map_elites(&fine, &settings, &robot, &mut ev, |s| {
                genomes.push(s.genome.to_vec());
                Ok(())
            })
            .unwrap();
            genomes
        };
        let paper = genomes("gaussian", "uniform");
        assert_eq!(paper.len(), 30);
        for (variation, selection) in [
            ("iso-line-dd", "uniform"),
            ("cauchy", "uniform"),
            ("gaussian", "curiosity"),
        ] {
            let other = genomes(variation, selection);
            assert_eq!(other[..10], paper[..10], "{variation}/{selection}");
            assert_ne!(other[10..], paper[10..], "{variation}/{selection}");
        }
    }
}
