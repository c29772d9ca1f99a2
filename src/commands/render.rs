//! `gaitmap render`: a picture of a robot standing, or a video of one gait's evaluation,
//! drawn offscreen by MuJoCo's renderer (EGL, or Xvfb + GLX) — no display or GPU needed.
//! A thin wrapper over [`crate::footage`].

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::bail;

use crate::commands::eval::{read_genome, robot_arg};
use crate::config::BehaviourSettings;
use crate::controller::PhaseUnit;
use crate::evaluation::{EvaluationConfig, Evaluator};
use crate::footage::video::{OutputFormat, VideoSettings, VideoWriter, write_png};
use crate::footage::{Film, FilmSettings, GlPlatform, RenderSettings, elites, film, still};
use crate::morphology::Robot;
use gaitmap_mujoco::offscreen::Renderer;
use gaitmap_mujoco::{Model, Simulation};

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap render --robot robot3 --out robot3.png\n  \
    gaitmap render --robot robot2 --genome tests/data/genomes/robot2-forward.json --out gait.webm\n  \
    gaitmap render --run results/sweep-quick/runs/robot3-r5-all-hard-s0.4-00 --best --out best.mp4\n  \
    gaitmap render --run DIR --cell 12 --fps 25 --width 480 --height 360 --out 'frames/%04d.png'\n\n\
The format follows the extension: .png (one picture; a %04d pattern writes every frame),\n\
.webm (VP9) or .mp4 (H.264), both through Debian's ffmpeg. A video shows evaluations of the\n\
gait from the standing pose, exactly as `gaitmap eval` computes them: 1 s pre-evaluation,\n\
then 4 sampled periods (blue dots: the samples). The red disc and arrow mark the start\n\
position and heading; the yellow line is the torso's path. OpenGL comes from EGL (Mesa's\n\
software rasteriser needs no GPU), or else from Xvfb + GLX; GAITMAP_GL=egl|glx forces one.")]
#[command(group(clap::ArgGroup::new("what").required(true).args(["robot", "run"])))]
#[command(group(clap::ArgGroup::new("elite").args(["cell", "best"])))]
pub struct Args {
    /// Robot: robot2, robot3, robot4, robot5, or the path of a robot description (.toml) (a still, or with --genome a video)
    #[arg(long)]
    pub robot: Option<String>,
    /// JSON file holding a genome (an array of numbers, see `gaitmap genome --json`)
    #[arg(long, requires = "robot")]
    pub genome: Option<PathBuf>,
    /// With --genome: what its phase genes are measured in, period or radian (a run's
    /// elites are filmed in their run's unit)
    #[arg(long, requires = "genome", default_value = "period",
          value_parser = crate::commands::eval::parse_phase_unit)]
    pub phase_unit: PhaseUnit,
    /// A run folder (with archive.csv and done.json): film one of its elites
    #[arg(long, requires = "elite")]
    pub run: Option<PathBuf>,
    /// With --run: the cell of the elite (the `cell` column of archive.csv)
    #[arg(long, requires = "run")]
    pub cell: Option<usize>,
    /// With --run: the fittest elite
    #[arg(long, requires = "run")]
    pub best: bool,
    /// Output file: .png, frames/%04d.png, .webm or .mp4
    #[arg(long)]
    pub out: PathBuf,
    /// Picture width in pixels
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    /// Picture height in pixels
    #[arg(long, default_value_t = 480)]
    pub height: u32,
    /// Frames per second of a video
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=120))]
    pub fps: u32,
    /// Consecutive evaluations of the gait to film (each 5 s)
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=20))]
    pub evaluations: u32,
    /// Multisamples of the offscreen buffer (antialiasing; 0 is fastest) [default: 4 for a
    /// still, 0 for a video]
    #[arg(long, value_parser = clap::value_parser!(u32).range(0..=16))]
    pub samples: Option<u32>,
    /// Encoder quality (VP9 0-63, H.264 0-51; lower is better and larger) [default: 36 / 23]
    #[arg(long)]
    pub quality: Option<u32>,
    /// No text in the picture
    #[arg(long)]
    pub no_overlay: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let format = OutputFormat::of(&args.out)?;
    let subject = subject(args)?;
    check_output(args, &format, &subject)?;
    let settings = RenderSettings {
        width: args.width,
        height: args.height,
        samples: args
            .samples
            .unwrap_or(if subject.genome.is_some() { 0 } else { 4 }),
        ..RenderSettings::default()
    };
    let model = crate::model::compile(&subject.robot)?;
    let platform = GlPlatform::open()?;
    let mut renderer = Renderer::new(&platform, &model, settings)?;
    let started = Instant::now();
    let Some(genome) = &subject.genome else {
        return write_still(
            args,
            &subject.robot,
            &mut renderer,
            model,
            &platform,
            started,
        );
    };
    let robot = &subject.robot;
    let mut evaluator = Evaluator::new(
        robot,
        Arc::clone(&model),
        subject.evaluation,
        subject.behaviour.behaviour_config(&subject.evaluation),
        subject.phase_unit,
    )?;
    let mut writer = VideoWriter::create(
        &args.out,
        args.width,
        args.height,
        VideoSettings {
            frames_per_s: args.fps,
            quality: args.quality,
        },
    )?;
    let film_settings = FilmSettings {
        frames_per_s: args.fps,
        evaluations: args.evaluations,
        overlay: !args.no_overlay,
    };
    let film = film(
        &mut renderer,
        robot,
        &mut evaluator,
        genome,
        &film_settings,
        |frame| Ok(writer.push(frame)?),
    )?;
    let written = writer.finish()?;
    let wall = started.elapsed().as_secs_f64();
    if let Some(label) = &subject.label {
        eprintln!("{label}");
    }
    print_evaluations(&film);
    eprintln!(
        "wrote {}: {} frames, {:.2} s at {} frames/s, {} × {}, {} kB; {:.1} frames/s rendered and encoded ({})",
        written.path.display(),
        written.frames,
        film.duration_s,
        args.fps,
        args.width,
        args.height,
        written.bytes.div_ceil(1000),
        written.frames as f64 / wall,
        platform.description()
    );
    Ok(())
}

/// Draws the robot standing into `args.out` and says so.
fn write_still(
    args: &Args,
    robot: &Robot,
    renderer: &mut Renderer,
    model: Arc<Model>,
    platform: &GlPlatform,
    started: Instant,
) -> anyhow::Result<()> {
    let mut sim = Simulation::new(model)?;
    let frame = still(renderer, robot, &mut sim)?;
    write_png(&args.out, &frame)?;
    eprintln!(
        "wrote {}: {} standing, {} × {} ({}; {:.2} s)",
        args.out.display(),
        robot.name,
        args.width,
        args.height,
        platform.description(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// What to film: a robot (standing, or with a genome a gait), or an elite of a run.
struct Subject {
    robot: Robot,
    /// None: a still of the robot standing.
    genome: Option<Vec<f64>>,
    evaluation: EvaluationConfig,
    behaviour: BehaviourSettings,
    phase_unit: PhaseUnit,
    /// For an elite of a run: which one, and what the run measured.
    label: Option<String>,
}

/// The subject `--robot` (with `--genome`) or `--run` (with `--cell` or `--best`) names.
fn subject(args: &Args) -> anyhow::Result<Subject> {
    match (&args.robot, &args.run) {
        (Some(name), _) => {
            let robot = robot_arg(name)?;
            let genome = match &args.genome {
                Some(path) => Some(read_genome(path, &robot, args.phase_unit)?),
                None => None,
            };
            Ok(Subject {
                robot,
                genome,
                evaluation: EvaluationConfig::default(),
                behaviour: BehaviourSettings::default(),
                phase_unit: args.phase_unit,
                label: None,
            })
        }
        (None, Some(dir)) => {
            let run = elites::read_run(dir)?;
            let elite = match args.cell {
                Some(c) => run.cell(c)?,
                None => run.best()?,
            };
            let label = format!(
                "cell {} of {} (in the run: turn rate {:.3} rad/s, forward speed {:.3} m/s, fitness {:.3})",
                elite.cell,
                dir.display(),
                elite.turn_rate,
                elite.forward_speed,
                elite.fitness
            );
            Ok(Subject {
                robot: run.robot.clone(),
                genome: Some(elite.genome.clone()),
                evaluation: run.settings.evaluation,
                behaviour: run.settings.behaviour,
                phase_unit: run.settings.controller.phase_unit,
                label: Some(label),
            })
        }
        (None, None) => bail!("give --robot R or --run DIR"),
    }
}

/// Refuses a genome of the wrong length, a gait into one picture, or a still into a video.
fn check_output(args: &Args, format: &OutputFormat, subject: &Subject) -> anyhow::Result<()> {
    let robot = &subject.robot;
    if let Some(g) = &subject.genome {
        if g.len() != robot.genome_len() {
            bail!(
                "genome has {} genes but {} needs {}",
                g.len(),
                robot.name,
                robot.genome_len()
            );
        }
        if !format.is_video() && *format != OutputFormat::PngFrames {
            bail!(
                "{} holds one picture, but a gait is a video: use .webm, .mp4 or a pattern such as frames/%04d.png",
                args.out.display()
            );
        }
    } else if *format != OutputFormat::Png {
        bail!(
            "a still of {} is one picture: use --out FILE.png (or give --genome for a video)",
            robot.name
        );
    }
    Ok(())
}

/// One JSON line per filmed evaluation: its descriptors, fitness and flags.
fn print_evaluations(film: &Film) {
    for (i, e) in film.evaluations.iter().enumerate() {
        let b = &e.behaviour;
        println!(
            "{}",
            serde_json::json!({
                "evaluation": i + 1,
                "turn_rate": b.turn_rate,
                "forward_speed": b.forward_speed,
                "fitness": b.fitness,
                "tilted": e.tilted,
                "unstable": e.unstable,
            })
        );
    }
}
