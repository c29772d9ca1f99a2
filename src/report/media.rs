//! The report's pictures and videos (`DIR/report/media/`): a still of every robot of the
//! sweep, and, for each robot's best final map (the one the heat maps show), a video of
//! the elites' gaits replayed from the standing pose, drawn with [`crate::footage`] in
//! parallel (one GL context per worker thread).
//!
//! What a report holds is bounded ([`MediaLimits`]): the fittest elites of a map up to a
//! number per robot, then the whole set cut to a total size, dropping the least fit
//! first; the page names what was left out. When no OpenGL or no ffmpeg is available the
//! report is still written, without media, and says why and what to install.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use super::data::RunFolder;
use crate::evaluation::Evaluator;
use crate::footage::elites::{Elite, read_run};
use crate::footage::video::{VideoSettings, VideoWriter, write_png};
use crate::footage::{FilmSettings, GlPlatform, RenderSettings, film, still};
use crate::model::compile;
use crate::morphology::{Robot, description::from_source, robot};
use gaitmap_mujoco::Simulation;
use gaitmap_mujoco::offscreen::Renderer;

/// The folder inside the report folder that holds the media.
pub(crate) const MEDIA_DIR: &str = "media";

/// How much a report may hold, and how its videos are made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MediaLimits {
    pub videos_per_robot: usize,
    pub total_bytes: u64,
    pub video: RenderSettings,
    pub frames_per_s: u32,
    pub still: RenderSettings,
}

impl Default for MediaLimits {
    fn default() -> Self {
        MediaLimits {
            videos_per_robot: 25,
            total_bytes: 50_000_000,
            video: RenderSettings {
                width: 480,
                height: 360,
                samples: 0,
                ..RenderSettings::default()
            },
            frames_per_s: 25,
            still: RenderSettings {
                width: 480,
                height: 360,
                samples: 4,
                ..RenderSettings::default()
            },
        }
    }
}

/// A robot's picture.
#[derive(Debug, Clone, PartialEq)]
pub struct Still {
    pub robot: String,
    /// Path relative to the page.
    pub file: String,
    pub size: (u32, u32),
}

/// One elite's video.
#[derive(Debug, Clone, PartialEq)]
pub struct CellVideo {
    /// The elite as the run's archive holds it (descriptors from its evaluation in the run).
    pub elite: Elite,
    /// Its descriptors and fitness in the filmed evaluation, from the standing pose.
    pub replay_turn_rate: f64,
    pub replay_forward_speed: f64,
    pub replay_fitness: f64,
    pub file: String,
    pub bytes: u64,
    pub frames: u64,
    pub duration_s: f64,
}

/// The videos of one robot's best map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapVideos {
    pub robot: String,
    /// The run folder's name.
    pub run: String,
    pub filled: usize,
    pub videos: Vec<CellVideo>,
    /// Filled cells without a video, with the reason.
    pub left_out: Vec<(usize, String)>,
}

/// Everything the media part of the page needs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Media {
    pub stills: Vec<Still>,
    pub maps: Vec<MapVideos>,
    /// Why there are no media at all (no GL, no ffmpeg), one line.
    pub unavailable: Option<String>,
    /// Which GL platform drew them.
    pub platform: String,
    pub total_bytes: u64,
    pub frames: u64,
    pub wall_s: f64,
    pub limits: Option<MediaLimits>,
}

enum Job {
    Still {
        robot: Box<Robot>,
    },
    Video {
        robot: Box<Robot>,
        elite: Elite,
        settings: Box<crate::config::RunSettings>,
    },
}

enum Done {
    Still(Still),
    Video(String, CellVideo),
}

fn file_safe(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Why the gaits of `best` cannot be filmed here: they were made on another engine than
/// this build's, and a video re-simulates them.
fn other_engine(best: &[(String, &RunFolder)]) -> Option<String> {
    use gaitmap_mujoco::engine;
    let build = engine::tag();
    let (_, folder) = best.iter().find(|(_, f)| f.spec().engine != build)?;
    Some(format!(
        "the runs were made with {}, and this gaitmap is built with {}: their gaits would be filmed on another engine",
        engine::describe(folder.spec().engine.as_deref()),
        engine::describe(build.as_deref())
    ))
}

/// Renders the media of a report into `out/media/` for `robots` and their best runs.
/// Never fails: what could not be made is left out and said why.
pub(crate) fn write_media(
    robots: &[String],
    best: &[(String, &RunFolder)],
    out: &Path,
    limits: &MediaLimits,
) -> Media {
    let clock = Instant::now();
    let mut media = Media {
        limits: Some(*limits),
        ..Media::default()
    };
    let dir = out.join(MEDIA_DIR);
    if let Some(why) = other_engine(best) {
        media.unavailable = Some(why);
        return media;
    }
    let platform = match GlPlatform::open() {
        Ok(p) => p,
        Err(e) => {
            media.unavailable = Some(e.to_string());
            return media;
        }
    };
    if let Err(e) = std::fs::create_dir_all(&dir) {
        media.unavailable = Some(format!("cannot create {}: {e}", dir.display()));
        return media;
    }
    media.platform = platform.description();

    let mut jobs = still_jobs(robots, best);
    for (name, folder) in best {
        media.maps.push(video_jobs(name, folder, limits, &mut jobs));
    }
    let results: Vec<JobResult> = jobs
        .par_iter()
        .map(|job| make(job, &platform, &dir, limits))
        .collect();
    for result in results {
        media.add(result);
    }
    media.total_bytes = media.bound_size(&dir, limits.total_bytes);
    for m in &mut media.maps {
        m.videos.sort_by_key(|v| v.elite.cell);
        m.left_out.sort();
    }
    remove_stale(&dir, &media);
    media.wall_s = clock.elapsed().as_secs_f64();
    media
}

/// A still of each robot as its runs recorded it, else the built-in one.
fn still_jobs(robots: &[String], best: &[(String, &RunFolder)]) -> Vec<Job> {
    let described = |name: &String| -> Option<Robot> {
        best.iter()
            .filter(|(n, _)| n == name)
            .find_map(|(_, f)| f.meta.robot.as_ref().and_then(|s| from_source(s).ok()))
            .or_else(|| robot(name))
    };
    robots
        .iter()
        .filter_map(described)
        .map(|r| Job::Still { robot: Box::new(r) })
        .collect()
}

/// Queues videos of the fittest elites of `name`'s best run; returns its map with those left out.
fn video_jobs(
    name: &str,
    folder: &RunFolder,
    limits: &MediaLimits,
    jobs: &mut Vec<Job>,
) -> MapVideos {
    let mut map = MapVideos {
        robot: name.to_string(),
        run: folder
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        filled: 0,
        videos: Vec::new(),
        left_out: Vec::new(),
    };
    match read_run(&folder.path) {
        Err(e) => map.left_out.push((usize::MAX, e.to_string())),
        Ok(run) => {
            map.filled = run.elites.len();
            let mut elites = run.elites.clone();
            // The fittest first; ties by cell.
            elites.sort_by(|a, b| b.fitness.total_cmp(&a.fitness).then(a.cell.cmp(&b.cell)));
            for (rank, elite) in elites.into_iter().enumerate() {
                if rank < limits.videos_per_robot {
                    jobs.push(Job::Video {
                        robot: Box::new(run.robot.clone()),
                        elite,
                        settings: Box::new(run.settings.clone()),
                    });
                } else {
                    map.left_out.push((
                        elite.cell,
                        format!("beyond the {} fittest", limits.videos_per_robot),
                    ));
                }
            }
        }
    }
    map
}

impl Media {
    /// Files a finished job's still, video or failure where the page shows it.
    fn add(&mut self, result: JobResult) {
        match result {
            Ok(Done::Still(s)) => self.stills.push(s),
            Ok(Done::Video(robot, v)) => {
                if let Some(m) = self.maps.iter_mut().find(|m| m.robot == robot) {
                    self.frames += v.frames;
                    m.videos.push(v);
                }
            }
            Err((Some((robot, cell)), why)) => {
                if let Some(m) = self.maps.iter_mut().find(|m| m.robot == robot) {
                    m.left_out.push((cell, why));
                }
            }
            Err((None, why)) => {
                self.unavailable.get_or_insert(why);
            }
        }
    }

    /// Drops the least fit videos (and their files) until the rest fits; returns the size left.
    fn bound_size(&mut self, dir: &Path, total_bytes: u64) -> u64 {
        let mut total: u64 = self.stills.iter().map(|s| file_size(dir, &s.file)).sum();
        total += self
            .maps
            .iter()
            .flat_map(|m| &m.videos)
            .map(|v| v.bytes)
            .sum::<u64>();
        while total > total_bytes {
            let Some((m, i)) = self
                .maps
                .iter()
                .enumerate()
                .flat_map(|(m, map)| map.videos.iter().enumerate().map(move |(i, v)| (m, i, v)))
                .min_by(|a, b| a.2.elite.fitness.total_cmp(&b.2.elite.fitness))
                .map(|(m, i, _)| (m, i))
            else {
                break;
            };
            let v = self.maps[m].videos.remove(i);
            let _ =
                std::fs::remove_file(dir.join(Path::new(&v.file).file_name().unwrap_or_default()));
            total -= v.bytes;
            self.maps[m].left_out.push((
                v.elite.cell,
                format!("the report's {} MB bound", total_bytes / 1_000_000),
            ));
        }
        total
    }
}

fn file_size(dir: &Path, file: &str) -> u64 {
    let name = Path::new(file).file_name().unwrap_or_default();
    std::fs::metadata(dir.join(name)).map_or(0, |m| m.len())
}

/// Removes media of an earlier report that this one does not show, so the folder holds
/// what the page says.
fn remove_stale(dir: &Path, media: &Media) {
    let keep: std::collections::BTreeSet<PathBuf> = media
        .stills
        .iter()
        .map(|s| s.file.clone())
        .chain(
            media
                .maps
                .iter()
                .flat_map(|m| m.videos.iter().map(|v| v.file.clone())),
        )
        .filter_map(|f| Path::new(&f).file_name().map(PathBuf::from))
        .collect();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = PathBuf::from(entry.file_name());
        let ours = name.extension().is_some_and(|e| e == "webm" || e == "png");
        if ours && !keep.contains(&name) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// A finished job, or what failed: for one elite's video (robot, cell), or for the whole
/// report (None: no ffmpeg, no robot picture), with the message.
type JobResult = Result<Done, (Option<(String, usize)>, String)>;

/// Makes one job's still or video in `dir`.
fn make(job: &Job, platform: &GlPlatform, dir: &Path, limits: &MediaLimits) -> JobResult {
    match job {
        Job::Still { robot } => make_still(robot, platform, dir, limits),
        Job::Video {
            robot,
            elite,
            settings,
        } => make_video(robot, elite, settings, platform, dir, limits),
    }
}

/// A picture of robot `r` standing, `robot-NAME.png` in `dir`.
fn make_still(r: &Robot, platform: &GlPlatform, dir: &Path, limits: &MediaLimits) -> JobResult {
    let name = &r.name;
    let fail = |e: String| (None, format!("{name}'s picture: {e}"));
    let model = compile(r).map_err(|e| fail(e.to_string()))?;
    let mut renderer =
        Renderer::new(platform, &model, limits.still).map_err(|e| fail(e.to_string()))?;
    let mut sim = Simulation::new(model).map_err(|e| fail(e.to_string()))?;
    let frame = still(&mut renderer, r, &mut sim).map_err(|e| fail(e.to_string()))?;
    let file = format!("robot-{}.png", file_safe(name));
    write_png(&dir.join(&file), &frame).map_err(|e| fail(e.to_string()))?;
    Ok(Done::Still(Still {
        robot: name.clone(),
        file: format!("{MEDIA_DIR}/{file}"),
        size: (frame.width, frame.height),
    }))
}

/// A video of `elite`'s gait on `r`, replayed from the standing pose, in `dir`.
fn make_video(
    r: &Robot,
    elite: &Elite,
    settings: &crate::config::RunSettings,
    platform: &GlPlatform,
    dir: &Path,
    limits: &MediaLimits,
) -> JobResult {
    let name = &r.name;
    let fail = |e: String| (Some((name.clone(), elite.cell)), e);
    let model = compile(r).map_err(|e| fail(e.to_string()))?;
    let mut renderer =
        Renderer::new(platform, &model, limits.video).map_err(|e| fail(e.to_string()))?;
    let mut evaluator = Evaluator::new(
        r,
        model,
        settings.evaluation,
        settings.behaviour.behaviour_config(&settings.evaluation),
        settings.controller.phase_unit,
    )
    .map_err(|e| fail(e.to_string()))?;
    let file = format!("{}-cell{}.webm", file_safe(name), elite.cell);
    let path = dir.join(&file);
    let mut writer = VideoWriter::create(
        &path,
        limits.video.width,
        limits.video.height,
        VideoSettings {
            frames_per_s: limits.frames_per_s,
            quality: None,
        },
    )
    .map_err(|e| {
        // No ffmpeg means no video at all: say so once for the whole report.
        if matches!(e, crate::footage::video::VideoError::NoFfmpeg(_)) {
            (None, e.to_string())
        } else {
            fail(e.to_string())
        }
    })?;
    let made = film(
        &mut renderer,
        r,
        &mut evaluator,
        &elite.genome,
        &FilmSettings {
            frames_per_s: limits.frames_per_s,
            evaluations: 1,
            overlay: true,
        },
        |frame| Ok(writer.push(frame)?),
    )
    .map_err(|e| fail(e.to_string()))?;
    let written = writer.finish().map_err(|e| fail(e.to_string()))?;
    let replay = made.evaluations[0].behaviour;
    Ok(Done::Video(
        name.clone(),
        CellVideo {
            elite: elite.clone(),
            replay_turn_rate: replay.turn_rate,
            replay_forward_speed: replay.forward_speed,
            replay_fitness: replay.fitness,
            file: format!("{MEDIA_DIR}/{file}"),
            bytes: written.bytes,
            frames: written.frames,
            duration_s: made.duration_s,
        },
    ))
}
