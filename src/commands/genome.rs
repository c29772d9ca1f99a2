//! `gaitmap genome --robot R`: the robot's gene names in genome order and its neutral
//! genome (docs/experiment.md, "Controller and genome").

use anyhow::Context;

use crate::controller::{PhaseUnit, genome_layout, neutral_genome};

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gaitmap genome --robot robot3\n  gaitmap genome --robot robot2 --json > stand.json && gaitmap eval --robot robot2 --genome stand.json"
)]
pub struct Args {
    /// Robot: robot2, robot3, robot4, robot5, or the path of a robot description (.toml)
    #[arg(long)]
    pub robot: String,
    /// Print only the neutral genome as a JSON array (a genome file for `gaitmap eval`)
    #[arg(long)]
    pub json: bool,
    /// With --json: the unit its phases are written in; radian writes
    /// {"phase_unit": "radian", "genes": [...]}, so that no reader takes it for periods
    #[arg(long, requires = "json", default_value = "period",
          value_parser = super::eval::parse_phase_unit)]
    pub phase_unit: PhaseUnit,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = super::eval::robot_arg(&args.robot)?;
    let neutral = neutral_genome(&robot);
    if args.json {
        let text = match args.phase_unit {
            PhaseUnit::Period => serde_json::to_string(&neutral),
            unit => serde_json::to_string(&serde_json::json!({
                "phase_unit": unit.name(),
                "genes": neutral,
            })),
        };
        println!("{}", text.context("serialising the genome")?);
        return Ok(());
    }
    println!("{}: {} genes", robot.name, neutral.len());
    println!("{:>5}  {:<24} {:>8}", "index", "gene", "neutral");
    for (i, (gene, value)) in genome_layout(&robot).iter().zip(&neutral).enumerate() {
        println!("{i:>5}  {:<24} {value:>8}", gene.name);
    }
    println!(
        "neutral genome: {}",
        serde_json::to_string(&neutral).context("serialising the genome")?
    );
    Ok(())
}
