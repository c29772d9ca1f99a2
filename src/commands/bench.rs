//! `gaitmap bench`: pipeline throughput against the physics limit, and scaling with
//! threads. A thin wrapper over [`crate::bench`].

use crate::bench::{self, BenchOptions};
use crate::morphology::ROBOT_NAMES;

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap bench                         # every robot, ~10 s per side and measurement\n  \
    gaitmap bench --robot robot3 --seconds 30 --json\n  \
    gaitmap bench --robot robot2 --memory 20000   # also one worker's memory over a long run\n\n\
    Build with --release: a debug build measures the debug build.")]
pub struct Args {
    /// Robot to measure [default: all four]
    #[arg(long)]
    pub robot: Option<String>,
    /// Seconds aimed at for each side (raw, pipeline) of each measurement
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Threads of the parallel measurement [default: all cores]
    #[arg(long)]
    pub threads: Option<usize>,
    /// Rounds per measurement, alternating which side goes first
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..))]
    pub rounds: u32,
    /// Also trace one worker's resident memory over a run of this many evaluations
    #[arg(long, default_value_t = 0)]
    pub memory: u64,
    /// Print one JSON object instead of the text report
    #[arg(long)]
    pub json: bool,
}

/// `--memory`, checked before the measurements: the run's own check comes after them and
/// names the sweep's flags.
fn check_memory(evaluations: u64) -> anyhow::Result<()> {
    let initial = crate::config::Config::default()
        .map_elites
        .initial_population;
    let most = crate::config::MAX_EVALUATIONS;
    if evaluations != 0 && !(initial < evaluations && evaluations <= most) {
        anyhow::bail!(
            "--memory {evaluations}: the memory trace needs more evaluations than the initial population ({initial}) and at most {most} (0: no trace)"
        );
    }
    Ok(())
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let robots = match &args.robot {
        Some(r) => {
            super::eval::robot_arg(r)?;
            vec![r.clone()]
        }
        None => ROBOT_NAMES
            .iter()
            .map(std::string::ToString::to_string)
            .collect(),
    };
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        anyhow::bail!("--seconds must be a positive number");
    }
    check_memory(args.memory)?;
    let threads = super::threads_flag(args.threads)?.unwrap_or_else(crate::provenance::cores);
    let options = BenchOptions {
        robots,
        seconds: args.seconds,
        threads,
        rounds: args.rounds as usize,
        memory_evaluations: args.memory,
    };
    let json = args.json;
    let report = bench::run(&options, &|line| {
        if !json {
            eprintln!("{line}");
        }
    })?;
    if json {
        println!("{}", serde_json::to_string(&report)?);
        return Ok(());
    }
    print_report(&report);
    Ok(())
}

/// The text report of `gaitmap bench`.
fn print_report(report: &bench::BenchReport) {
    println!("MuJoCo {}, {} threads", report.mujoco, report.threads);
    println!(
        "{:<8} {:>16} {:>16} {:>8} {:>18} {:>8}",
        "robot",
        "raw steps/s",
        "pipeline steps/s",
        "ratio",
        format!("pipeline x{}", report.threads),
        "scaling"
    );
    for ((s, p), scaling) in report
        .single
        .iter()
        .zip(&report.parallel)
        .zip(&report.scalings)
    {
        println!(
            "{:<8} {:>16.0} {:>16.0} {:>8.4} {:>18.0} {:>8.3}",
            s.robot,
            s.raw_steps_per_s,
            s.pipeline_steps_per_s,
            s.ratio,
            p.pipeline_steps_per_s,
            scaling
        );
    }
    println!(
        "worst robot: ratio {:.4}, scaling with {} threads {:.3} (ratios are medians of paired rounds)",
        report.ratio, report.threads, report.scaling
    );
    println!(
        "paper preset: {:.0} core-hours at these single-thread rates",
        report.paper_core_hours
    );
    let c = &report.cma_me;
    println!(
        "CMA-ME emitter on {}'s {} genes (λ {}): {:.1} µs per candidate for ask and tell, {:.3} % of an evaluation",
        c.robot,
        c.genes,
        c.lambda,
        c.us_per_candidate,
        100.0 * c.share_of_evaluation
    );
    if let Some(m) = &report.memory {
        println!(
            "memory of one worker over {} evaluations ({}): growth {} KiB after the initial population; samples (evaluation, KiB): {:?}",
            m.evaluations, m.robot, m.growth_kib, m.rss_kib
        );
    }
}
