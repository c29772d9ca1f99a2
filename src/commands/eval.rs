//! `gaitmap eval`: K consecutive evaluations of one gait from the robot's initial pose,
//! one JSON object per evaluation on stdout (docs/experiment.md, "Evaluation" and
//! "Behaviour and fitness"), optionally every sample as CSV.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use serde::Serialize;

use crate::controller::{PhaseUnit, genome_layout};
use crate::evaluation::{EvaluationConfig, Evaluator, TraceRow};
use crate::fsutil::AtomicFile;
use crate::morphology::{Robot, load};

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gaitmap eval --robot robot4 --random 7\n  gaitmap eval --robot robot2 --genome gait.json --evaluations 3 --trace trace.csv\n\nA genome file is a JSON array of the robot's genome length (see `gaitmap genome`), its\nphases in periods, or {\"phase_unit\": \"radian\", \"genes\": [...]}. A file in another unit\nthan --phase-unit is converted (the same gait), and a note says so on stderr."
)]
#[command(group(clap::ArgGroup::new("gait").required(true).args(["genome", "random"])))]
pub struct Args {
    /// Robot: robot2, robot3, robot4, robot5, or the path of a robot description (.toml)
    #[arg(long)]
    pub robot: String,
    /// JSON file holding the genome as an array of numbers
    #[arg(long)]
    pub genome: Option<PathBuf>,
    /// Draw the genome the way the initial population does, from this seed
    #[arg(long)]
    pub random: Option<u64>,
    /// Consecutive evaluations of the same gait, without resetting in between (at most
    /// 10000000, a run's largest budget)
    #[arg(long, default_value_t = 1,
          value_parser = clap::value_parser!(u64).range(1..=crate::config::MAX_EVALUATIONS))]
    pub evaluations: u64,
    /// Write every sample as CSV (evaluation, sample, t, x, y, z, yaw, pitch, roll, qw, qx, qy, qz)
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// What the phase genes are measured in (`controller.phase_unit`): period or radian
    #[arg(long, default_value = "period", value_parser = parse_phase_unit)]
    pub phase_unit: PhaseUnit,
}

/// `--phase-unit`: a [`PhaseUnit`] by name.
pub(crate) fn parse_phase_unit(s: &str) -> Result<PhaseUnit, String> {
    s.parse()
}

/// The robot a `--robot` value names: a built-in robot's name or the path of a robot
/// description ([`crate::morphology::load`]).
pub(crate) fn robot_arg(reference: &str) -> anyhow::Result<Robot> {
    Ok(load(reference)?)
}

/// A genome file as written: a bare array (its phases in periods, as every version before
/// `controller.phase_unit` wrote them) or the genes with their phase unit.
#[derive(serde::Deserialize)]
#[serde(untagged)]
enum GenomeFile {
    Genes(Vec<f64>),
    WithUnit {
        phase_unit: PhaseUnit,
        genes: Vec<f64>,
    },
}

/// Reads a genome file for `robot`, its phases in `unit`: a file written in the other
/// unit is converted (the same gait), and a note on stderr says so. A genome is never
/// read in a unit it was not written in.
pub(crate) fn read_genome(path: &Path, robot: &Robot, unit: PhaseUnit) -> anyhow::Result<Vec<f64>> {
    let text = crate::fsutil::read_text_bounded(path, crate::fsutil::limits::SMALL_TEXT, true)
        .with_context(|| format!("cannot read genome file {}", path.display()))?;
    let file: GenomeFile = serde_json::from_str(&text).map_err(|_| {
        anyhow::anyhow!(
            "genome file {} is not a JSON array of numbers, nor {{\"phase_unit\": \"period\" or \"radian\", \"genes\": [numbers]}}",
            path.display()
        )
    })?;
    let (written_in, mut genes) = match file {
        GenomeFile::Genes(genes) => (PhaseUnit::Period, genes),
        GenomeFile::WithUnit { phase_unit, genes } => (phase_unit, genes),
    };
    check_genome_length(&genes, robot)?;
    if written_in != unit {
        written_in.convert(unit, &genome_layout(robot), &mut genes);
        eprintln!(
            "note: genome file {} has its phases in {}s; converted to {}s (the same gait)",
            path.display(),
            written_in,
            unit
        );
    }
    Ok(genes)
}

/// The genome has the robot's genome length.
pub(crate) fn check_genome_length(genome: &[f64], robot: &Robot) -> anyhow::Result<()> {
    if genome.len() != robot.genome_len() {
        bail!(
            "genome has {} genes but {} needs {}",
            genome.len(),
            robot.name,
            robot.genome_len()
        );
    }
    Ok(())
}

/// One evaluation as printed: its descriptors and fitness, or, when it was unstable
/// (docs/experiment.md, "Evaluation": MuJoCo reset the state or dropped contacts), no
/// numbers that could be read as a score.
#[derive(Serialize)]
#[serde(untagged)]
enum Line<'a> {
    Stable {
        genome: &'a [f64],
        #[serde(flatten)]
        evaluation: crate::evaluation::Evaluation,
    },
    Unstable {
        genome: &'a [f64],
        turn_rate: Option<f64>,
        forward_speed: Option<f64>,
        fitness: Option<f64>,
        tilted: bool,
        unstable: bool,
    },
}

impl<'a> Line<'a> {
    fn new(genome: &'a [f64], evaluation: crate::evaluation::Evaluation) -> Line<'a> {
        if evaluation.unstable {
            Line::Unstable {
                genome,
                turn_rate: None,
                forward_speed: None,
                fitness: None,
                tilted: evaluation.tilted,
                unstable: true,
            }
        } else {
            Line::Stable { genome, evaluation }
        }
    }
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = robot_arg(&args.robot)?;
    let genome = match (&args.genome, args.random) {
        (Some(path), _) => read_genome(path, &robot, args.phase_unit)?,
        (None, Some(seed)) => initial_genome(&robot, seed)?,
        (None, None) => bail!("give --genome FILE or --random SEED"),
    };
    check_genome_length(&genome, &robot)?;
    let model = crate::model::compile(&robot)?;
    let mut evaluator = Evaluator::new(
        &robot,
        model,
        EvaluationConfig::default(),
        Default::default(),
        args.phase_unit,
    )?;
    // Streamed, evaluation by evaluation: memory does not grow with --evaluations.
    let mut trace = match &args.trace {
        Some(path) => {
            let file = AtomicFile::create(path)
                .with_context(|| format!("cannot write trace {}", path.display()))?;
            // Rows are written by position under the header of their flattened fields.
            let mut w = csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(file);
            w.write_record(TraceRow::columns())
                .context("writing the trace header")?;
            Some((w, path))
        }
        None => None,
    };
    evaluator.reset()?;
    for e in 0..args.evaluations {
        let evaluation = evaluator.evaluate(&genome)?;
        if let Some((w, _)) = &mut trace {
            for (i, p) in evaluator.trace().iter().enumerate() {
                w.serialize(TraceRow::new(e as usize, i, p))
                    .context("writing a trace row")?;
            }
        }
        if evaluation.unstable {
            eprintln!(
                "gaitmap: evaluation {} was unstable (MuJoCo reset the state or dropped contacts): no descriptors or fitness",
                e + 1
            );
        }
        let line = Line::new(&genome, evaluation);
        println!(
            "{}",
            serde_json::to_string(&line).context("serialising the evaluation")?
        );
    }
    if let Some((w, path)) = trace {
        w.into_inner()
            .map_err(csv::IntoInnerError::into_error)
            .and_then(AtomicFile::commit)
            .with_context(|| format!("cannot write trace {}", path.display()))?;
    }
    Ok(())
}

/// A genome drawn as the initial population draws one (docs/experiment.md, "MAP-Elites"):
/// the neutral genome mutated with the default initial operator and σ, from `seed`.
fn initial_genome(robot: &Robot, seed: u64) -> anyhow::Result<Vec<f64>> {
    use rand::SeedableRng;
    let defaults = crate::config::MapElitesSettings::default();
    let layout = crate::controller::genome_layout(robot);
    let mutator = crate::variation::gaussian::GaussianMutation::new(
        defaults.initial_mutation,
        defaults.initial_sigma,
        defaults.some_k,
        &layout,
    )?;
    let mut genome = Vec::new();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    mutator.mutate(
        &crate::controller::neutral_genome(robot),
        &mut genome,
        &mut rng,
    )?;
    Ok(genome)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::behaviour::Behaviour;
    use crate::evaluation::Evaluation;

    #[test]
    fn an_unstable_evaluation_prints_no_score() {
        let evaluation = Evaluation {
            behaviour: Behaviour {
                turn_rate: 0.1,
                forward_speed: 0.2,
                radius: 1.0,
                se_r: 0.0,
                mean_abs_pitch: 0.0,
                mean_height: 0.1,
                penalty: 0.01,
                fitness: 8.8,
            },
            tilted: false,
            unstable: true,
        };
        let genome = [0.0];
        let unstable: serde_json::Value =
            serde_json::to_value(Line::new(&genome, evaluation)).unwrap();
        assert_eq!(unstable["fitness"], serde_json::Value::Null);
        assert_eq!(unstable["turn_rate"], serde_json::Value::Null);
        assert_eq!(unstable["unstable"], true);
        let stable = Evaluation {
            unstable: false,
            ..evaluation
        };
        let stable = serde_json::to_value(Line::new(&genome, stable)).unwrap();
        assert_eq!(stable["fitness"], 8.8);
    }
}
