//! The files of a sweep folder say what they are (docs/file-formats.md, "Versions"): a
//! folder written before `schema_version` existed still reads, inspects, merges, resumes
//! and verifies; a file of a newer version is refused on one line and left as it is; and
//! `progress.csv` is read by its header, whatever the order of its columns.

use std::path::{Path, PathBuf};

use gaitmap::config::Config;
use gaitmap::logs::{self, Completion, Done};
use gaitmap::sweep::{plan, run_dir};

use crate::common;
use common::{fails_with_one_line, gaitmap, quiet_sweep};

/// 2 runs of 30 evaluations (one per operator): a few seconds.
const TWO_RUNS: &str = r#"
[map_elites]
evaluations = 30
initial_population = 10

[sweep]
robots = ["robot2"]
sigmas = [0.2]
resolutions = [5]
mutations = ["all-hard", "some-soft"]
runs = 1
resamples = 99
"#;

/// A finished sweep of [`TWO_RUNS`] in `tmp/out`, and its configuration file.
fn swept(tmp: &Path) -> (PathBuf, PathBuf) {
    let config = tmp.join("two.toml");
    std::fs::write(&config, TWO_RUNS).unwrap();
    let out = tmp.join("out");
    let o = quiet_sweep(&config, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (config, out)
}

fn run_dirs(out: &Path) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    dirs.sort();
    assert_eq!(dirs.len(), 2);
    dirs
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

/// Rewrites a run folder as gaitmap 0.2.0 wrote it: `meta.json` without the field, and
/// `done.json` without it, recording the new meta.json's size and hash and sealed as
/// every marker without a version is ([`Done::write`]).
fn as_before_schema_version(dir: &Path) {
    let meta = dir.join(logs::META_FILE);
    let text = read(&meta);
    let old = text.replacen("  \"schema_version\": 1,\n", "", 1);
    assert_ne!(old, text, "meta.json had the field");
    std::fs::write(&meta, &old).unwrap();
    let mut done: Done = serde_json::from_str(&read(&dir.join("done.json"))).unwrap();
    assert_eq!(done.schema_version, Some(1));
    done.schema_version = None;
    done.marker_blake3 = None;
    done.file_bytes[2] = old.len() as u64;
    done.file_blake3.as_mut().unwrap()[2] = logs::file_blake3(&meta).unwrap();
    done.write(dir).unwrap();
}

fn every_run_finished(out: &Path) {
    let mut config = Config::from_file(&out.join("sweep.toml")).unwrap();
    config.resolve_engine().unwrap();
    for spec in plan(&config) {
        let dir = run_dir(out, &spec);
        let completion = Done::read_valid(&dir, &spec, &config.settings_of(&spec.factors));
        assert!(
            matches!(completion, Completion::Finished(_)),
            "{}: {completion:?}",
            dir.display()
        );
    }
}

#[test]
fn a_folder_written_before_schema_version_reads_merges_resumes_and_verifies() {
    let tmp = tempfile::tempdir().unwrap();
    let (config, out) = swept(tmp.path());
    let sweep_toml = out.join("sweep.toml");
    let text = read(&sweep_toml);
    assert!(text.contains("\nschema_version = 1\n"), "{text}");
    std::fs::write(&sweep_toml, text.replacen("schema_version = 1\n", "", 1)).unwrap();
    for dir in run_dirs(&out) {
        as_before_schema_version(&dir);
    }
    let olds: Vec<String> = run_dirs(&out)
        .iter()
        .map(|d| read(&d.join("done.json")))
        .collect();
    assert!(olds.iter().all(|t| !t.contains("schema_version")));
    every_run_finished(&out);
    let listed = crate::common::inspect_json(&out);
    assert_eq!(listed["counts"]["finished"], 2, "{listed}");

    let merge = gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]);
    let stdout = String::from_utf8_lossy(&merge.stdout);
    assert!(merge.status.success(), "{stdout}");
    assert!(stdout.contains("merge: 2 of 2 runs finished"), "{stdout}");
    // A resume counts the old runs as finished and leaves them as they are.
    let resume = quiet_sweep(&config, &out);
    let stdout = String::from_utf8_lossy(&resume.stdout);
    assert!(resume.status.success(), "{stdout}");
    assert!(stdout.contains("0 made now, 2 already done"), "{stdout}");
    let after: Vec<String> = run_dirs(&out)
        .iter()
        .map(|d| read(&d.join("done.json")))
        .collect();
    assert_eq!(after, olds);
    assert!(!read(&sweep_toml).contains("schema_version"));
}

#[test]
fn files_of_a_newer_schema_version_are_refused_on_one_line_and_left_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let (config, out) = swept(tmp.path());
    let dir = &run_dirs(&out)[0];
    let done = dir.join("done.json");
    let text = read(&done);
    let newer = text.replacen("\"schema_version\": 1,", "\"schema_version\": 2,", 1);
    assert_ne!(newer, text);
    std::fs::write(&done, &newer).unwrap();
    let want = [
        done.to_str().unwrap(),
        "has schema_version 2, newer than the 1",
    ];
    fails_with_one_line(&quiet_sweep(&config, &out), &want, "sweep");
    // Not taken for a damaged run and redone: the folder is as it was.
    assert_eq!(read(&done), newer);
    assert!(dir.join(logs::ARCHIVE_FILE).is_file());
    let merge = gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]);
    fails_with_one_line(&merge, &want, "merge");
    std::fs::write(&done, &text).unwrap();

    let sweep_toml = out.join("sweep.toml");
    let newer = read(&sweep_toml).replacen("schema_version = 1", "schema_version = 2", 1);
    std::fs::write(&sweep_toml, &newer).unwrap();
    let want = [
        sweep_toml.to_str().unwrap(),
        "has schema_version 2, newer than the 1",
    ];
    fails_with_one_line(&quiet_sweep(&config, &out), &want, "sweep");
    let merge = gaitmap(&["merge", out.to_str().unwrap(), "--no-media"]);
    fails_with_one_line(&merge, &want, "merge");
    assert_eq!(read(&sweep_toml), newer);
}

/// `progress.csv` with its columns in `order` (names of its header), the fields moving
/// with their columns.
fn reorder_columns(path: &Path, order: &[&str]) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let headers = reader.headers().unwrap().clone();
    let index: Vec<usize> = order
        .iter()
        .map(|c| headers.iter().position(|h| h == *c).unwrap())
        .collect();
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(order).unwrap();
    for record in reader.records() {
        let record = record.unwrap();
        writer
            .write_record(index.iter().map(|&i| &record[i]))
            .unwrap();
    }
    std::fs::write(path, writer.into_inner().unwrap()).unwrap();
}

#[test]
fn progress_files_are_read_by_their_header() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, out) = swept(tmp.path());
    let dir = out.to_str().unwrap();
    let analyze = || gaitmap(&["analyze", dir, "--at", "10,20,final", "--resamples", "99"]);
    let o = analyze();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let before = read(&out.join("effects-at.csv"));
    assert!(before.lines().count() > 1, "{before}");
    let progress: Vec<PathBuf> = run_dirs(&out)
        .iter()
        .map(|d| d.join(logs::PROGRESS_FILE))
        .collect();
    let header = read(&progress[0]).lines().next().unwrap().to_string();
    let mut reversed: Vec<&str> = header.split(',').collect();
    reversed.reverse();
    for p in &progress {
        reorder_columns(p, &reversed);
    }
    assert!(read(&progress[0]).starts_with("unstable,tilted,inserted,cell,"));
    let o = analyze();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(read(&out.join("effects-at.csv")), before);

    // Without a column the readers need: its name and the file, on one line.
    let without: Vec<&str> = reversed.into_iter().filter(|c| *c != "qd_score").collect();
    reorder_columns(&progress[1], &without);
    let want = [progress[1].to_str().unwrap(), "it has no column `qd_score`"];
    // analyze says what it reads first; the error is the one line after.
    let o = analyze();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{stderr}");
    let errors: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("gaitmap: error:"))
        .collect();
    assert_eq!(errors.len(), 1, "{stderr}");
    for w in want {
        assert!(errors[0].contains(w), "{stderr} lacks {w}");
    }
}
