//! Rendering with MuJoCo's renderer, offscreen (EGL or Xvfb + GLX, as installed by
//! scripts/setup.sh): stills that show the robot, videos of the expected length, the same
//! gait giving the same pictures, filming that leaves the evaluation bit-identical, and
//! `gaitmap render`'s one-line errors.

use std::path::Path;
use std::process::{Command, Output};
use std::sync::Arc;

use gaitmap::behaviour::BehaviourConfig;
use gaitmap::controller::neutral_genome;
use gaitmap::evaluation::{EvaluationConfig, Evaluator};
use gaitmap::footage::{FilmSettings, GlPlatform, RenderSettings, film, still};
use gaitmap::morphology::{ROBOT_NAMES, Robot, robot, to_mjcf};
use gaitmap::sim::offscreen::{Frame, Renderer};
use gaitmap::sim::{Model, Simulation};

use crate::common;
use common::gaitmap;

fn small() -> RenderSettings {
    RenderSettings {
        width: 320,
        height: 240,
        samples: 0,
        ..RenderSettings::default()
    }
}

fn genome(name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(format!("tests/data/genomes/{name}.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn model(r: &Robot) -> Arc<Model> {
    Arc::new(Model::from_xml(&r.name, &to_mjcf(r)).unwrap())
}

fn evaluator(r: &Robot, model: Arc<Model>) -> Evaluator {
    Evaluator::new(
        r,
        model,
        EvaluationConfig::default(),
        BehaviourConfig::default(),
        Default::default(),
    )
    .unwrap()
}

/// The trunk is orange (0.85, 0.45, 0.1); the floor is blue-grey and the legs dark.
fn is_trunk(px: [u8; 3]) -> bool {
    let [r, g, b] = px.map(i32::from);
    r > g + 40 && r > b + 80
}

fn share(frame: &Frame, f: impl Fn([u8; 3]) -> bool) -> f64 {
    let n = frame
        .rgb
        .chunks_exact(3)
        .filter(|p| f([p[0], p[1], p[2]]))
        .count();
    n as f64 / f64::from(frame.width * frame.height)
}

#[test]
fn a_still_shows_the_robot_on_the_floor() {
    let platform = GlPlatform::open().unwrap();
    for name in ROBOT_NAMES {
        let r = robot(name).unwrap();
        let m = model(&r);
        let mut renderer = Renderer::new(&platform, &m, small()).unwrap();
        let mut sim = Simulation::new(m).unwrap();
        let frame = still(&mut renderer, &r, &mut sim).unwrap();
        assert_eq!(
            (frame.width, frame.height, frame.rgb.len()),
            (320, 240, 320 * 240 * 3)
        );
        let trunk = share(&frame, is_trunk);
        assert!(trunk > 0.01, "{name}: trunk pixels {trunk}");
        // The corners show the floor, not the robot, and the floor is not the trunk's colour.
        for (x, y) in [(2, 236), (317, 236)] {
            let px = frame.pixel(x, y);
            assert!(!is_trunk(px), "{name}: corner {x},{y} is {px:?}");
            assert!(px[2] >= px[0], "{name}: floor is blue-grey, got {px:?}");
        }
        // The robot stands in the middle: trunk pixels there, none at the picture's edges.
        let middle = (100..220)
            .flat_map(|x| (60..180).map(move |y| (x, y)))
            .filter(|&(x, y)| is_trunk(frame.pixel(x, y)))
            .count();
        assert!(middle > 500, "{name}: {middle} trunk pixels in the middle");
    }
}

#[test]
fn filming_leaves_the_evaluation_bit_identical_and_is_reproducible() {
    let platform = GlPlatform::open().unwrap();
    let r = robot("robot3").unwrap();
    let m = model(&r);
    let g = genome("robot3-forward");

    // The evaluation as a run computes it, from the standing pose.
    let mut plain = evaluator(&r, Arc::clone(&m));
    plain.reset().unwrap();
    let expected = [plain.evaluate(&g).unwrap(), plain.evaluate(&g).unwrap()];

    let settings = FilmSettings {
        frames_per_s: 10,
        evaluations: 2,
        overlay: true,
    };
    let shoot = || {
        let mut renderer = Renderer::new(&platform, &m, small()).unwrap();
        let mut ev = evaluator(&r, Arc::clone(&m));
        // Filming starts from the standing pose, whatever the evaluator did before.
        ev.evaluate(&neutral_genome(&r)).unwrap();
        let mut frames = Vec::new();
        let made = film(&mut renderer, &r, &mut ev, &g, &settings, |f| {
            frames.push(f.clone());
            Ok(())
        })
        .unwrap();
        (made, frames)
    };
    let (first, frames_a) = shoot();
    let (second, frames_b) = shoot();
    assert_eq!(
        first.evaluations, expected,
        "filmed evaluations are the evaluator's"
    );
    assert_eq!(second.evaluations, expected);
    // Two evaluations of 5 s at 10 frames/s.
    assert_eq!(first.frames, 100);
    assert_eq!(frames_a.len(), 100);
    assert!((first.duration_s - 10.0).abs() < 1e-9);
    // The same gait gives the same pictures, from the first frame on.
    assert!(frames_a[0] == frames_b[0], "first frames differ");
    assert!(frames_a[55] == frames_b[55], "frames at 5.5 s differ");
    // And the robot moves: the picture changes over the evaluation.
    assert!(frames_a[0] != frames_a[40]);
}

/// (duration in s, frame count) of a video, from ffprobe.
fn probe(path: &Path) -> (f64, u64) {
    let out = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=nb_read_frames:format=duration",
            "-of",
            "default=noprint_wrappers=1",
        ])
        .arg(path)
        .output()
        .expect("ffprobe (Debian package ffmpeg) is installed");
    let text = String::from_utf8_lossy(&out.stdout);
    let value = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(&format!("{key}=")))
            .unwrap_or_else(|| panic!("no {key} in {text}"))
            .to_string()
    };
    (
        value("duration").parse().unwrap(),
        value("nb_read_frames").parse().unwrap(),
    )
}

#[test]
fn a_video_has_the_rendered_duration_and_frame_count() {
    let dir = tempfile::tempdir().unwrap();
    for (file, fps, evaluations) in [("gait.webm", "12", "1"), ("gait.mp4", "10", "2")] {
        let out = dir.path().join(file);
        let run = gaitmap(&[
            "render",
            "--robot",
            "robot2",
            "--genome",
            "tests/data/genomes/robot2-forward.json",
            "--width",
            "160",
            "--height",
            "120",
            "--fps",
            fps,
            "--evaluations",
            evaluations,
            "--out",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(run.status.success(), "{stderr}");
        let fps: f64 = fps.parse().unwrap();
        let seconds = 5.0 * evaluations.parse::<f64>().unwrap();
        let (duration, frames) = probe(&out);
        assert!((duration - seconds).abs() < 0.06, "{file}: {duration} s");
        assert_eq!(frames, (seconds * fps) as u64, "{file}");
        // One JSON line per filmed evaluation on stdout.
        let stdout = String::from_utf8_lossy(&run.stdout);
        assert_eq!(
            stdout.lines().count(),
            evaluations.parse::<usize>().unwrap()
        );
    }
    // Numbered PNG frames, into a folder that does not exist yet (render makes it).
    let frames = dir.path().join("out").join("frames");
    let pattern = frames.join("f-%03d.png");
    let run = gaitmap(&[
        "render",
        "--robot",
        "robot5",
        "--genome",
        "tests/data/genomes/robot5-turn.json",
        "--width",
        "64",
        "--height",
        "48",
        "--fps",
        "4",
        "--out",
        pattern.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), 20);
    assert_eq!(
        (names[0].as_str(), names[19].as_str()),
        ("f-000.png", "f-019.png")
    );
    // Nothing temporary left beside the outputs.
    for entry in std::fs::read_dir(dir.path()).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left over: {name}");
    }
}

fn one_line_error(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.contains(needle), "{needle:?} not in {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn bad_input_is_a_one_line_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.webm");
    let out_s = out.to_str().unwrap();
    // A genome of the wrong length.
    one_line_error(
        &gaitmap(&[
            "render",
            "--robot",
            "robot3",
            "--genome",
            "tests/data/genomes/robot2-forward.json",
            "--out",
            out_s,
        ]),
        "genome has 15 genes but robot3 needs 24",
    );
    // A still asked for as a video, a gait as one picture, an unknown format.
    one_line_error(
        &gaitmap(&["render", "--robot", "robot2", "--out", out_s]),
        "use --out FILE.png",
    );
    let png = dir.path().join("g.png");
    one_line_error(
        &gaitmap(&[
            "render",
            "--robot",
            "robot2",
            "--genome",
            "tests/data/genomes/robot2-forward.json",
            "--out",
            png.to_str().unwrap(),
        ]),
        "a gait is a video",
    );
    one_line_error(
        &gaitmap(&["render", "--robot", "robot2", "--out", "robot.gif"]),
        "cannot tell the format",
    );
    // An unknown cell of a run, and a folder that is no run.
    let run = dir.path().join("run");
    let made = gaitmap(&[
        "run",
        "--robot",
        "robot2",
        "--evaluations",
        "120",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    one_line_error(
        &gaitmap(&[
            "render",
            "--run",
            run.to_str().unwrap(),
            "--cell",
            "999",
            "--out",
            out_s,
        ]),
        "cell 999",
    );
    one_line_error(
        &gaitmap(&[
            "render",
            "--run",
            dir.path().to_str().unwrap(),
            "--best",
            "--out",
            out_s,
        ]),
        "is not a run folder",
    );
    // No OpenGL: no EGL vendor, no display and no Xvfb on PATH.
    let no_gl = Command::new(env!("CARGO_BIN_EXE_gaitmap"))
        .args(["render", "--robot", "robot2", "--out"])
        .arg(dir.path().join("r.png"))
        .env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/vendor.json")
        .env_remove("DISPLAY")
        .env("PATH", dir.path())
        .output()
        .unwrap();
    one_line_error(&no_gl, "libegl1 libegl-mesa0");
    let files: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "run")
        .collect();
    assert!(files.is_empty(), "written despite the errors: {files:?}");

    // The best elite of the run films, and says where it came from.
    let best = dir.path().join("best.webm");
    let ok = gaitmap(&[
        "render",
        "--run",
        run.to_str().unwrap(),
        "--best",
        "--width",
        "96",
        "--height",
        "72",
        "--fps",
        "5",
        "--out",
        best.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&ok.stderr);
    assert!(ok.status.success(), "{stderr}");
    assert!(stderr.contains("(in the run: turn rate"), "{stderr}");
    assert_eq!(probe(&best).1, 25);
}

#[test]
fn without_egl_an_xvfb_of_our_own_renders_the_same_robot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("glx.png");
    let run = Command::new(env!("CARGO_BIN_EXE_gaitmap"))
        .args([
            "render", "--robot", "robot3", "--width", "320", "--height", "240",
        ])
        .arg("--out")
        .arg(&out)
        .env("GAITMAP_GL", "glx")
        .env_remove("DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(stderr.contains("Xvfb started by gaitmap"), "{stderr}");
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&out).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut rgb).unwrap();
    let frame = Frame {
        width: info.width,
        height: info.height,
        rgb,
    };
    assert!(
        share(&frame, is_trunk) > 0.01,
        "the trunk is drawn under GLX too"
    );
}
