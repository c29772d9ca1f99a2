//! The second hostile battery's problems, each as it was found: nothing outside the
//! folder it was given (a run folder that is a symbolic link is never cleared through; an
//! output named by a device, FIFO or socket is refused before anything is written, as a
//! rename over `/dev/null` would break the machine), nothing taken on trust (robots that
//! read other files or are pinned to the world, endless reads, forged markers, huge
//! genes, unbounded plans). Every special file here is made in the test's own temporary
//! folder.

use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::Command;

use crate::common;
use common::{fails_with_one_line, gaitmap, quiet_sweep};

/// A character device with /dev/full's numbers at `path` (as root), else a FIFO: either is
/// a special file that a rename must not replace.
fn special_file(path: &Path) -> &'static str {
    device_or_fifo(path, "7")
}

/// A character device 1:`minor` at `path` when mknod may make one (as root), else a FIFO;
/// says which.
fn device_or_fifo(path: &Path, minor: &str) -> &'static str {
    let made = Command::new("mknod")
        .arg(path)
        .args(["c", "1", minor])
        .status()
        .is_ok_and(|s| s.success());
    if made {
        return "a device";
    }
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
    "a FIFO"
}

fn still_special(path: &Path) -> bool {
    let t = std::fs::symlink_metadata(path).unwrap().file_type();
    t.is_char_device() || t.is_fifo()
}

#[test]
fn a_run_folder_that_is_a_symlink_is_refused_and_nothing_behind_it_deleted() {
    let tmp = tempfile::tempdir().unwrap();
    let victim = tmp.path().join("victim");
    std::fs::create_dir(&victim).unwrap();
    std::fs::write(victim.join("precious.txt"), "keep me").unwrap();
    std::fs::write(victim.join("progress.csv"), "not a run's").unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(
        &config,
        r#"
[map_elites]
evaluations = 12
initial_population = 6

[sweep]
robots = ["robot2"]
sigmas = [0.2]
resolutions = [5]
mutations = ["all-hard"]
runs = 2
resamples = 99
"#,
    )
    .unwrap();
    let out = tmp.path().join("out");
    std::fs::create_dir_all(out.join("runs")).unwrap();
    let link = out.join("runs").join("robot2-r5-all-hard-s0.2-01");
    std::os::unix::fs::symlink(&victim, &link).unwrap();
    let o = quiet_sweep(&config, &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "the linked run cannot be made: {err}");
    assert!(
        err.contains("robot2-r5-all-hard-s0.2-01") && err.contains("symbolic link"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(victim.join("precious.txt")).unwrap(),
        "keep me"
    );
    assert_eq!(
        std::fs::read_to_string(victim.join("progress.csv")).unwrap(),
        "not a run's"
    );
    assert_eq!(std::fs::read_dir(&victim).unwrap().count(), 2);
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    // The other run was made as usual.
    assert!(
        out.join("runs/robot2-r5-all-hard-s0.2-00/done.json")
            .exists()
    );
}

#[test]
fn outputs_never_replace_a_device_or_fifo() {
    let tmp = tempfile::tempdir().unwrap();
    let trace = tmp.path().join("trace.csv");
    let what = special_file(&trace);
    let o = gaitmap(&[
        "eval",
        "--robot",
        "robot2",
        "--random",
        "1",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    fails_with_one_line(&o, &["trace.csv", what], "eval --trace");
    assert!(still_special(&trace));

    // models --out DIR writes DIR/robot2.xml ... through a rename: a special file there
    // stays as it is.
    let models = tmp.path().join("models");
    std::fs::create_dir(&models).unwrap();
    let xml = models.join("robot2.xml");
    let what = special_file(&xml);
    let o = gaitmap(&["models", "--out", models.to_str().unwrap()]);
    fails_with_one_line(&o, &["robot2.xml", what], "models --out");
    assert!(still_special(&xml));
    // Nothing was left beside it: no temporary files.
    let names: Vec<String> = std::fs::read_dir(&models)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["robot2.xml"], "{names:?}");
}

/// An MJCF that reads another file (an include, a mesh, a compiler folder) is refused on
/// one line: those bytes would be in neither the robot's hash nor its runs' records.
#[test]
fn an_mjcf_that_reads_other_files_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let description = std::fs::read_to_string("robots/examples/lizard-mjcf.toml").unwrap();
    let xml = std::fs::read_to_string("robots/examples/lizard.xml").unwrap();
    std::fs::write(tmp.path().join("extra.xml"), "<mujoco/>").unwrap();
    let robot = tmp.path().join("lizard-mjcf.toml");
    std::fs::write(&robot, &description).unwrap();
    // As shipped, self-contained: it evaluates.
    std::fs::write(tmp.path().join("lizard.xml"), &xml).unwrap();
    let ok = gaitmap(&["eval", "--robot", robot.to_str().unwrap(), "--random", "1"]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    for (insert, want) in [
        (
            "<include file=\"extra.xml\"/>",
            "<include file=\"extra.xml\">",
        ),
        (
            "<asset><mesh name=\"shell\" file=\"shell.stl\"/></asset>",
            "<mesh file=\"shell.stl\">",
        ),
        (
            "<compiler meshdir=\"meshes\"/>",
            "<compiler meshdir=\"meshes\">",
        ),
    ] {
        let edited = xml.replacen("<worldbody>", &format!("{insert}<worldbody>"), 1);
        assert_ne!(edited, xml);
        std::fs::write(tmp.path().join("lizard.xml"), &edited).unwrap();
        let o = gaitmap(&["eval", "--robot", robot.to_str().unwrap(), "--random", "1"]);
        fails_with_one_line(&o, &["mjcf.file", want, "self-contained"], insert);
    }
}

/// A robot welded (or connected) to the world scores every gait as a steady stand: the
/// battery's weld gave fitness 11.45 at speed 0 for every gait. Refused on one line.
#[test]
fn an_mjcf_that_pins_its_robot_to_the_world_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let description = std::fs::read_to_string("robots/examples/lizard-mjcf.toml").unwrap();
    let xml = std::fs::read_to_string("robots/examples/lizard.xml").unwrap();
    let robot = tmp.path().join("lizard-mjcf.toml");
    std::fs::write(&robot, &description).unwrap();
    for (constraint, want) in [
        ("<weld body1=\"base\"/>", "<weld body1=\"base\">"),
        (
            "<connect body1=\"world\" body2=\"base\" anchor=\"0 0 0\"/>",
            "<connect body1=\"world\" body2=\"base\">",
        ),
    ] {
        let edited = xml.replacen(
            "</mujoco>",
            &format!("<equality>{constraint}</equality></mujoco>"),
            1,
        );
        assert_ne!(edited, xml);
        std::fs::write(tmp.path().join("lizard.xml"), &edited).unwrap();
        let o = gaitmap(&["eval", "--robot", robot.to_str().unwrap(), "--random", "1"]);
        fails_with_one_line(&o, &["mjcf.file", want, "world"], constraint);
    }
}

/// A zero device (/dev/zero's numbers, made here) as root, else a FIFO without a writer:
/// read without a bound, either would never end.
fn endless_file(path: &Path) {
    device_or_fifo(path, "5");
}

/// Every file gaitmap reads whole is a regular file of bounded size: a description,
/// `mjcf.file`, `--config`, `--genome`, `--study`, a folder's `sweep.toml` and `claim.json`
/// pointed at an endless file are refused at once, on one line, instead of being read
/// until memory runs out.
#[test]
fn endless_files_are_refused_before_they_are_read() {
    let tmp = tempfile::tempdir().unwrap();
    let zero = tmp.path().join("zero");
    endless_file(&zero);
    let z = zero.to_str().unwrap();
    let link = |name: &str| {
        let p = tmp.path().join(name);
        std::os::unix::fs::symlink(&zero, &p).unwrap();
        p.to_str().unwrap().to_string()
    };
    let started = std::time::Instant::now();
    let description = link("robot.toml");
    for (args, what) in [
        (
            vec!["eval", "--robot", description.as_str(), "--random", "1"],
            "description",
        ),
        (vec!["eval", "--robot", "robot2", "--genome", z], "--genome"),
        (vec!["sweep", "--config", z, "--dry-run"], "--config"),
        (vec!["analyze", "--study", z], "--study"),
    ] {
        let o = gaitmap(&args);
        fails_with_one_line(&o, &["not a regular file"], what);
    }
    // mjcf.file: the lizard's description beside an endless lizard.xml.
    let lizard = tmp.path().join("lizard");
    std::fs::create_dir(&lizard).unwrap();
    std::fs::copy(
        "robots/examples/lizard-mjcf.toml",
        lizard.join("lizard-mjcf.toml"),
    )
    .unwrap();
    std::os::unix::fs::symlink(&zero, lizard.join("lizard.xml")).unwrap();
    let o = gaitmap(&[
        "eval",
        "--robot",
        lizard.join("lizard-mjcf.toml").to_str().unwrap(),
        "--random",
        "1",
    ]);
    fails_with_one_line(&o, &["mjcf.file", "not a regular file"], "mjcf.file");
    // A sweep folder whose sweep.toml is endless.
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&zero, out.join("sweep.toml")).unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(&config, "[map_elites]\nevaluations = 12\ninitial_population = 6\n[sweep]\nrobots = [\"robot2\"]\nsigmas = [0.2]\nresolutions = [5]\nmutations = [\"all-hard\"]\nruns = 1\n").unwrap();
    let o = quiet_sweep(&config, &out);
    fails_with_one_line(&o, &["sweep.toml", "not a regular file"], "DIR/sweep.toml");
    assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
}

/// Names are bounded where a robot is read, so that gaitmap never writes a file its own
/// readers refuse: a 100 000-character actuator name used to be accepted, then the
/// sweep refused its own archive.csv (a line over 64 KiB).
#[test]
fn names_are_bounded_when_a_robot_is_read() {
    let tmp = tempfile::tempdir().unwrap();
    let description = std::fs::read_to_string("robots/examples/lizard-mjcf.toml").unwrap();
    std::fs::copy("robots/examples/lizard.xml", tmp.path().join("lizard.xml")).unwrap();
    let long = "a".repeat(100_000);
    for (from, to, want) in [
        (
            "left = \"fl_hip\"",
            format!("left = \"{long}\""),
            "mjcf.pairs[0].left",
        ),
        (
            "name = \"front_hip\"",
            format!("name = \"{long}\""),
            "mjcf.pairs[0].name",
        ),
        (
            "name = \"lizard\"",
            format!("name = \"{}\"", "l".repeat(65)),
            "name",
        ),
    ] {
        let edited = description.replacen(from, &to, 1);
        assert_ne!(edited, description, "{from}");
        let robot = tmp.path().join("lizard-mjcf.toml");
        std::fs::write(&robot, edited).unwrap();
        let o = gaitmap(&["eval", "--robot", robot.to_str().unwrap(), "--random", "1"]);
        fails_with_one_line(&o, &[want, "64"], from);
        assert!(o.stderr.len() < 2_000, "the message quotes no whole name");
    }
}

/// A marker cannot put other numbers into summary.csv: a done.json hand-edited to an
/// unsealed marker of an earlier version, with a forged precision, counts as damaged
/// (its measures are recomputed from archive.csv), and merge leaves it out.
#[test]
fn a_forged_marker_never_reaches_the_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(
        &config,
        "[map_elites]\nevaluations = 12\ninitial_population = 6\n[sweep]\nrobots = [\"robot2\"]\nsigmas = [0.2]\nresolutions = [5]\nmutations = [\"all-hard\"]\nruns = 2\nresamples = 99\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let o = quiet_sweep(&config, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let done_path = out.join("runs/robot2-r5-all-hard-s0.2-00/done.json");
    let mut done: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&done_path).unwrap()).unwrap();
    let honest = done["precision"].as_f64().unwrap();
    assert!((honest - 9.908).abs() > 1e-3);
    done["precision"] = serde_json::json!(9.908);
    done["marker_blake3"] = serde_json::Value::Null;
    done["file_blake3"] = serde_json::Value::Null;
    std::fs::write(&done_path, serde_json::to_string_pretty(&done).unwrap()).unwrap();
    let o = gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]);
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap_or_default();
    assert!(!summary.contains("9.908"), "{summary}");
    assert_eq!(
        summary.lines().count(),
        2,
        "the header and the honest run: {summary}"
    );
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let said = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(said.contains("robot2-r5-all-hard-s0.2-00"), "{said}");
}

/// The limits docs/file-formats.md promises are the CLI's: --resamples over 10⁷ is refused on one
/// line (it aborted after asking for 10 GB), a plan of more runs than a sweep may hold is
/// refused before it is built, and the dry run's cost does not wrap.
#[test]
fn promised_limits_are_enforced_before_work_starts() {
    let tmp = tempfile::tempdir().unwrap();
    let table = tmp.path().join("t.csv");
    std::fs::write(&table, "run,k,precision,coverage\n0,a,1,0.1\n1,b,2,0.2\n").unwrap();
    let o = gaitmap(&[
        "analyze",
        "--table",
        table.to_str().unwrap(),
        "--objectives",
        "precision:max,coverage:max",
        "--factor",
        "k",
        "--resamples",
        "100000000",
    ]);
    fails_with_one_line(&o, &["--resamples", "10000000"], "--resamples 1e8");
    let config = tmp.path().join("big.toml");
    std::fs::write(
        &config,
        "[sweep]\nruns = 1000\n[sweep.factors]\n\"map_elites.initial_population\" = [10, 20, 30, 40, 50, 60, 70, 80, 90, 100]\n",
    )
    .unwrap();
    let started = std::time::Instant::now();
    let o = gaitmap(&["sweep", "--config", config.to_str().unwrap(), "--dry-run"]);
    fails_with_one_line(
        &o,
        &["2400000 runs", "100000"],
        "a plan of 2.4 million runs",
    );
    assert!(started.elapsed().as_secs() < 10);
    // A plan near the largest a sweep may hold, at the largest budget and the longest
    // evaluation, projects its exact step count (the count is 128-bit: no plan wraps).
    std::fs::write(
        &config,
        "[evaluation]\nperiod_s = 60.0\nevaluation_periods = 1000\n[map_elites]\nevaluations = 10000000\n[sweep]\nruns = 400\n",
    )
    .unwrap();
    let o = gaitmap(&["sweep", "--config", config.to_str().unwrap(), "--dry-run"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let steps: u128 = 96_000 * 10_000_000 * 1_001 * 60 * 128;
    assert!(
        text.contains(&format!("{steps} physics steps")),
        "{}",
        text.lines().last().unwrap_or("")
    );
}

/// An analysis of a table never writes over its own input, and its column names never
/// become paths: `eval/return` made analyze fail half-way, a name with `../` wrote a
/// figure outside --out.
#[test]
fn a_tables_names_stay_inside_its_output_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("study");
    std::fs::create_dir(&dir).unwrap();
    let mut rows = String::from("run,algo,eval/return,../escape\n");
    for i in 0..8 {
        let algo = if i % 2 == 0 { "a" } else { "b" };
        rows.push_str(&format!("{i},{algo},{},{}\n", i * 3 % 7, (i * 5) % 4));
    }
    // Named as an output of the analysis, in the folder it would write to: refused, kept.
    let table = dir.join("effects.csv");
    std::fs::write(&table, &rows).unwrap();
    let args = |t: &Path| {
        vec![
            "analyze".to_string(),
            "--table".into(),
            t.to_str().unwrap().into(),
            "--objectives".into(),
            "eval/return:max,../escape:min".into(),
            "--factor".into(),
            "algo".into(),
            "--resamples".into(),
            "99".into(),
        ]
    };
    let run = |a: Vec<String>| gaitmap(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let o = run(args(&table));
    fails_with_one_line(&o, &["effects.csv", "--out"], "a table named effects.csv");
    assert_eq!(std::fs::read_to_string(&table).unwrap(), rows);
    // Under another name the same table is analysed, and everything lands inside --out.
    let table = dir.join("runs.csv");
    std::fs::write(&table, &rows).unwrap();
    let out = dir.join("out");
    let mut a = args(&table);
    a.extend(["--out".to_string(), out.to_str().unwrap().to_string()]);
    let o = run(a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut outside: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    outside.sort();
    assert_eq!(outside, ["effects.csv", "out", "runs.csv"], "{outside:?}");
    assert!(
        std::fs::read_dir(tmp.path()).unwrap().count() == 1,
        "nothing beside the study folder"
    );
    assert!(out.join("effects.csv").is_file());
}

/// Huge finite values end within seconds: extents of ±1e308 are refused on one line, and
/// a table whose objectives reach ±1e308 is analysed and drawn (the report's axes looped
/// for ever on a span that overflowed to infinity).
#[test]
fn huge_finite_values_end_within_seconds() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(
        &config,
        "[map_elites]\nturn_rate_extent = [-1e308, 1e308]\n",
    )
    .unwrap();
    let o = gaitmap(&["sweep", "--config", config.to_str().unwrap(), "--dry-run"]);
    fails_with_one_line(&o, &["turn_rate_extent", "1000000"], "extents of ±1e308");
    let table = tmp.path().join("runs.csv");
    let mut rows = String::from("run,algo,qd,cost\n");
    for i in 0..8 {
        let algo = if i % 2 == 0 { "a" } else { "b" };
        let big = if i % 3 == 0 { "1e308" } else { "-1e308" };
        rows.push_str(&format!("{i},{algo},{big},{}\n", f64::from(i) * 1.7e307));
    }
    std::fs::write(&table, rows).unwrap();
    let started = std::time::Instant::now();
    let o = gaitmap(&[
        "analyze",
        "--table",
        table.to_str().unwrap(),
        "--objectives",
        "qd:max,cost:min",
        "--factor",
        "algo",
        "--resamples",
        "99",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(started.elapsed().as_secs() < 30, "{:?}", started.elapsed());
    assert!(tmp.path().join("report/index.html").is_file());
}

/// compare names the confidence its effects were computed at: a 50 % interval was printed
/// as "[99 % interval]" and judged against the paper's.
#[test]
fn compare_labels_the_confidence_of_its_intervals() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(
        &config,
        "[map_elites]\nevaluations = 12\ninitial_population = 6\n[sweep]\nrobots = [\"robot3\"]\nsigmas = [0.05, 0.2]\nresolutions = [5]\nmutations = [\"all-hard\"]\nruns = 3\nresamples = 99\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let o = quiet_sweep(&config, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = out.to_str().unwrap();
    let o = gaitmap(&["compare", dir]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("[99 % interval]") && !text.contains("note: our intervals"),
        "{text}"
    );
    let o = gaitmap(&["analyze", dir, "--confidence", "0.5", "--resamples", "99"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = gaitmap(&["compare", dir]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("[50 % interval]") && text.contains("note: our intervals are 50 %"),
        "{text}"
    );
    assert!(!text.contains("[99 % interval]"), "{text}");
}

/// Problem 11: ffmpeg refusing its parameters ended gaitmap with SIGPIPE (exit 141, no
/// message, the temporary video and ffmpeg's log left behind).
#[test]
fn an_encoder_that_refuses_fails_on_one_line_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let render =
        |out: &str, [width, height]: [&str; 2], extra: &[&str], path: Option<&std::ffi::OsStr>| {
            let mut command = Command::new(env!("CARGO_BIN_EXE_gaitmap"));
            command
                .current_dir(dir.path())
                .args(["render", "--robot", "robot2", "--genome"])
                .arg(
                    Path::new(env!("CARGO_MANIFEST_DIR"))
                        .join("tests/data/genomes/robot2-forward.json"),
                )
                .args(["--out", out, "--width", width, "--height", height])
                .args(extra);
            if let Some(p) = path {
                command.env("PATH", p);
            }
            command.output().unwrap()
        };
    let left = || -> Vec<String> {
        std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n != "bin")
            .collect()
    };

    let out = render("g.webm", ["64", "48"], &["--quality", "70"], None);
    fails_with_one_line(&out, &["g.webm", "quality 70", "0-63"], "VP9 quality 70");
    let out = render("g.mp4", ["64", "48"], &["--quality", "52"], None);
    fails_with_one_line(&out, &["g.mp4", "quality 52", "0-51"], "H.264 quality 52");
    let out = render("g.mp4", ["65", "49"], &[], None);
    fails_with_one_line(
        &out,
        &["g.mp4", "even width and height", "65 × 49"],
        "odd MP4",
    );
    assert_eq!(left(), Vec::<String>::new(), "nothing is written");

    // An encoder that stops at once, as ffmpeg does on a setting it refuses: its own
    // message, on one line, and neither the temporary video nor the log stays.
    let path = common::fake_ffmpeg(
        dir.path(),
        "echo 'fake encoder: parameter refused' >&2\nexit 1\n",
    );
    let out = render("g.webm", ["64", "48"], &[], Some(&path));
    fails_with_one_line(
        &out,
        &["g.webm", "fake encoder: parameter refused"],
        "encoder that stops",
    );
    assert_eq!(left(), Vec::<String>::new(), "nothing is left behind");
}
