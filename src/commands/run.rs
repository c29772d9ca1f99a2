//! `gaitmap run`: one MAP-Elites run into one folder (the same files as a sweep's run
//! folder). A thin wrapper over [`crate::run::run_in_dir`].

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::config::Config;
use crate::identity::{RunSpec, derive_seed, identity};
use crate::logs::{self, Completion, Done};
use crate::mutation::MutationOperator;
use crate::run::{self, compile_robot};

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap run --robot robot3 --resolution 7 --sigma 0.4 --mutation some-soft --out results/one\n  \
    gaitmap run --evaluations 300 --seed 5 --out /tmp/quick-run")]
pub struct Args {
    /// Robot: robot2, robot3, robot4, robot5, or the path of a robot description (.toml)
    #[arg(long, default_value = "robot2")]
    pub robot: String,
    /// Map resolution r (an r × r grid)
    #[arg(long, default_value_t = 5)]
    pub resolution: u32,
    /// Mutation standard deviation σ
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    pub sigma: f64,
    /// Mutation operator
    #[arg(long, value_enum, default_value_t = MutationOperator::AllHard)]
    pub mutation: MutationOperator,
    /// Evaluation budget, the initial population included [default: 20000 or the config's]
    #[arg(long)]
    pub evaluations: Option<u64>,
    /// Seed of the run [default: derived from the master seed and the run's identity, as
    /// run 0 of a sweep]
    #[arg(long)]
    pub seed: Option<u64>,
    /// TOML configuration (its evaluation, behaviour, map_elites and controller tables and
    /// sweep.master_seed are used), e.g. configs/example.toml
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output folder
    #[arg(long, default_value = "results/run")]
    pub out: PathBuf,
    /// Accept a budget below the initial population (then σ and the operator change
    /// nothing; for tests and timings)
    #[arg(long)]
    pub allow_short_budget: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut config = match &args.config {
        Some(path) => Config::from_file(path)?,
        None => Config::default(),
    };
    if let Some(e) = args.evaluations {
        config.map_elites.evaluations = e;
    }
    let settings = config.run_settings();
    settings.validate()?;
    settings.check_budget(args.allow_short_budget)?;
    let mutation = args.mutation;
    let (robot, model) = compile_robot(&args.robot)?;
    let identity = identity(
        &robot.seed_key(),
        args.sigma,
        args.resolution,
        mutation,
        &Default::default(),
        0,
    );
    let spec = RunSpec {
        factors: Default::default(),
        robot: robot.name.clone(),
        robot_hash: robot.source.hash.clone(),
        resolution: args.resolution,
        sigma: args.sigma,
        mutation,
        run: 0,
        seed: args
            .seed
            .unwrap_or_else(|| derive_seed(config.sweep.master_seed, &identity)),
        engine: gaitmap_mujoco::engine::tag(),
    };
    spec.validate()?;
    prepare(&args.out, &spec, &settings)?;
    // One writer per folder, as in a sweep.
    let claims = crate::sweep::claim::Claims::start()
        .map_err(|e| anyhow::anyhow!("cannot start the thread that renews the run's claim: {e}"))?;
    let claim = claims.acquire(&args.out)?;
    super::signals::end_with_resume_hint("the run is incomplete", &super::signals::this_command());
    eprintln!(
        "run {} (seed {}), {} evaluations into {}",
        spec.name(),
        spec.seed,
        settings.map_elites.evaluations,
        args.out.display()
    );
    let done = run::run_in_dir(&spec, &settings, &robot, model, &args.out, &|_| {
        crate::sweep::stop_unless_owned(&claim)
    })?;
    claim.verify()?;
    println!(
        "{}: {} evaluations ({}), precision {:.4}, coverage {:.4}, reliability {:.4}, \
         qd_score {:.3}, max fitness {:.3}, {} unstable, {:.1} s",
        spec.name(),
        done.evaluations,
        done.stop_reason.name(),
        done.precision,
        done.coverage,
        done.reliability,
        done.qd_score,
        done.max_fitness,
        done.unstable_evaluations,
        done.wall_s
    );
    Ok(())
}

/// Makes `out` ready: refuses a folder holding a finished run, clears a partial one
/// (only the files a run writes), and checks it is writable.
fn prepare(
    out: &Path,
    spec: &RunSpec,
    settings: &crate::config::RunSettings,
) -> anyhow::Result<()> {
    if out.join(logs::DONE_FILE).exists() {
        let what = match Done::read_valid(out, spec, settings) {
            Completion::Finished(_) => "this finished run",
            _ => "a finished run",
        };
        anyhow::bail!(
            "{} already holds {what}; choose another --out",
            out.display()
        );
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create output folder {}", out.display()))?;
    crate::sweep::check_writable(out)?;
    Ok(())
}
