//! The second hostile battery's WEAK cases (its problem 15): answers that were not wrong
//! enough to lose data but told the user something false or too little. Each test fails
//! on the code before the fix.

use std::path::Path;
use std::process::Command;

use crate::common;
use common::{fails_with_one_line, gaitmap, quiet_sweep};

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A sweep configuration of robot2 at one σ, resolution and operator, with `extra` after
/// its `[sweep]` table's keys.
fn one_cell(evaluations: u32, runs: u32, extra: &str) -> String {
    format!(
        "[map_elites]\nevaluations = {evaluations}\ninitial_population = 6\n[sweep]\n\
         robots = [\"robot2\"]\nsigmas = [0.2]\nresolutions = [5]\nmutations = [\"all-hard\"]\n\
         runs = {runs}\nresamples = 99\n{extra}"
    )
}

/// A run folder's name longer than a file name may be was refused only when the first run
/// was claimed ("cannot claim PATH", without the reason); the dry run listed the plan as
/// fine. Now both refuse it before anything is written.
#[test]
fn run_folder_names_too_long_for_a_file_name_are_refused_by_the_dry_run() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    let factors = "[sweep.factors]\n\
        \"behaviour.straight_radius_m\" = [123456.123456789]\n\
        \"behaviour.se_r_weight\" = [10.123456789123]\n\
        \"behaviour.height_scale_m\" = [0.0512345678912]\n\
        \"behaviour.fitness_scale\" = [5.00000000001]\n\
        \"map_elites.initial_sigma\" = [0.123456789012345]\n\
        \"map_elites.tilted_stop\" = [12345]\n\
        \"evaluation.pre_evaluation_periods\" = [123]\n\
        \"evaluation.evaluation_periods\" = [123]\n";
    std::fs::write(&config, one_cell(30, 1, factors)).unwrap();
    let out = tmp.path().join("out");
    for dry in [true, false] {
        let mut args = vec!["sweep", "--config", config.to_str().unwrap()];
        args.extend(["--out", out.to_str().unwrap(), "--no-media", "--quiet"]);
        if dry {
            args.push("--dry-run");
        }
        let o = gaitmap(&args);
        fails_with_one_line(&o, &["run folder's name", "255"], "long names");
    }
    assert!(!out.exists(), "nothing is written");
}

/// `runs/` as a file failed every run one by one, then said "the others are finished".
#[test]
fn a_runs_entry_that_is_a_file_is_refused_before_any_run() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(&config, one_cell(12, 2, "")).unwrap();
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("runs"), "not a folder").unwrap();
    let o = quiet_sweep(&config, &out);
    fails_with_one_line(&o, &["runs is a file", "not a plain folder"], "runs/ file");
    assert!(!text(&o.stderr).contains("others are finished"));
    assert_eq!(
        std::fs::read_to_string(out.join("runs")).unwrap(),
        "not a folder"
    );
}

/// `--evaluations` beside a factor of `map_elites.evaluations` was silently ignored.
#[test]
fn an_evaluations_flag_beside_a_factor_of_the_same_key_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    let factor = "[sweep.factors]\n\"map_elites.evaluations\" = [12, 24]\n";
    std::fs::write(&config, one_cell(12, 1, factor)).unwrap();
    let o = gaitmap(&[
        "sweep",
        "--config",
        config.to_str().unwrap(),
        "--evaluations",
        "30",
        "--dry-run",
    ]);
    fails_with_one_line(
        &o,
        &["--evaluations 30", "\"map_elites.evaluations\""],
        "flag and factor",
    );
}

/// One finished sweep, then three files edited by hand: `analyze --at` read a progress
/// file that disagrees with the summary, `analyze --normalised` and `report` took an
/// archive with a cell twice, and merge's resume hint was not quoted for the shell.
#[test]
fn edited_run_files_are_refused_and_the_resume_hint_is_quoted() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(&config, one_cell(12, 3, "")).unwrap();
    let out = tmp.path().join("a sweep's folder");
    let o = quiet_sweep(&config, &out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let dir = out.to_str().unwrap();
    let run = out.join("runs/robot2-r5-all-hard-s0.2-00");

    // progress.csv's last row against summary.csv.
    let progress = run.join("progress.csv");
    let honest = std::fs::read_to_string(&progress).unwrap();
    let mut lines: Vec<String> = honest.lines().map(String::from).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let column = header.iter().position(|c| *c == "precision").unwrap();
    let last = lines.len() - 1;
    let mut row: Vec<String> = lines[last].split(',').map(String::from).collect();
    row[column] = format!("{}", row[column].parse::<f64>().unwrap() + 0.5);
    lines[last] = row.join(",");
    std::fs::write(&progress, lines.join("\n") + "\n").unwrap();
    let o = gaitmap(&["analyze", dir, "--at", "8,final", "--resamples", "99"]);
    // Its first line on stderr says what it reads; the error is the one after it.
    let errors: Vec<String> = text(&o.stderr)
        .lines()
        .filter(|l| l.starts_with("gaitmap: error:"))
        .map(String::from)
        .collect();
    assert!(o.status.code() == Some(1), "{}", text(&o.stderr));
    assert_eq!(errors.len(), 1, "{errors:?}");
    for want in ["progress.csv", "summary.csv", "disagree"] {
        assert!(errors[0].contains(want), "{errors:?}");
    }
    std::fs::write(&progress, honest).unwrap();

    // A cell twice in archive.csv.
    let archive = run.join("archive.csv");
    let honest = std::fs::read_to_string(&archive).unwrap();
    let second = honest.lines().nth(1).unwrap();
    std::fs::write(&archive, format!("{honest}{second}\n")).unwrap();
    for args in [
        vec!["analyze", dir, "--normalised", "--resamples", "99"],
        vec!["report", dir, "--no-media"],
    ] {
        let o = gaitmap(&args);
        fails_with_one_line(&o, &["archive.csv", "one elite per cell"], &args.join(" "));
    }
    std::fs::write(&archive, honest).unwrap();

    // merge's hint for the missing run, pasted into a shell, must name this folder.
    std::fs::remove_file(run.join("done.json")).unwrap();
    let o = gaitmap(&["merge", dir, "--no-media"]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o.stderr));
    let said = text(&o.stdout);
    let hint = said
        .lines()
        .find(|l| l.trim_start().starts_with("gaitmap sweep"))
        .unwrap_or_else(|| panic!("no resume hint in {said}"));
    let words = Command::new("sh")
        .args(["-c", &format!("printf '%s\\n' {}", hint.trim())])
        .output()
        .unwrap();
    let words: Vec<String> = text(&words.stdout).lines().map(String::from).collect();
    let at = words.iter().position(|w| w == "--out").unwrap();
    assert_eq!(Path::new(&words[at + 1]), out, "{hint}");
}

/// A table whose factor column spells one number twice (`0.05`, `0.050`) was analysed as
/// two values of it.
#[test]
fn a_table_that_spells_one_number_two_ways_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let table = tmp.path().join("t.csv");
    let mut csv = String::from("run,sigma,qd,cost\n");
    for i in 0..12 {
        let sigma = ["0.05", "0.050", "0.1"][i % 3];
        csv.push_str(&format!("{i},{sigma},{},{}\n", i % 5, i % 7));
    }
    std::fs::write(&table, csv).unwrap();
    let o = gaitmap(&[
        "analyze",
        "--table",
        table.to_str().unwrap(),
        "--objectives",
        "qd:max,cost:min",
        "--factor",
        "sigma",
        "--resamples",
        "99",
    ]);
    fails_with_one_line(&o, &["sigma", "`0.05`", "`0.050`"], "two spellings");
    assert!(!tmp.path().join("effects.csv").exists());
}

/// bench's memory trace was checked only after every measurement, and its error named the
/// sweep's `--evaluations`.
#[test]
fn bench_refuses_a_memory_trace_it_cannot_make_before_measuring() {
    for memory in ["50", "20000000"] {
        let started = std::time::Instant::now();
        let o = gaitmap(&["bench", "--memory", memory]);
        fails_with_one_line(&o, &["--memory", memory], "bench --memory");
        assert!(!text(&o.stderr).contains("--evaluations"));
        assert!(started.elapsed().as_secs() < 30, "refused before measuring");
    }
}

/// A description called robot3 that is not the built-in robot3 was compared with the
/// paper's robot3 without a word.
#[test]
fn compare_says_when_robot3_is_another_description() {
    let tmp = tempfile::tempdir().unwrap();
    let robot = tmp.path().join("robot3.toml");
    let builtin = include_str!("../../robots/robot3.toml");
    assert!(builtin.contains("friction = 0.3"));
    std::fs::write(&robot, builtin.replace("friction = 0.3", "friction = 0.35")).unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(
        &config,
        format!(
            "[map_elites]\nevaluations = 12\ninitial_population = 6\n[sweep]\n\
             robots = [{:?}]\nsigmas = [0.2, 0.4]\nresolutions = [5]\n\
             mutations = [\"all-hard\"]\nruns = 1\nresamples = 99\n",
            robot.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let o = quiet_sweep(&config, &out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = gaitmap(&["compare", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let said = text(&o.stdout);
    assert!(
        said.contains("robot3 here is another robot description called robot3"),
        "{said}"
    );
    let report = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    assert!(report.contains("another robot description called robot3"));

    // The built-in robot3 gets no such note.
    let config = tmp.path().join("builtin.toml");
    std::fs::write(
        &config,
        std::fs::read_to_string(tmp.path().join("c.toml"))
            .unwrap()
            .replace(&format!("{:?}", robot.to_str().unwrap()), "\"robot3\""),
    )
    .unwrap();
    let out = tmp.path().join("builtin");
    let o = quiet_sweep(&config, &out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = gaitmap(&["compare", out.to_str().unwrap()]);
    assert!(!text(&o.stdout).contains("another robot description"));
}

/// An interrupted video left its temporary file (and ffmpeg's log) behind. An encoder that
/// writes whatever it reads stands in for ffmpeg, so the temporary video exists when the
/// SIGTERM comes.
#[test]
fn an_interrupted_video_leaves_nothing_behind() {
    let tmp = tempfile::tempdir().unwrap();
    let path = common::fake_ffmpeg(tmp.path(), "for a; do out=$a; done\nexec cat > \"$out\"\n");
    let work = tmp.path().join("work");
    std::fs::create_dir(&work).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitmap"))
        .current_dir(&work)
        .env("PATH", path)
        .args(["render", "--robot", "robot2", "--genome"])
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/genomes/robot2-forward.json"))
        .args([
            "--out",
            "g.webm",
            "--evaluations",
            "20",
            "--width",
            "64",
            "--height",
            "48",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let files = || -> Vec<String> {
        std::fs::read_dir(&work)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect()
    };
    let started = std::time::Instant::now();
    while !files()
        .iter()
        .any(|f| f.contains(".tmp-") && !f.ends_with(".log"))
    {
        assert!(
            started.elapsed().as_secs() < 60,
            "no temporary video: {:?}",
            files()
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // SAFETY: a signal to the child this test started.
    unsafe {
        libc::kill(child.id() as i32, libc::SIGTERM);
    }
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(143), "ended by the signal: {status:?}");
    std::thread::sleep(std::time::Duration::from_millis(200));
    assert_eq!(files(), Vec::<String>::new(), "nothing is left");
}
