//! Issue 14 as whole-program tests: one writer per run folder (claims; two sweeps on one
//! folder at once), damaged files found by their hashes, a merge that refuses the wrong
//! configuration without touching anything, signals that say how to resume, validation
//! that refuses on one line, stale temporary files cleaned at the next start. No test
//! waits for a time: concurrent cases check what holds whatever the interleaving.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use gaitmap::config::Config;
use gaitmap::logs::{Completion, Done};
use gaitmap::sweep::{plan, run_dir};

const BIN: &str = env!("CARGO_BIN_EXE_gaitmap");

use crate::common;
use common::{TINY, gaitmap, quiet_sweep as sweep};

fn write_config(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn ok(o: Output) -> Output {
    assert!(
        o.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_one_line_error(o: &Output, needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{needle}: {err}");
    assert_eq!(err.lines().count(), 1, "{needle}: {err}");
    assert!(err.starts_with("gaitmap: error: "), "{err}");
    assert!(err.contains(needle), "{err:?} lacks {needle:?}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The configuration of `text` as a sweep resolves it (the engine filled in from the build).
fn config(text: &str) -> Config {
    let mut c = Config::from_toml(text, Path::new("x.toml")).unwrap();
    c.resolve_engine().unwrap();
    c
}

/// Every file of a run folder, by name.
fn folder(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

/// Every file below `dir`, by path relative to it, with its bytes.
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let path = e.unwrap().path();
            if path.is_dir() {
                todo.push(path);
            } else {
                let bytes = std::fs::read(&path).unwrap();
                files.push((path.strip_prefix(dir).unwrap().to_path_buf(), bytes));
            }
        }
    }
    files.sort();
    files
}

/// Every run of `text`'s plan is finished in `out` with `text`'s settings and seed.
fn assert_all_runs_of(out: &Path, text: &str) {
    let c = config(text);
    for spec in plan(&c) {
        let dir = run_dir(out, &spec);
        let names: Vec<String> = folder(&dir).into_iter().map(|(n, _)| n).collect();
        assert_eq!(
            names,
            ["archive.csv", "done.json", "meta.json", "progress.csv"],
            "{}",
            dir.display()
        );
        assert!(
            matches!(
                Done::read_valid(&dir, &spec, &c.run_settings()),
                Completion::Finished(_)
            ),
            "{}",
            dir.display()
        );
    }
}

fn spawn_sweep(config: &Path, out: &Path) -> std::process::Child {
    common::quiet_sweep_command(config, out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

const OTHER_SWEEP: &str = "is the folder of another configuration's sweep";

/// Issue 22: a sweep folder belongs to one configuration from the first moment. Two
/// sweeps of different master seeds started at once on one empty folder: before, each
/// made half the runs and `merge` refused the mix for either. Now exactly one owns the
/// folder and makes every run; the other is refused on one line having written nothing.
#[test]
fn two_sweeps_on_one_folder_never_mix_their_files() {
    let tmp = tempfile::tempdir().unwrap();
    let (text_a, text_b) = (
        format!("{TINY}master_seed = 1\n"),
        format!("{TINY}master_seed = 2\n"),
    );
    let a = write_config(tmp.path(), "a.toml", &text_a);
    let b = write_config(tmp.path(), "b.toml", &text_b);
    let out = tmp.path().join("out");
    let (first, second) = (spawn_sweep(&a, &out), spawn_sweep(&b, &out));
    let outcomes = [
        first.wait_with_output().unwrap(),
        second.wait_with_output().unwrap(),
    ];
    let won: Vec<bool> = outcomes.iter().map(|o| o.status.success()).collect();
    assert_eq!(won.iter().filter(|w| **w).count(), 1, "exactly one owns it");
    let (winner, loser) = if won[0] { (0, 1) } else { (1, 0) };
    assert_one_line_error(&outcomes[loser], OTHER_SWEEP);
    assert!(stderr(&outcomes[loser]).contains("nothing was written"));
    let texts = [&text_a, &text_b];
    assert_all_runs_of(&out, texts[winner]);
    // The folder merges as the winner's sweep, and the loser stays refused.
    let m = ok(gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]));
    assert!(String::from_utf8_lossy(&m.stdout).contains("8 of 8 runs finished"));
    let before = tree(&out);
    assert_one_line_error(&sweep([&a, &b][loser], &out), OTHER_SWEEP);
    assert_eq!(tree(&out), before, "the refused sweep wrote something");
}

/// The second order of the race between two configurations on one folder: the other arrives
/// while the first sweep is still running. It is refused on one line; the first finishes
/// intact.
#[test]
fn another_configuration_is_refused_while_the_first_sweep_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let slow = TINY.replace("evaluations = 30", "evaluations = 300");
    let a = write_config(tmp.path(), "a.toml", &slow);
    let b = write_config(tmp.path(), "b.toml", &format!("{slow}master_seed = 7\n"));
    let out = tmp.path().join("out");
    let mut first = spawn_sweep(&a, &out);
    // The folder is the first sweep's from its first moment (an outcome, not a time).
    while !out.join("sweep.toml").exists() {
        assert!(first.try_wait().unwrap().is_none(), "the first sweep ended");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let refused = sweep(&b, &out);
    let running = first.try_wait().unwrap().is_none();
    assert_one_line_error(&refused, OTHER_SWEEP);
    let err = stderr(&refused);
    assert!(
        err.contains("`master_seed = 2024` there, `master_seed = 7` here"),
        "{err}"
    );
    assert!(running, "the premise: the first sweep was still running");
    let o = first.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_all_runs_of(&out, &slow);
    let m = ok(gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]));
    assert!(String::from_utf8_lossy(&m.stdout).contains("8 of 8 runs finished"));
}

/// Issue 26: runs of two engines never mix. A folder whose sweep was started by a build of
/// another engine (its `sweep.toml` names it) is refused before anything is written, and
/// a configuration that names another engine than the build's is refused on one line.
#[test]
fn a_sweep_of_another_engine_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let other_engine = format!("{TINY}engine = \"mujoco 9.9.9\"\n");
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("sweep.toml"), &other_engine).unwrap();
    let before = tree(&out);
    let a = write_config(tmp.path(), "a.toml", TINY);
    assert_one_line_error(&sweep(&a, &out), OTHER_SWEEP);
    assert!(stderr(&sweep(&a, &out)).contains("mujoco 9.9.9"));
    assert_eq!(tree(&out), before, "the refused sweep wrote something");
    // The folder's own configuration, resumed with this build: refused too.
    let fresh = tmp.path().join("fresh");
    let o = sweep(&out.join("sweep.toml"), &fresh);
    assert_one_line_error(&o, "this gaitmap is built with");
    assert!(stderr(&o).contains("mujoco 9.9.9"));
    assert!(!fresh.exists(), "the refused sweep made its folder");
}

/// After the first sweep has finished: another configuration is refused without a
/// byte changing (summary, statistics and report included), the same one resumes.
#[test]
fn another_configuration_is_refused_after_the_first_sweep_finished() {
    let tmp = tempfile::tempdir().unwrap();
    let a = write_config(tmp.path(), "a.toml", TINY);
    let out = tmp.path().join("out");
    ok(sweep(&a, &out));
    let before = tree(&out);
    for (name, text) in [
        ("seed.toml", format!("{TINY}master_seed = 7\n")),
        ("runs.toml", TINY.replace("runs = 2", "runs = 3")),
        (
            "resamples.toml",
            TINY.replace("resamples = 99", "resamples = 98"),
        ),
    ] {
        let other = write_config(tmp.path(), name, &text);
        assert_one_line_error(&sweep(&other, &out), OTHER_SWEEP);
        assert_eq!(
            tree(&out),
            before,
            "{name}: the refused sweep wrote something"
        );
    }
    // The same configuration from another file (e.g. the folder's own sweep.toml) is the
    // same sweep: it resumes, finding everything done.
    let own = out.join("sweep.toml");
    let o = ok(sweep(&own, &out));
    assert!(String::from_utf8_lossy(&o.stdout).contains("8 runs finished"));
    assert_all_runs_of(&out, TINY);
    let m = ok(gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]));
    assert!(String::from_utf8_lossy(&m.stdout).contains("8 of 8 runs finished"));
}

#[test]
fn a_run_held_by_a_live_process_is_skipped_and_left_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(tmp.path(), "tiny.toml", TINY);
    let out = tmp.path().join("out");
    let runs = plan(&self::config(TINY));
    // A live holder on this host: pid 1 always exists and is never us.
    let held = run_dir(&out, &runs[3]);
    std::fs::create_dir_all(&held).unwrap();
    let host = gaitmap::provenance::host_name();
    let claim = format!(
        "{{\"host\": \"{host}\", \"pid\": 1, \"started\": \"2024-01-01T00:00:00Z\", \
         \"heartbeat_unix_s\": {}, \"token\": \"other\"}}\n",
        gaitmap::provenance::unix_time_s()
    );
    std::fs::write(held.join("claim.json"), &claim).unwrap();
    std::fs::write(held.join("progress.csv"), "someone else's").unwrap();

    let o = sweep(&config, &out);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("{host} pid 1 since")),
        "names the holder: {err}"
    );
    assert!(err.contains(&runs[3].name()), "{err}");
    assert!(err.contains("run the same command again"), "{err}");
    assert_eq!(
        std::fs::read_to_string(held.join("progress.csv")).unwrap(),
        "someone else's",
        "a held folder is never cleared"
    );
    assert_eq!(
        std::fs::read_to_string(held.join("claim.json")).unwrap(),
        claim
    );
    // The other seven runs are finished and their claims released.
    let settings = self::config(TINY).run_settings();
    for (i, spec) in runs.iter().enumerate().filter(|(i, _)| *i != 3) {
        let dir = run_dir(&out, spec);
        assert!(
            matches!(
                Done::read_valid(&dir, spec, &settings),
                Completion::Finished(_)
            ),
            "run {i}"
        );
        assert!(!dir.join("claim.json").exists(), "run {i}");
    }
    // When the holder is gone (a dead pid of this host), its claim is taken over.
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    std::fs::write(
        held.join("claim.json"),
        claim.replace("\"pid\": 1,", &format!("\"pid\": {dead},")),
    )
    .unwrap();
    let o = ok(sweep(&config, &out));
    assert!(String::from_utf8_lossy(&o.stdout).contains("8 runs finished"));
    assert!(!held.join("claim.json").exists());
}

/// A job array's task submitted twice: each copy leaves the other's runs alone, but
/// a task must not fail for it (the merge waits `afterok` on every task), so a shard
/// waits for the live holder and then checks or makes the run. Before, it exited 1 and
/// the merge never ran.
#[test]
fn a_shard_waits_for_a_run_held_by_a_live_process() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(tmp.path(), "tiny.toml", TINY);
    let out = tmp.path().join("out");
    let runs = plan(&self::config(TINY));
    let settings = self::config(TINY).run_settings();
    // Shard 1/2 holds runs 1, 3, 5, 7; run 3 is held by a live process of ours.
    let mut holder = Command::new("sleep").arg("600").spawn().unwrap();
    let held = run_dir(&out, &runs[3]);
    std::fs::create_dir_all(&held).unwrap();
    let host = gaitmap::provenance::host_name();
    let claim = format!(
        "{{\"host\": \"{host}\", \"pid\": {}, \"started\": \"2024-01-01T00:00:00Z\", \
         \"heartbeat_unix_s\": {}, \"token\": \"other\"}}\n",
        holder.id(),
        gaitmap::provenance::unix_time_s()
    );
    std::fs::write(held.join("claim.json"), &claim).unwrap();
    std::fs::write(held.join("progress.csv"), "someone else's").unwrap();
    let mut shard = Command::new(BIN)
        .args([
            "sweep",
            "--quiet",
            "--no-media",
            "--threads",
            "1",
            "--shard",
            "1/2",
        ])
        .arg("--config")
        .arg(&config)
        .arg("--out")
        .arg(&out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Its other runs get finished (an outcome, not a time) ...
    let finished = |i: usize| {
        matches!(
            Done::read_valid(&run_dir(&out, &runs[i]), &runs[i], &settings),
            Completion::Finished(_)
        )
    };
    while ![1, 5, 7].into_iter().all(finished) {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    // ... while the held one is left alone and the shard does not end.
    assert_eq!(
        std::fs::read_to_string(held.join("progress.csv")).unwrap(),
        "someone else's"
    );
    assert!(shard.try_wait().unwrap().is_none(), "the shard waits");
    // The holder dies without finishing: its claim is taken over and the run made.
    holder.kill().unwrap();
    holder.wait().unwrap();
    let o = ok(shard.wait_with_output().unwrap());
    let err = stderr(&o);
    assert!(
        err.contains(&format!(
            "waiting for {}: held by {host} pid {} since",
            runs[3].name(),
            holder.id()
        )),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("shard 1/2: 4 runs finished"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(finished(3));
    assert!(!held.join("claim.json").exists());
}

#[test]
fn a_same_size_change_is_found_by_resume_and_merge() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(tmp.path(), "tiny.toml", TINY);
    let out = tmp.path().join("out");
    ok(sweep(&config, &out));
    let runs = plan(&self::config(TINY));
    let settings = self::config(TINY).run_settings();
    let want = folder(&run_dir(&out, &runs[2]));

    // Flip one digit of progress.csv (same size), of archive.csv, of done.json's values
    // (its wall time).
    let flip = |path: &Path| {
        let mut bytes = std::fs::read(path).unwrap();
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let at = match text.find("\"wall_s\": ") {
            // The last digit of the number.
            Some(i) => i + text[i..].find(',').unwrap() - 1,
            None => bytes.iter().rposition(u8::is_ascii_digit).unwrap(),
        };
        assert!(bytes[at].is_ascii_digit());
        bytes[at] = if bytes[at] == b'7' { b'3' } else { b'7' };
        std::fs::write(path, bytes).unwrap();
    };
    let damaged = [
        (runs[2].clone(), "progress.csv"),
        (runs[5].clone(), "archive.csv"),
        (runs[6].clone(), "done.json"),
    ];
    for (spec, file) in &damaged {
        let path = run_dir(&out, spec).join(file);
        let size = std::fs::metadata(&path).unwrap().len();
        flip(&path);
        assert_eq!(std::fs::metadata(&path).unwrap().len(), size);
        let c = Done::read_valid(&run_dir(&out, spec), spec, &settings);
        assert!(
            matches!(&c, Completion::Damaged(why) if why.contains(file)),
            "{c:?}"
        );
    }
    // merge reports them as damaged, to be redone.
    let m = gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]);
    assert_eq!(m.status.code(), Some(3), "{}", stderr(&m));
    let text = String::from_utf8_lossy(&m.stdout);
    assert!(text.contains("5 of 8 runs finished"), "{text}");
    for (spec, file) in &damaged {
        assert!(
            text.contains(&format!("{} (damaged: {file}", spec.name())),
            "{text}"
        );
    }
    // resume says so and redoes them, to the same files as before.
    let o = ok(sweep(&config, &out));
    let err = stderr(&o);
    for (spec, _) in &damaged {
        assert!(err.contains(&format!("damaged {}", spec.name())), "{err}");
    }
    assert_eq!(folder(&run_dir(&out, &runs[2])).len(), want.len());
    for ((name, bytes), (want_name, want_bytes)) in
        folder(&run_dir(&out, &runs[2])).iter().zip(&want)
    {
        assert_eq!(name, want_name);
        if name == "progress.csv" || name == "archive.csv" {
            assert_eq!(bytes, want_bytes, "{name}");
        }
    }
    for (spec, _) in &damaged {
        assert!(matches!(
            Done::read_valid(&run_dir(&out, spec), spec, &settings),
            Completion::Finished(_)
        ));
    }
}

#[test]
fn merge_with_the_wrong_config_refuses_and_touches_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(tmp.path(), "tiny.toml", TINY);
    let out = tmp.path().join("out");
    ok(sweep(&config, &out));
    let outputs = [
        "summary.csv",
        "effects.csv",
        "effects.md",
        "effects.tex",
        "report/index.html",
    ];
    let before: Vec<Vec<u8>> = outputs
        .iter()
        .map(|f| std::fs::read(out.join(f)).unwrap())
        .collect();
    for (name, text, reason) in [
        (
            "seed.toml",
            format!("{TINY}master_seed = 9\n"),
            "made with other settings, seed or engine",
        ),
        (
            "robots.toml",
            TINY.replace("[\"robot2\"]", "[\"robot3\"]"),
            "are not runs of this configuration",
        ),
    ] {
        let wrong = write_config(tmp.path(), name, &text);
        let o = gaitmap(&[
            "merge",
            out.to_str().unwrap(),
            "--no-media",
            "--config",
            wrong.to_str().unwrap(),
        ]);
        assert_one_line_error(&o, reason);
        assert!(stderr(&o).contains("nothing was written"), "{}", stderr(&o));
        assert!(
            !String::from_utf8_lossy(&o.stdout).contains("gaitmap sweep"),
            "no resume hint"
        );
        for (f, want) in outputs.iter().zip(&before) {
            assert_eq!(&std::fs::read(out.join(f)).unwrap(), want, "{f} changed");
        }
    }
    // The right one still merges.
    let m = ok(gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]));
    assert!(String::from_utf8_lossy(&m.stdout).contains("8 of 8 runs finished"));
}

/// Every file under `dir` whose name says it belongs to a live writer: claims, partial
/// progress logs, temporary files.
fn writer_files(dir: &Path) -> Vec<PathBuf> {
    tree(dir)
        .into_iter()
        .map(|(path, _)| path)
        .filter(|path| {
            let name = path.file_name().unwrap().to_string_lossy();
            name == "claim.json" || name.starts_with('.')
        })
        .collect()
}

#[test]
fn sigterm_and_sigint_end_a_sweep_cleanly_with_a_line_saying_how_to_resume() {
    for (signal, threads) in [(libc::SIGTERM, "1"), (libc::SIGINT, "2")] {
        let tmp = tempfile::tempdir().unwrap();
        let config = write_config(
            tmp.path(),
            "slow.toml",
            &TINY.replace("evaluations = 30", "evaluations = 300"),
        );
        let out = tmp.path().join("out");
        let child = Command::new(BIN)
            .args(["sweep", "--no-media", "--threads", threads, "--config"])
            .arg(&config)
            .arg("--out")
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Wait for the work to have started (an outcome, not a time): a claimed run
        // folder with its partial progress log.
        let first = run_dir(&out, &plan(&self::config(TINY))[0]);
        while !(first.join("claim.json").exists() && first.join(".progress.csv.partial").exists()) {
            std::thread::yield_now();
        }
        // SAFETY: signalling our own child.
        unsafe {
            libc::kill(child.id() as libc::pid_t, signal);
        }
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(128 + signal));
        let err = stderr(&o);
        let last = err.lines().last().unwrap();
        assert!(last.starts_with("gaitmap: interrupted;"), "{err}");
        assert!(
            last.contains(&format!(
                "resume with: gaitmap sweep --no-media --threads {threads}"
            )),
            "{err}"
        );
        assert!(
            err.contains("\ngaitmap: interrupted"),
            "the progress line is ended: {err}"
        );
        // Its claims, partial logs and temporary files went with it.
        assert_eq!(writer_files(&out), Vec::<PathBuf>::new(), "signal {signal}");
        // The next start finishes.
        let o = ok(sweep(&config, &out));
        assert!(String::from_utf8_lossy(&o.stdout).contains("8 runs finished"));
    }
}

#[test]
fn stale_temporary_files_are_removed_at_the_next_start() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(tmp.path(), "tiny.toml", TINY);
    let out = tmp.path().join("out");
    ok(sweep(&config, &out));
    let host = gaitmap::provenance::host_name();
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let leftovers = [
        out.join(format!(".summary.csv.tmp-{host}-{dead}")),
        out.join(format!("report/.index.html.tmp-{host}-{dead}")),
    ];
    for f in &leftovers {
        std::fs::write(f, "half").unwrap();
    }
    ok(sweep(&config, &out));
    for f in &leftovers {
        assert!(!f.exists(), "{}", f.display());
    }
}

#[test]
fn bad_configurations_are_refused_on_one_line_before_any_work() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let o = out.to_str().unwrap();
    let cases = [
        (
            TINY.replace("[\"robot2\"]", "[\"robot2\", \"robot2\"]"),
            "sweep.robots lists robot2 twice",
        ),
        (
            TINY.replace("[0.2, 0.8]", "[0.2, 0.20]"),
            "sweep.sigmas lists 0.2 twice",
        ),
        (
            TINY.replace("[5]", "[5, 7, 5]"),
            "sweep.resolutions lists 5 twice",
        ),
        (
            TINY.replace(
                "[\"all-hard\", \"some-soft\"]",
                "[\"all-hard\", \"all-hard\"]",
            ),
            "sweep.mutations lists all-hard twice",
        ),
        (
            format!("{TINY}\n[evaluation]\ntilt_limit_deg = 0.0\n"),
            "tilt_limit_deg",
        ),
        (
            format!("{TINY}\n[evaluation]\ntilt_limit_deg = 200.0\n"),
            "tilt_limit_deg",
        ),
        (
            format!("{TINY}\n[evaluation]\nperiod_s = 1.003\n"),
            "evaluation.period_s = 1.003 s",
        ),
        (
            format!("{TINY}\n[behaviour]\nfitness_scale = -5.0\n"),
            "behaviour.fitness_scale",
        ),
        (
            TINY.replace("initial_population = 10", "initial_population = 0"),
            "initial_population",
        ),
        (
            TINY.replace("initial_population = 10", "initial_population = 50"),
            "--allow-short-budget",
        ),
    ];
    for (text, needle) in cases {
        let config = write_config(tmp.path(), "bad.toml", &text);
        let c = config.to_str().unwrap();
        assert_one_line_error(&gaitmap(&["sweep", "--config", c, "--out", o]), needle);
        assert_one_line_error(
            &gaitmap(&["sweep", "--config", c, "--out", o, "--dry-run"]),
            needle,
        );
        assert!(!out.exists(), "{needle}: created the output folder");
    }
    // The short budget is accepted when asked for.
    let config = write_config(
        tmp.path(),
        "short.toml",
        &TINY.replace("initial_population = 10", "initial_population = 50"),
    );
    let c = config.to_str().unwrap();
    ok(gaitmap(&[
        "sweep",
        "--config",
        c,
        "--out",
        o,
        "--dry-run",
        "--allow-short-budget",
    ]));
}

#[test]
fn huge_counts_are_refused_without_allocating() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let o = out.to_str().unwrap();
    assert_one_line_error(
        &gaitmap(&["run", "--evaluations", "18446744073709551615", "--out", o]),
        "at most 10000000",
    );
    assert_one_line_error(
        &gaitmap(&["run", "--resolution", "4294967295", "--out", o]),
        "resolution",
    );
    assert_one_line_error(
        &gaitmap(&["sweep", "--evaluations", "18446744073709551615", "--out", o]),
        "at most 10000000",
    );
    // clap's own one-line message (and its usage hint) for eval's bound.
    let e = gaitmap(&[
        "eval",
        "--robot",
        "robot2",
        "--random",
        "1",
        "--evaluations",
        "4294967295",
    ]);
    assert_eq!(e.status.code(), Some(2));
    let err = stderr(&e);
    assert!(
        err.contains("10000000") && !err.contains("panicked"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn the_dry_run_checks_the_shard_too() {
    let tmp = tempfile::tempdir().unwrap();
    let o = tmp.path().join("never");
    let o = o.to_str().unwrap();
    for bad in ["4/4", "1/0", "x"] {
        // clap refuses it (a usage error: status 2), on one line like every error.
        let refused = gaitmap(&["sweep", "--dry-run", "--shard", bad, "--out", o]);
        let err = stderr(&refused);
        assert_eq!(refused.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.starts_with(&format!(
                "gaitmap: error: invalid value '{bad}' for '--shard <i/n>'"
            )),
            "{err}"
        );
    }
    let fine = ok(gaitmap(&[
        "sweep",
        "--dry-run",
        "--shard",
        "1/4",
        "--out",
        o,
    ]));
    assert!(String::from_utf8_lossy(&fine.stdout).contains("shard 1/4: 24 of these runs"));
}

#[test]
fn an_os_error_is_said_once() {
    let o = gaitmap(&["sweep", "--dry-run", "--out", "/dev/null/x"]);
    // The dry run writes nothing; the real one must create the folder.
    assert!(o.status.success(), "{}", stderr(&o));
    let o = gaitmap(&["sweep", "--runs", "1", "--out", "/dev/null/x"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.matches("os error").count(), 1, "{err}");
}

#[test]
fn analyze_refuses_a_run_listed_twice() {
    let dir = tempfile::tempdir().unwrap();
    let header = "robot,resolution,mutation,sigma,run,seed,evaluations,stop_reason,\
                  precision,coverage,reliability,qd_score,max_fitness,unstable_evaluations,wall_s";
    let row = "robot3,7,some-soft,0.4,2,99,20000,budget,1.5,0.25,0.375,18.4,3.0,1,12.5";
    let other = "robot3,5,some-soft,0.4,2,98,20000,budget,1.5,0.25,0.375,18.4,3.0,1,12.5";
    std::fs::write(
        dir.path().join("summary.csv"),
        format!("{header}\n{row}\n{other}\n{row}\n"),
    )
    .unwrap();
    let o = gaitmap(&["analyze", dir.path().to_str().unwrap(), "--resamples", "99"]);
    assert_one_line_error(&o, "line 4: the run of line 2 again");
    assert!(!dir.path().join("effects.csv").exists());
}

#[test]
fn one_run_per_combination_is_insufficient_data_everywhere() {
    // --runs 1: every comparison holds one run per value in each group.
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(
        tmp.path(),
        "one.toml",
        &TINY.replace("runs = 2", "runs = 1"),
    );
    let out = tmp.path().join("out");
    let o = ok(sweep(&config, &out));
    let effects = std::fs::read_to_string(out.join("effects.csv")).unwrap();
    let mut rows = csv::Reader::from_reader(effects.as_bytes());
    let header = rows.headers().unwrap().clone();
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let mut count = 0;
    for r in rows.records() {
        let r = r.unwrap();
        assert_eq!(&r[col("significant")], "false", "{r:?}");
        assert!(
            r[col("insufficient_data")].contains("fewer than 3 runs"),
            "{r:?}"
        );
        count += 1;
    }
    assert!(count > 0);
    let md = std::fs::read_to_string(out.join("effects.md")).unwrap();
    assert!(!md.contains("**+") && !md.contains("**-"), "{md}");
    assert!(md.contains("Order: none: insufficient data"), "{md}");
    let html = std::fs::read_to_string(out.join("report/index.html")).unwrap();
    assert!(!html.contains("<td><b>"), "nothing bold in the report");
    assert!(html.contains("insufficient data"), "the report says why");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("none: insufficient data"), "{stdout}");
    assert!(!stdout.contains(" ≻ "), "no order printed: {stdout}");
}
