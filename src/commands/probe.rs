//! `gaitmap probe`: what a robot can reach, before a sweep. A thin wrapper over
//! [`crate::probe`]: MAP-Elites runs on a fine grid, then the envelope of the elites, the
//! share of the configured map they cover, tilts and instabilities, and extents that would
//! fit the robot.

use std::io::IsTerminal;
use std::path::PathBuf;

use crate::config::Config;
use crate::mutation::MutationOperator;
use crate::probe::{self, ProbeOptions, ProbeReport};
use crate::run::compile_robot;

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap probe --robot robot3                     # 2 runs × 5000 evaluations, σ 0.4\n  \
    gaitmap probe --robot robot5 --runs 4 --evaluations 20000 --threads 2\n  \
    gaitmap probe --robot robot2 --json > robot2-probe.json\n  \
    gaitmap probe --robot robot3 --sigma 0.05 --evaluations 1200 --step-mutations all-hard,some-hard\n\n\
    The fine grid spans twice the configured map's extents (the [map_elites] extents of\n\
    --config, or the paper's ±3 rad/s × ±0.75 m/s), so the envelope can lie beyond them.")]
pub struct Args {
    /// Robot: robot2, robot3, robot4, robot5, or the path of a robot description (.toml)
    #[arg(long)]
    pub robot: String,
    /// MAP-Elites runs (each with its own seed)
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub runs: u32,
    /// Evaluations per run, the initial population included
    #[arg(long, default_value_t = 5000, value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    pub evaluations: u64,
    /// Mutation standard deviation σ
    #[arg(long, default_value_t = 0.4, allow_hyphen_values = true)]
    pub sigma: f64,
    /// Mutation operator: all-hard, all-soft, some-hard or some-soft
    #[arg(long, default_value = "all-hard")]
    pub mutation: String,
    /// Resolution of the fine grid the runs fill
    #[arg(long, default_value_t = 40, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub fine_resolution: u32,
    /// Worker threads [default: all cores, at most one per run]
    #[arg(long)]
    pub threads: Option<usize>,
    /// Elites of each run re-evaluated for the descriptor-noise and mutation-step lines
    /// (0: skip them)
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(0..=1000))]
    pub noise_elites: u32,
    /// Re-evaluations of each (each from another starting state), and mutants per step σ
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(2..=1000))]
    pub noise_repeats: u32,
    /// The σ values whose one-mutation steps are measured, comma-separated
    #[arg(long, value_delimiter = ',', default_value = "0.05,0.2,0.8")]
    pub step_sigmas: Vec<f64>,
    /// The operators whose one-mutation steps are measured, comma-separated
    /// [default: --mutation]
    #[arg(long, value_delimiter = ',')]
    pub step_mutations: Vec<String>,
    /// TOML configuration (its evaluation, behaviour, map_elites and controller tables and
    /// sweep.master_seed are used), e.g. configs/example.toml [default: the
    /// presets' settings, with map_elites.some_k = 4 and controller.phase_unit = radian]
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Print one JSON object instead of the text report
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let config = match &args.config {
        Some(path) => Config::from_file(path)?,
        // As a sweep without --config: the presets' readings of what the paper leaves open.
        None => crate::sweep::Preset::Paper.config(),
    };
    let settings = config.run_settings();
    settings.validate()?;
    crate::config::check_sigma(args.sigma)?;
    for &s in &args.step_sigmas {
        crate::config::check_sigma(s)?;
    }
    let mutation: MutationOperator = args.mutation.parse()?;
    let step_mutations = if args.step_mutations.is_empty() {
        vec![mutation]
    } else {
        args.step_mutations
            .iter()
            .map(|m| m.parse())
            .collect::<Result<Vec<MutationOperator>, _>>()?
    };
    let (robot, model) = compile_robot(&args.robot)?;
    let threads = super::threads_flag(args.threads)?
        .unwrap_or_else(|| crate::provenance::cores().min(args.runs as usize));
    let options = ProbeOptions {
        runs: args.runs,
        evaluations: args.evaluations,
        sigma: args.sigma,
        mutation,
        resolution: args.fine_resolution,
        map_resolutions: vec![5, 7, 9],
        threads,
        master_seed: config.sweep.master_seed,
        noise_elites: args.noise_elites as usize,
        noise_repeats: args.noise_repeats as usize,
        step_sigmas: args.step_sigmas.clone(),
        step_mutations,
    };
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(args.evaluations * u64::from(args.runs));
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "probe {msg} [{bar:30}] {pos}/{len} evaluations, {elapsed} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_message(robot.name.clone());
        Some(bar)
    } else {
        eprintln!(
            "probe {}: {} runs × {} evaluations on {} threads",
            robot.name, args.runs, args.evaluations, threads
        );
        None
    };
    eprintln!(
        "probe: map_elites.some_k = {}, controller.phase_unit = {} (docs/readings.md)",
        settings.map_elites.some_k, settings.controller.phase_unit
    );
    let report = probe::probe(&robot, model, &settings, &options, &|p| {
        if let Some(bar) = &bar {
            bar.set_position(p.evaluations_done);
        }
    })?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", render(&report));
    }
    Ok(())
}

/// The text report.
pub fn render(r: &ProbeReport) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let [tlo, thi] = r.turn_rate_extent;
    let [flo, fhi] = r.forward_speed_extent;
    let _ = writeln!(
        s,
        "{}: {} runs × {} evaluations, σ {} {}, on a {}×{} grid over twice the map",
        r.robot,
        r.runs.len(),
        r.evaluations_per_run,
        r.sigma,
        r.mutation,
        r.fine_resolution,
        r.fine_resolution
    );
    let _ = writeln!(
        s,
        "  turn rate      {:+.2} … {:+.2} rad/s   (map {tlo:+} … {thi:+})",
        r.turn_rate.min, r.turn_rate.max
    );
    let _ = writeln!(
        s,
        "  forward speed  {:+.3} … {:+.3} m/s   (map {flo:+} … {fhi:+})",
        r.forward_speed.min, r.forward_speed.max
    );
    for reach in &r.reach {
        let _ = writeln!(
            s,
            "  map cells reached at {0}×{0}: {1:.2} (all runs together), {2:.2} (median run)",
            reach.resolution, reach.union, reach.median_run
        );
    }
    for reach in &r.initial_reach {
        let _ = writeln!(
            s,
            "  map cells the {1} initial genomes reach at {0}×{0}: {2:.2} (median run)",
            reach.resolution, r.initial_population, reach.median_run
        );
    }
    if let Some(sens) = &r.sensitivity {
        sensitivity_lines(&mut s, r, sens);
    }
    let _ = writeln!(
        s,
        "  runs ended by the tilt rule: {} of {}; tilted evaluations: {:.1} per 1000; unstable (BADQACC): {}",
        r.tilted_stops,
        r.runs.len(),
        r.tilted_per_1000,
        r.unstable_evaluations
    );
    let _ = writeln!(
        s,
        "  median precision (fine map): {:.2}",
        r.median_precision
    );
    let _ = writeln!(
        s,
        "  extents that would fit: turn_rate_extent = [{}, {}], forward_speed_extent = [{}, {}]",
        r.suggested_turn_rate_extent[0],
        r.suggested_turn_rate_extent[1],
        r.suggested_forward_speed_extent[0],
        r.suggested_forward_speed_extent[1]
    );
    s
}

/// The descriptor-noise line (in cell widths at each of the report's map resolutions), the
/// fitness-noise line, and one line per mutation step.
fn sensitivity_lines(s: &mut String, r: &ProbeReport, sens: &crate::probe::Sensitivity) {
    use std::fmt::Write;
    let widths = |x: f64, [lo, hi]: [f64; 2]| -> String {
        r.reach
            .iter()
            .map(|reach| format!("{:.2}", x * f64::from(reach.resolution) / (hi - lo)))
            .collect::<Vec<_>>()
            .join("/")
    };
    let at: Vec<String> = r.reach.iter().map(|x| x.resolution.to_string()).collect();
    let at = at.join("/");
    let _ = writeln!(
        s,
        "  descriptor noise (sd over {} re-evaluations of {} elites, each after another elite): \
         b_T {:.3} rad/s = {} cells, b_F {:.3} m/s = {} cells at {at}",
        sens.repeats,
        sens.elites,
        sens.noise_turn_rate,
        widths(sens.noise_turn_rate, r.turn_rate_extent),
        sens.noise_forward_speed,
        widths(sens.noise_forward_speed, r.forward_speed_extent),
    );
    let _ = writeln!(
        s,
        "  fitness noise: sd {:.2} over the same re-evaluations; an elite's stored fitness minus \
         their mean: {:+.2} (a cell keeps its luckiest try)",
        sens.noise_fitness, sens.fitness_excess,
    );
    for step in &sens.steps {
        let leaves: Vec<String> = step
            .leaves_cell
            .iter()
            .map(|c| format!("{:.2}", c.share))
            .collect();
        let _ = writeln!(
            s,
            "  one {} mutation at σ {}: median |Δb_T| {:.3} rad/s = {} cells, |Δb_F| {:.3} m/s = {} cells at {at}; \
             to another cell: {} of the mutants",
            step.mutation,
            step.sigma,
            step.turn_rate,
            widths(step.turn_rate, r.turn_rate_extent),
            step.forward_speed,
            widths(step.forward_speed, r.forward_speed_extent),
            leaves.join("/"),
        );
    }
}
