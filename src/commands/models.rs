//! `gaitmap models`: writes the robots' MJCF files (the four built-in ones are checked in
//! under `models/`), checks that the files are what the generator writes, or lists the
//! robots.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use crate::controller::neutral_genome;
use crate::evaluation::{EvaluationConfig, Evaluator};
use crate::morphology::{ROBOT_NAMES, Robot, load, to_mjcf};

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gaitmap models                 # regenerate models/robot2.xml … robot5.xml\n  gaitmap models --check         # fail if models/ differs from the generator\n  gaitmap models --list          # legs, joints, genome length, mass, height\n  gaitmap models --robot robots/examples/crab.toml --out /tmp/crab   # a description's MJCF\n  mujoco-simulate models/robot3.xml   # look at a robot in MuJoCo's viewer"
)]
pub struct Args {
    /// Folder of the MJCF files
    #[arg(long, default_value = "models")]
    pub out: PathBuf,
    /// Do not write: exit non-zero when a file in the folder differs from the generator
    #[arg(long, conflicts_with = "list")]
    pub check: bool,
    /// Do not write: print one line per robot (compiled in MuJoCo and stood for 2 s)
    #[arg(long)]
    pub list: bool,
    /// Robot (a built-in name or the path of a robot description), repeatable
    /// [default: robot2 robot3 robot4 robot5]
    #[arg(long = "robot")]
    pub robots: Vec<String>,
}

fn robots(args: &Args) -> anyhow::Result<Vec<Robot>> {
    let references: Vec<String> = if args.robots.is_empty() {
        ROBOT_NAMES
            .iter()
            .map(std::string::ToString::to_string)
            .collect()
    } else {
        args.robots.clone()
    };
    references.iter().map(|r| Ok(load(r)?)).collect()
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let robots = robots(args)?;
    if args.list {
        return list(&robots);
    }
    if args.check {
        let stale = check(&args.out, &robots)?;
        if !stale.is_empty() {
            bail!(
                "{} not what the generator writes: run `gaitmap models --out {}`",
                stale.join(", "),
                args.out.display()
            );
        }
        println!(
            "{}: all {} models match the generator",
            args.out.display(),
            robots.len()
        );
        return Ok(());
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    for r in &robots {
        let path = args.out.join(format!("{}.xml", r.name));
        crate::fsutil::write_atomically(&path, to_mjcf(r).as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The files in `dir` that are missing or differ from what the generator writes.
pub fn check(dir: &Path, robots: &[Robot]) -> anyhow::Result<Vec<String>> {
    let mut stale = Vec::new();
    for r in robots {
        let path = dir.join(format!("{}.xml", r.name));
        let want = to_mjcf(r);
        match crate::fsutil::read_text_bounded(&path, crate::fsutil::limits::MJCF, false) {
            Ok(have) if have == want => {}
            Ok(_) => stale.push(path.display().to_string()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                stale.push(format!("{} (missing)", path.display()));
            }
            Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
        }
    }
    Ok(stale)
}

fn list(robots: &[Robot]) -> anyhow::Result<()> {
    println!(
        "{:<8} {:>4} {:>6} {:>6} {:>8} {:>10}",
        "robot", "legs", "joints", "genes", "mass_kg", "height_m"
    );
    for r in robots {
        let model = crate::model::compile(r)?;
        let mass = model.total_mass_kg();
        // Stand with the neutral gait for one evaluation (5 s) and read the mean height.
        let cfg = EvaluationConfig::default();
        let mut ev = Evaluator::new(r, model, cfg, Default::default(), Default::default())?;
        let height = ev.evaluate(&neutral_genome(r))?.behaviour.mean_height;
        // A robot of one's own MJCF has pairs, not a leg count.
        let legs = r
            .legged()
            .map_or_else(|| "-".to_string(), |l| l.leg_count().to_string());
        println!(
            "{:<8} {:>4} {:>6} {:>6} {:>8.3} {:>10.3}",
            r.name,
            legs,
            r.joint_count(),
            r.genome_len(),
            mass,
            height
        );
    }
    Ok(())
}
