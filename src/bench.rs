//! The throughput benchmark of `gaitmap bench`: how close the full MAP-Elites pipeline
//! (evaluation, descriptors, archive, measures, CSV logs) comes to the physics limit, a
//! bare loop of `mj_step` with the same set-point computation, and how it scales with
//! threads.
//!
//! Both sides simulate exactly the same thing: the pipeline run records the genomes it
//! evaluates, and the bare loop replays them from the same initial state, so the physics
//! (contacts, solver iterations) is identical and the ratio measures only what gaitmap
//! adds. Rounds alternate which side goes first, to cancel drift of the machine. Not a
//! test: it prints ratios measured side by side in one run.

use std::path::Path;
use std::sync::{Arc, Barrier, Mutex};
use std::time::Instant;

use serde::Serialize;

use crate::config::{Config, RunSettings};
use crate::controller::Controller;
use crate::identity::RunSpec;
use crate::morphology::Robot;
use crate::mutation::MutationOperator;
use crate::run::{RunError, compile_robot, run_in_dir};
use crate::stats::median;
use crate::sweep::{Preset, plan};
use gaitmap_mujoco::{Model, Simulation};

/// What to measure.
/// Why a benchmark could not be made.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Log(#[from] crate::logs::LogError),
    /// The bare replay of the pipeline's genomes failed.
    #[error("the bare mj_step replay failed: {0}")]
    Replay(RunError),
    /// The two sides of a measurement did not simulate the same steps.
    #[error("benchmark sides differ: pipeline {pipeline} steps, raw {raw}")]
    SidesDiffer { pipeline: u64, raw: u64 },
}

#[derive(Debug, Clone)]
pub struct BenchOptions {
    pub robots: Vec<String>,
    /// Wall time aimed at for each side of each measurement.
    pub seconds: f64,
    /// Threads of the parallel measurement.
    pub threads: usize,
    /// Rounds per measurement (alternating order; the ratio is their median).
    pub rounds: usize,
    /// Evaluations of the memory run (0: skip it).
    pub memory_evaluations: u64,
}

/// Steps per second of both sides for one robot.
#[derive(Debug, Clone, Serialize)]
pub struct Throughput {
    pub robot: String,
    pub threads: usize,
    pub raw_steps_per_s: f64,
    pub pipeline_steps_per_s: f64,
    /// pipeline ÷ raw.
    pub ratio: f64,
    pub steps: u64,
}

/// Resident memory of one long run, sampled as it goes.
#[derive(Debug, Clone, Serialize)]
pub struct MemoryTrace {
    pub robot: String,
    pub evaluations: u64,
    /// (evaluation, VmRSS KiB) every 5 % of the run.
    pub rss_kib: Vec<(u64, u64)>,
    /// Growth from the end of the initial population to the end, KiB.
    pub growth_kib: i64,
}

#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// Single thread, summed over the robots measured.
    pub raw_steps_per_s: f64,
    pub pipeline_steps_per_s: f64,
    /// Pipeline ÷ raw on one thread: the worst robot's (each robot's is the median of its
    /// rounds' paired ratios).
    pub ratio: f64,
    pub threads: usize,
    /// Pipeline throughput with `threads` workers ÷ with one: the worst robot's (each the
    /// median over rounds).
    pub scaling: f64,
    /// Per robot, like `scaling`.
    pub scalings: Vec<f64>,
    pub single: Vec<Throughput>,
    pub parallel: Vec<Throughput>,
    /// The `paper` preset at the measured single-thread pipeline rates.
    pub paper_core_hours: f64,
    pub memory: Option<MemoryTrace>,
    /// What CMA-ME's emitter machinery costs per candidate on robot5's genome.
    pub cma_me: EmitterCost,
    pub mujoco: String,
}

/// The cost of an emitter's ask and tell per candidate, beside an evaluation's.
#[derive(Debug, Clone, Serialize)]
pub struct EmitterCost {
    pub robot: String,
    pub genes: usize,
    /// Candidates per batch (pyribs' default λ for the genome).
    pub lambda: usize,
    /// Microseconds of ask + tell per candidate (no evaluation).
    pub us_per_candidate: f64,
    /// The same as a share of one evaluation at the robot's measured single-thread
    /// pipeline rate (or, when the robot was not measured, the sweep's projection rate).
    pub share_of_evaluation: f64,
}

/// CMA-ME's ask and tell on `robot`'s genome, timed for about a second on a 9 × 9 map
/// with outcomes made up from random behaviours and fitnesses, beside one evaluation of
/// the robot at `steps_per_s`.
pub fn cma_me_cost(robot: &str, steps_per_s: f64) -> Result<EmitterCost, BenchError> {
    use crate::emitter::{Batch, Outcome, Scheduler};
    use rand::{RngExt, SeedableRng};
    let (robot, model) = compile_robot(robot)?;
    let layout = crate::controller::genome_layout(&robot);
    let settings = RunSettings::default();
    let me = &settings.map_elites;
    let mut archive = crate::archive::Archive::new(crate::run::grid_at(&settings, 9));
    archive.insert(&crate::controller::neutral_genome(&robot), 0.0, 0.0, 1.0);
    let cells = archive.grid().cells();
    let setup = me.emitter_setup(MutationOperator::AllHard, 0.4, &layout, cells);
    let emitter_error = |e: crate::emitter::EmitterError| BenchError::Run(e.into());
    let mut scheduler = Scheduler::new("cma-me", 1, setup, 1).map_err(emitter_error)?;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
    let mut made = rand_pcg::Pcg64::seed_from_u64(2);
    let (mut batch, mut outcomes) = (Batch::default(), Vec::new());
    let (mut candidates, mut lambda) = (0u64, 0);
    let clock = Instant::now();
    while clock.elapsed().as_secs_f64() < 1.0 {
        scheduler
            .ask(&archive, &mut rng, &mut batch)
            .map_err(emitter_error)?;
        lambda = batch.len();
        outcomes.clear();
        for k in 0..batch.len() {
            let b = [made.random_range(-3.0..3.0), made.random_range(-0.75..0.75)];
            let fitness = made.random_range(0.0..10.0);
            outcomes.push(Outcome::insert(
                &mut archive,
                batch.genome(k),
                b,
                fitness,
                false,
            ));
        }
        scheduler
            .tell(&archive, &batch, &outcomes, &mut rng)
            .map_err(emitter_error)?;
        candidates += batch.len() as u64;
    }
    let us = clock.elapsed().as_secs_f64() * 1e6 / candidates as f64;
    let steps = settings
        .evaluation
        .steps_per_evaluation(model.timestep_s())
        .map_err(|e| BenchError::Run(e.into()))? as f64;
    Ok(EmitterCost {
        robot: robot.name.clone(),
        genes: layout.len(),
        lambda,
        us_per_candidate: us,
        share_of_evaluation: us * 1e-6 / (steps / steps_per_s),
    })
}

/// The physics limit: a bare simulation stepped with the same set points, replaying the
/// genomes the pipeline evaluates.
struct Replay {
    sim: Simulation,
    controller: Controller,
    steps_per_evaluation: u32,
    dt_s: f64,
    seconds: f64,
    error: Option<RunError>,
}

impl Replay {
    fn new(robot: &Robot, model: &Arc<Model>, settings: &RunSettings) -> Result<Replay, RunError> {
        Ok(Replay {
            sim: Simulation::new(model.clone())?,
            controller: Controller::new(
                robot,
                model,
                settings.evaluation.period_s,
                settings.controller.phase_unit,
            )?,
            steps_per_evaluation: settings
                .evaluation
                .steps_per_evaluation(model.timestep_s())? as u32,
            dt_s: model.timestep_s(),
            seconds: 0.0,
            error: None,
        })
    }

    /// One evaluation's worth of bare steps of `genome`, timed. After an error the replay
    /// does nothing more: the error is reported when the run ends.
    fn evaluate(&mut self, robot: &str, genome: &[f64]) {
        if self.error.is_some() {
            return;
        }
        let clock = Instant::now();
        let gait = match self.controller.gait(robot, genome) {
            Ok(g) => g,
            Err(e) => {
                self.error = Some(crate::evaluation::EvalError::from(e).into());
                return;
            }
        };
        for k in 0..self.steps_per_evaluation {
            gait.set_points(f64::from(k) * self.dt_s, self.sim.ctrl_mut());
            if let Err(e) = self.sim.step(1) {
                self.error = Some(e.into());
                return;
            }
        }
        self.seconds += clock.elapsed().as_secs_f64();
    }
}

/// Steps and seconds of both sides of one paired run.
#[derive(Debug, Clone, Copy)]
struct Paired {
    steps: u64,
    pipeline_s: f64,
    raw_s: f64,
}

/// A real MAP-Elites run into a temporary folder, with the bare replay of each evaluation
/// right after it on the same thread: both sides see the same moments of the machine, so
/// a noisy neighbour slows both alike. The pipeline's time is the run's wall time less
/// the replay's.
fn paired_run(
    robot: &Robot,
    model: &Arc<Model>,
    settings: &RunSettings,
    seed: u64,
    dir: &Path,
) -> Result<Paired, BenchError> {
    let spec = RunSpec {
        factors: Default::default(),
        robot: robot.name.clone(),
        robot_hash: robot.source.hash.clone(),
        resolution: 9,
        sigma: 0.2,
        mutation: MutationOperator::AllSoft,
        run: 0,
        seed,
        engine: gaitmap_mujoco::engine::tag(),
    };
    std::fs::create_dir_all(dir).map_err(|source| crate::logs::LogError::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let replay = Mutex::new(Replay::new(robot, model, settings)?);
    let clock = Instant::now();
    let done = run_in_dir(&spec, settings, robot, model.clone(), dir, &|step| {
        replay
            .lock()
            .expect("no panics while held")
            .evaluate(&robot.name, step.genome);
        Ok(())
    })?;
    let wall_s = clock.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(dir);
    let replay = replay.into_inner().expect("no panics while held");
    if let Some(e) = replay.error {
        return Err(BenchError::Replay(e));
    }
    if replay.sim.steps() != done.physics_steps {
        return Err(BenchError::SidesDiffer {
            pipeline: done.physics_steps,
            raw: replay.sim.steps(),
        });
    }
    Ok(Paired {
        steps: done.physics_steps,
        pipeline_s: wall_s - replay.seconds,
        raw_s: replay.seconds,
    })
}

/// `threads` paired runs side by side, started together.
fn paired_parallel(
    robot: &Robot,
    model: &Arc<Model>,
    settings: &RunSettings,
    threads: usize,
    seed: u64,
    dir: &Path,
) -> Result<Vec<Paired>, BenchError> {
    let barrier = Barrier::new(threads);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|w| {
                let barrier = &barrier;
                scope.spawn(move || {
                    barrier.wait();
                    paired_run(
                        robot,
                        model,
                        settings,
                        seed + 1000 * w as u64,
                        &dir.join(format!("worker{w}")),
                    )
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("bench worker panicked"))
            .collect()
    })
}

/// Rates summed over the workers of each round; ratio and rates are medians over rounds.
fn throughput(robot: &str, threads: usize, rounds: &[Vec<Paired>]) -> Throughput {
    let rate = |round: &Vec<Paired>, side: fn(&Paired) -> f64| -> f64 {
        round.iter().map(|p| p.steps as f64 / side(p)).sum()
    };
    let raw: Vec<f64> = rounds.iter().map(|r| rate(r, |p| p.raw_s)).collect();
    let pipeline: Vec<f64> = rounds.iter().map(|r| rate(r, |p| p.pipeline_s)).collect();
    let ratios = raw.iter().zip(&pipeline).map(|(r, p)| p / r).collect();
    Throughput {
        robot: robot.to_string(),
        threads,
        raw_steps_per_s: median(raw),
        pipeline_steps_per_s: median(pipeline),
        ratio: median(ratios),
        steps: rounds.iter().flatten().map(|p| p.steps).sum(),
    }
}

/// Runs the benchmark. `progress` gets one line per finished measurement.
pub fn run(options: &BenchOptions, progress: &dyn Fn(&str)) -> Result<BenchReport, BenchError> {
    let tmp = std::env::temp_dir().join(format!("gaitmap-bench-{}", std::process::id()));
    let mut single = Vec::new();
    let mut parallel = Vec::new();
    for name in &options.robots {
        let (one, many) = bench_robot(name, options, &tmp, progress)?;
        single.push(one);
        parallel.push(many);
    }
    let _ = std::fs::remove_dir_all(&tmp);

    let sum = |v: &[Throughput], f: fn(&Throughput) -> f64| v.iter().map(f).sum::<f64>();
    let worst = |v: &mut dyn Iterator<Item = f64>| v.fold(f64::INFINITY, f64::min);
    let scalings: Vec<f64> = parallel.iter().map(|(_, s)| *s).collect();
    let parallel: Vec<Throughput> = parallel.into_iter().map(|(t, _)| t).collect();

    let paper_core_hours = paper_core_hours(&single);

    let memory = if options.memory_evaluations > 0 {
        let name = options.robots.first().map_or("robot2", String::as_str);
        let trace = memory_trace(name, options.memory_evaluations, &tmp.join("memory"))?;
        let _ = std::fs::remove_dir_all(&tmp);
        progress(&format!(
            "{name}, memory over {} evaluations: {:?} KiB, growth {} KiB",
            trace.evaluations, trace.rss_kib, trace.growth_kib
        ));
        Some(trace)
    } else {
        None
    };

    let robot5_rate = single
        .iter()
        .find(|t| t.robot == "robot5")
        .map_or(crate::sweep::cost::steps_per_s("robot5"), |t| {
            t.pipeline_steps_per_s
        });
    let cma_me = cma_me_cost("robot5", robot5_rate)?;
    progress(&format!(
        "CMA-ME on robot5's {} genes (λ {}): {:.1} µs per candidate for ask and tell, {:.3} % of an evaluation",
        cma_me.genes,
        cma_me.lambda,
        cma_me.us_per_candidate,
        100.0 * cma_me.share_of_evaluation
    ));

    Ok(BenchReport {
        cma_me,
        raw_steps_per_s: sum(&single, |t| t.raw_steps_per_s),
        pipeline_steps_per_s: sum(&single, |t| t.pipeline_steps_per_s),
        ratio: worst(&mut single.iter().map(|t| t.ratio)),
        threads: options.threads,
        scaling: worst(&mut scalings.iter().copied()),
        scalings,
        single,
        parallel,
        paper_core_hours,
        memory,
        mujoco: gaitmap_mujoco::version_string(),
    })
}

/// One robot's single-thread throughput, and its throughput on `options.threads` threads
/// with the scaling over the single thread (the median over rounds).
fn bench_robot(
    name: &str,
    options: &BenchOptions,
    tmp: &Path,
    progress: &dyn Fn(&str),
) -> Result<(Throughput, (Throughput, f64)), BenchError> {
    let (robot, model) = compile_robot(name)?;
    // Size the runs from a short calibration so each side takes about `seconds`.
    let mut config = Config::default();
    config.map_elites.evaluations = 120;
    let mut calibration = Replay::new(&robot, &model, &config.run_settings())?;
    let neutral = crate::controller::neutral_genome(&robot);
    for _ in 0..20 {
        calibration.evaluate(&robot.name, &neutral);
    }
    let steps_per_s = calibration.sim.steps() as f64 / calibration.seconds;
    let evaluations =
        (options.seconds * steps_per_s / 640.0 / options.rounds as f64).max(120.0) as u64;
    config.map_elites.evaluations = evaluations;
    let settings = config.run_settings();

    // Single and parallel rounds alternate, so the scaling compares like moments too.
    let mut single_rounds = Vec::new();
    let mut parallel_rounds = Vec::new();
    let mut scalings = Vec::new();
    for round in 0..options.rounds as u64 {
        let one = paired_run(&robot, &model, &settings, 1 + round, &tmp.join("single"))?;
        let many = paired_parallel(&robot, &model, &settings, options.threads, 100 + round, tmp)?;
        let many_rate: f64 = many.iter().map(|p| p.steps as f64 / p.pipeline_s).sum();
        scalings.push(many_rate / (one.steps as f64 / one.pipeline_s));
        single_rounds.push(vec![one]);
        parallel_rounds.push(many);
    }
    let one = throughput(name, 1, &single_rounds);
    let per_round: Vec<String> = single_rounds
        .iter()
        .map(|r| format!("{:.3}", r[0].raw_s / r[0].pipeline_s))
        .collect();
    progress(&format!(
        "{name}, 1 thread: raw {:.0} steps/s, pipeline {:.0} steps/s, ratio {:.4} (rounds {}; {evaluations} evaluations each)",
        one.raw_steps_per_s,
        one.pipeline_steps_per_s,
        one.ratio,
        per_round.join(" "),
    ));
    let many = throughput(name, options.threads, &parallel_rounds);
    let scaling = median(scalings);
    progress(&format!(
        "{name}, {} threads: raw {:.0} steps/s, pipeline {:.0} steps/s, ratio {:.4}, scaling {scaling:.3}",
        options.threads, many.raw_steps_per_s, many.pipeline_steps_per_s, many.ratio
    ));
    Ok((one, (many, scaling)))
}

/// Core-hours of the paper preset at the measured single-thread pipeline rates (robots
/// not measured here are projected at the mean rate).
fn paper_core_hours(single: &[Throughput]) -> f64 {
    let mean_rate =
        single.iter().map(|t| t.pipeline_steps_per_s).sum::<f64>() / single.len() as f64;
    let paper = Preset::Paper.config();
    let per_run = paper.map_elites.evaluations as f64 * 640.0;
    plan(&paper)
        .iter()
        .map(|spec| {
            let rate = single
                .iter()
                .find(|t| t.robot == spec.robot)
                .map_or(mean_rate, |t| t.pipeline_steps_per_s);
            per_run / rate / 3600.0
        })
        .sum()
}

/// One worker's resident memory over a long run through the real code path.
fn memory_trace(name: &str, evaluations: u64, dir: &Path) -> Result<MemoryTrace, BenchError> {
    let (robot, model) = compile_robot(name)?;
    let mut config = Config::default();
    config.map_elites.evaluations = evaluations;
    let settings = config.run_settings();
    let every = (evaluations / 20).max(1);
    let samples = Mutex::new(Vec::new());
    std::fs::create_dir_all(dir).map_err(|source| crate::logs::LogError::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let spec = RunSpec {
        factors: Default::default(),
        robot: robot.name.clone(),
        robot_hash: robot.source.hash.clone(),
        resolution: 9,
        sigma: 0.4,
        mutation: MutationOperator::AllSoft,
        run: 0,
        seed: 7,
        engine: gaitmap_mujoco::engine::tag(),
    };
    run_in_dir(&spec, &settings, &robot, model, dir, &|step| {
        if step.evaluation % every == 0
            && let Some(rss) = crate::provenance::rss_kib()
        {
            samples
                .lock()
                .expect("no panics while held")
                .push((step.evaluation, rss));
        }
        Ok(())
    })?;
    let rss_kib = samples.into_inner().expect("no panics while held");
    let after_initial = rss_kib
        .iter()
        .find(|(e, _)| *e > settings.map_elites.initial_population)
        .or(rss_kib.first())
        .map_or(0, |s| s.1);
    let last = rss_kib.last().map_or(0, |s| s.1);
    Ok(MemoryTrace {
        robot: name.to_string(),
        evaluations,
        rss_kib,
        growth_kib: last as i64 - after_initial as i64,
    })
}
