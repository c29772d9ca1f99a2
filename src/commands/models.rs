//! `gaitmap models`: writes the four robots' MJCF files (checked in under `models/`),
//! checks that the checked-in files are what the generator writes, or lists the robots.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, bail};

use crate::controller::neutral_genome;
use crate::evaluation::{EvaluationConfig, Evaluator};
use crate::morphology::{ROBOT_NAMES, robot, to_mjcf};
use crate::sim::Model;

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gaitmap models                 # regenerate models/robot2.xml … robot5.xml\n  gaitmap models --check         # fail if models/ differs from the generator\n  gaitmap models --list          # legs, joints, genome length, mass, height\n  mujoco-simulate models/robot3.xml   # look at a robot in MuJoCo's viewer"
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
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    if args.list {
        return list();
    }
    if args.check {
        let stale = check(&args.out)?;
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
            ROBOT_NAMES.len()
        );
        return Ok(());
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    for name in ROBOT_NAMES {
        let path = args.out.join(format!("{name}.xml"));
        let xml = to_mjcf(&robot(name).expect("built-in robot"));
        crate::fsutil::write_atomically(&path, xml.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The files in `dir` that are missing or differ from what the generator writes.
pub fn check(dir: &Path) -> anyhow::Result<Vec<String>> {
    let mut stale = Vec::new();
    for name in ROBOT_NAMES {
        let path = dir.join(format!("{name}.xml"));
        let want = to_mjcf(&robot(name).expect("built-in robot"));
        match std::fs::read_to_string(&path) {
            Ok(have) if have == want => {}
            Ok(_) => stale.push(path.display().to_string()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                stale.push(format!("{} (missing)", path.display()))
            }
            Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
        }
    }
    Ok(stale)
}

fn list() -> anyhow::Result<()> {
    println!(
        "{:<8} {:>4} {:>6} {:>6} {:>8} {:>10}",
        "robot", "legs", "joints", "genes", "mass_kg", "height_m"
    );
    for name in ROBOT_NAMES {
        let r = robot(name).expect("built-in robot");
        let model = Arc::new(Model::from_xml(name, &to_mjcf(&r))?);
        let mass = model.total_mass_kg();
        // Stand with the neutral gait for one evaluation (5 s) and read the mean height.
        let cfg = EvaluationConfig::default();
        let mut ev = Evaluator::new(&r, model, cfg, Default::default())?;
        let height = ev.evaluate(&neutral_genome(&r))?.behaviour.mean_height;
        println!(
            "{:<8} {:>4} {:>6} {:>6} {:>8.3} {:>10.3}",
            name,
            r.leg_count(),
            r.joint_count(),
            r.genome_len(),
            mass,
            height
        );
    }
    Ok(())
}
