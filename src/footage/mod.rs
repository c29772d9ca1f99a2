//! Pictures of the robots and films of their gaits, drawn with MuJoCo's own renderer
//! ([`gaitmap_mujoco::offscreen`]) and written as PNG, WebM or MP4 ([`video`]).
//!
//! A still shows a robot standing (the neutral gait, all set points 0, after it settled
//! for one period). A film shows evaluations of one gait exactly as
//! [`Evaluator::evaluate`] simulates them from the standing pose: the evaluator steps, and
//! an observer renders the simulation after the steps that fall on a frame. The camera
//! follows the robot's planar position (smoothly, so the gait's sway does not shake the
//! picture) with a fixed world azimuth, so turning shows against the floor's grid; a disc
//! and an arrow mark the start position and heading, a line traces the path of the torso
//! reference point and dots mark its samples (docs/experiment.md, "Evaluation").
//!
//! This module does not choose which gaits to film (the command and the report do) and
//! does not print.

pub mod elites;
pub mod video;

use std::sync::Arc;

use crate::evaluation::{EvalError, Evaluation, EvaluationConfig, Evaluator};
use crate::morphology::Robot;
use gaitmap_mujoco::offscreen::{Camera, Decor, Frame, RenderError, Renderer};
use gaitmap_mujoco::{SimError, Simulation};

pub use gaitmap_mujoco::gl::{GL_PACKAGES, GlError, GlPlatform};
pub use gaitmap_mujoco::offscreen::RenderSettings;

/// Physics steps between two points of the drawn torso path.
const TRAIL_EVERY_STEPS: u32 = 8;
/// Time constant of the camera's follow, s.
const FOLLOW_TIME_S: f64 = 0.6;
/// Height the camera looks at, m (about the torso's).
const LOOKAT_HEIGHT_M: f64 = 0.1;

#[derive(Debug, thiserror::Error)]
pub enum FilmError {
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Eval(#[from] EvalError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Video(#[from] video::VideoError),
    #[error("frame rate {0} is not between 1 and 120 frames per second")]
    FrameRate(u32),
}

/// How a film is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmSettings {
    pub frames_per_s: u32,
    /// Consecutive evaluations of the gait (each 1 s pre-evaluation + 4 s sampled).
    pub evaluations: u32,
    /// Write the time and the phase of the evaluation into the picture.
    pub overlay: bool,
}

impl Default for FilmSettings {
    fn default() -> Self {
        FilmSettings {
            frames_per_s: 30,
            evaluations: 1,
            overlay: true,
        }
    }
}

/// The camera of stills and films: 3/4 view from the robot's front left, looking down.
fn camera(lookat: [f64; 2], robot: &Robot) -> Camera {
    Camera {
        lookat_m: [lookat[0], lookat[1], LOOKAT_HEIGHT_M],
        distance_m: 1.5 + 1.2 * robot_length_m(robot),
        azimuth_deg: 225.0,
        elevation_deg: -28.0,
    }
}

/// The trunk's length, m (what the picture must hold); a robot of one's own MJCF is
/// framed as a built-in robot (0.6 m).
fn robot_length_m(robot: &Robot) -> f64 {
    robot
        .legged()
        .map_or(0.6, |l| l.segments.iter().map(|s| s.length_m).sum())
}

/// Where the robot is, for framing it: the mean planar position of its bodies (the torso
/// reference point can sit at one end of the trunk).
fn centre(sim: &Simulation) -> [f64; 2] {
    let n = sim.model().nbody();
    let mut c = [0.0; 2];
    for b in 1..n {
        let p = sim.body_position(b);
        c[0] += p[0];
        c[1] += p[1];
    }
    let k = (n.max(2) - 1) as f64;
    [c[0] / k, c[1] / k]
}

/// The torso's planar position and heading.
fn torso_pose(sim: &Simulation, torso: usize) -> ([f64; 2], f64) {
    let p = sim.body_position(torso);
    let (yaw, _, _) = crate::evaluation::euler_zyx(sim.body_quaternion(torso));
    ([p[0], p[1]], yaw)
}

const START_RGBA: [f32; 4] = [0.9, 0.15, 0.15, 1.0];
const PATH_RGBA: [f32; 4] = [1.0, 0.85, 0.1, 1.0];
const SAMPLE_RGBA: [f32; 4] = [0.1, 0.6, 1.0, 1.0];

/// The start marker: a disc at the start position and an arrow along the start heading.
fn start_marker(start: [f64; 2], heading_rad: f64, out: &mut Vec<Decor>) {
    out.push(Decor::Disc {
        centre_m: [start[0], start[1], 0.002],
        radius_m: 0.05,
        height_m: 0.004,
        rgba: START_RGBA,
    });
    let (s, c) = heading_rad.sin_cos();
    out.push(Decor::Arrow {
        from_m: [start[0], start[1], 0.004],
        to_m: [start[0] + 0.35 * c, start[1] + 0.35 * s, 0.004],
        radius_m: 0.012,
        rgba: START_RGBA,
    });
}

/// A still of `robot` standing: the neutral gait after one period of settling.
pub fn still(
    renderer: &mut Renderer,
    robot: &Robot,
    sim: &mut Simulation,
) -> Result<Frame, FilmError> {
    sim.reset()?;
    sim.ctrl_mut().fill(0.0);
    let steps = (1.0 / sim.model().timestep_s()).round() as u32;
    sim.step(steps)?;
    let mut cam = camera(centre(sim), robot);
    cam.distance_m *= 0.6;
    Ok(renderer.render(sim, &cam, &[], "")?)
}

/// What a film showed: the evaluations as the evaluator computed them, and the frames.
#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    pub evaluations: Vec<Evaluation>,
    pub frames: u64,
    pub duration_s: f64,
}

/// Films `settings.evaluations` consecutive evaluations of `genome` from the standing
/// pose (the evaluator is reset first) and hands every frame to `on_frame` in order.
/// Returns the evaluations, identical to what [`Evaluator::evaluate`] returns for them.
pub fn film(
    renderer: &mut Renderer,
    robot: &Robot,
    evaluator: &mut Evaluator,
    genome: &[f64],
    settings: &FilmSettings,
    on_frame: impl FnMut(&Frame) -> Result<(), FilmError>,
) -> Result<Film, FilmError> {
    if !(1..=120).contains(&settings.frames_per_s) {
        return Err(FilmError::FrameRate(settings.frames_per_s));
    }
    evaluator.reset()?;
    let sim = evaluator.simulation();
    let model = Arc::clone(sim.model());
    let torso = model.body_id(robot.torso())?;
    let clock = FilmClock::new(evaluator.config(), model.timestep_s(), settings)?;
    let (start, heading) = torso_pose(sim, torso);
    let mut fixed = Vec::new();
    start_marker(start, heading, &mut fixed);
    let mut filming = Filming {
        renderer,
        robot,
        torso,
        clock,
        overlay: settings.overlay,
        fixed,
        on_frame,
        state: FilmState {
            lookat: centre(sim),
            path: vec![start],
            samples: Vec::new(),
            next_frame: 0,
            error: None,
        },
    };
    filming.frames_at(evaluator.simulation(), 0);

    let mut evaluations = Vec::with_capacity(settings.evaluations as usize);
    for e in 0..u64::from(settings.evaluations) {
        let base = e * filming.clock.steps_per_evaluation;
        let evaluation =
            evaluator.evaluate_observed(genome, |sim, done| filming.observe(sim, base, done))?;
        evaluations.push(evaluation);
        if let Some(e) = filming.state.error.take() {
            return Err(e);
        }
    }
    if let Some(e) = filming.state.error.take() {
        return Err(e);
    }
    Ok(Film {
        evaluations,
        frames: filming.state.next_frame,
        duration_s: filming.state.next_frame as f64 / f64::from(settings.frames_per_s),
    })
}

/// A film's clock in physics steps: an evaluation's phases and the step each frame shows.
struct FilmClock {
    dt_s: f64,
    frames_per_s: u32,
    evaluations: u32,
    steps_per_evaluation: u64,
    steps_per_period: u64,
    pre_steps: u64,
    sample_steps: u64,
    sampled_periods: u64,
    /// Frames in the whole film.
    frames: u64,
}

impl FilmClock {
    /// The clock of `settings.evaluations` evaluations timed by `timing` at time step `dt_s`.
    fn new(
        timing: &EvaluationConfig,
        dt_s: f64,
        settings: &FilmSettings,
    ) -> Result<FilmClock, FilmError> {
        let steps_per_evaluation = timing.steps_per_evaluation(dt_s)?;
        let steps_per_period = (timing.period_s / dt_s).round() as u64;
        let total_steps = steps_per_evaluation * u64::from(settings.evaluations);
        let duration_s = total_steps as f64 * dt_s;
        Ok(FilmClock {
            dt_s,
            frames_per_s: settings.frames_per_s,
            evaluations: settings.evaluations,
            steps_per_evaluation,
            steps_per_period,
            pre_steps: steps_per_period * u64::from(timing.pre_evaluation_periods),
            sample_steps: steps_per_period / u64::from(timing.samples_per_period),
            sampled_periods: u64::from(timing.evaluation_periods),
            frames: (duration_s * f64::from(settings.frames_per_s)).round() as u64,
        })
    }

    /// The step frame `i` shows: the one nearest to `i / fps`.
    fn step_of_frame(&self, i: u64) -> u64 {
        ((i as f64 / f64::from(self.frames_per_s)) / self.dt_s).round() as u64
    }

    /// Whether step `in_evaluation` of an evaluation is one of its samples
    /// (docs/experiment.md, "Evaluation").
    fn is_sample(&self, in_evaluation: u64) -> bool {
        in_evaluation >= self.pre_steps
            && (in_evaluation - self.pre_steps).is_multiple_of(self.sample_steps)
    }

    /// The text in the picture at film step `step`: robot, time, evaluation and its phase.
    fn overlay(&self, robot: &str, step: u64) -> String {
        let evaluation = (step / self.steps_per_evaluation).min(u64::from(self.evaluations) - 1);
        let in_evaluation = step - evaluation * self.steps_per_evaluation;
        let phase = if in_evaluation < self.pre_steps {
            "pre-evaluation".to_string()
        } else {
            let period = ((in_evaluation - self.pre_steps) / self.steps_per_period)
                .min(self.sampled_periods - 1);
            format!("sampled period {} of {}", period + 1, self.sampled_periods)
        };
        format!(
            "{robot}   t = {:.2} s   evaluation {}   {phase}",
            step as f64 * self.dt_s,
            evaluation + 1
        )
    }
}

/// A film being made: what draws the frames, where they go, and what they show so far.
struct Filming<'a, 'p, F> {
    renderer: &'a mut Renderer<'p>,
    robot: &'a Robot,
    torso: usize,
    clock: FilmClock,
    overlay: bool,
    /// The start marker, in every frame.
    fixed: Vec<Decor>,
    on_frame: F,
    state: FilmState,
}

impl<F: FnMut(&Frame) -> Result<(), FilmError>> Filming<'_, '_, F> {
    /// After step `done` of the evaluation begun at film step `base`: follow, trace, draw frames.
    fn observe(&mut self, sim: &Simulation, base: u64, done: u32) {
        let in_evaluation = u64::from(done);
        let (at, _) = torso_pose(sim, self.torso);
        let alpha = (self.clock.dt_s / FOLLOW_TIME_S).min(1.0);
        for (l, a) in self.state.lookat.iter_mut().zip(centre(sim)) {
            *l += alpha * (a - *l);
        }
        if in_evaluation % u64::from(TRAIL_EVERY_STEPS) == 0 {
            self.state.path.push(at);
        }
        if self.clock.is_sample(in_evaluation) {
            self.state.samples.push(at);
        }
        self.frames_at(sim, base + in_evaluation);
    }

    /// Draws every frame that shows film step `step`, until one fails.
    fn frames_at(&mut self, sim: &Simulation, step: u64) {
        while self.state.error.is_none()
            && self.state.next_frame < self.clock.frames
            && self.clock.step_of_frame(self.state.next_frame) == step
        {
            self.draw(sim, step);
            self.state.next_frame += 1;
        }
    }

    /// Renders one frame and hands it on; a failure is kept in the state.
    fn draw(&mut self, sim: &Simulation, step: u64) {
        let decor = self.state.decor(&self.fixed);
        let overlay = if self.overlay {
            self.clock.overlay(&self.robot.name, step)
        } else {
            String::new()
        };
        let cam = camera(self.state.lookat, self.robot);
        match self.renderer.render(sim, &cam, &decor, &overlay) {
            Ok(frame) => {
                if let Err(e) = (self.on_frame)(&frame) {
                    self.state.error = Some(e);
                }
            }
            Err(e) => self.state.error = Some(e.into()),
        }
    }
}

struct FilmState {
    lookat: [f64; 2],
    path: Vec<[f64; 2]>,
    samples: Vec<[f64; 2]>,
    next_frame: u64,
    error: Option<FilmError>,
}

impl FilmState {
    /// What a frame draws over the scene: `fixed`, the torso's path so far and its samples.
    fn decor(&self, fixed: &[Decor]) -> Vec<Decor> {
        let mut decor = fixed.to_vec();
        let z = 0.003;
        for w in self.path.windows(2) {
            decor.push(Decor::Segment {
                from_m: [w[0][0], w[0][1], z],
                to_m: [w[1][0], w[1][1], z],
                radius_m: 0.006,
                rgba: PATH_RGBA,
            });
        }
        for s in &self.samples {
            decor.push(Decor::Sphere {
                centre_m: [s[0], s[1], z],
                radius_m: 0.014,
                rgba: SAMPLE_RGBA,
            });
        }
        decor
    }
}
