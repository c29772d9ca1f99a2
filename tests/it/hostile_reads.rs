//! Damaged or hostile sweep folders and sizes a sweep would not finish (the first hostile
//! battery's reads and bounds): summaries and archives checked when read, files no sweep
//! writes refused before reading, σ and resolution limits, `--threads` capped, flags that
//! cannot be combined. Each case ends in one line naming the problem and a non-zero exit.

use std::path::Path;

use crate::common;
use common::{fails_with_one_line, gaitmap};

/// Rewrites field `column` of data line `line` (1 = the first after the header) of a CSV
/// file.
fn set_csv_field(path: &Path, line: usize, column: &str, value: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let i = lines[0].split(',').position(|c| c == column).unwrap();
    let mut fields: Vec<String> = lines[line].split(',').map(String::from).collect();
    fields[i] = value.to_string();
    lines[line] = fields.join(",");
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn damaged_summaries_and_archives_are_refused_before_they_count() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("tiny.toml");
    std::fs::write(&config, common::TINY).unwrap();
    let sweep = dir.path().join("sweep");
    let out = common::quiet_sweep(&config, &sweep);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = sweep.join("summary.csv");
    let good = std::fs::read_to_string(&summary).unwrap();
    let s = sweep.to_str().unwrap();
    for (column, value, want) in [
        ("coverage", "7.5", "[0, 1]"),
        ("coverage", "-1", "[0, 1]"),
        ("reliability", "-3", "≥ 0"),
        ("precision", "-0.5", "≥ 0"),
    ] {
        set_csv_field(&summary, 1, column, value);
        for command in ["analyze", "compare", "report"] {
            let mut args = vec![command, s];
            if command == "report" {
                args.push("--no-media");
            }
            fails_with_one_line(
                &gaitmap(&args),
                &["summary.csv", "line 2", column, want],
                &format!("{command} with {column} {value}"),
            );
        }
        std::fs::write(&summary, &good).unwrap();
    }
    // Not a regular file, or larger than any sweep writes: refused before reading.
    std::fs::remove_file(&summary).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &summary).unwrap();
    fails_with_one_line(
        &gaitmap(&["analyze", s]),
        &["summary.csv", "not a regular file"],
        "summary.csv -> /dev/zero",
    );
    std::fs::remove_file(&summary).unwrap();
    let sparse = std::fs::File::create(&summary).unwrap();
    sparse.set_len(2 << 30).unwrap();
    drop(sparse);
    let clock = std::time::Instant::now();
    fails_with_one_line(
        &gaitmap(&["analyze", s]),
        &["summary.csv", "2147483648 bytes"],
        "a 2 GB sparse summary.csv",
    );
    assert!(clock.elapsed().as_secs() < 5, "{:?}", clock.elapsed());
    // Within the size but not text, or one endless line: refused at the first bad byte
    // (a 200 MB line of NULs took 736 MB to read, and was "a header but no runs").
    let sparse = std::fs::File::create(&summary).unwrap();
    sparse.set_len(200 << 20).unwrap();
    drop(sparse);
    fails_with_one_line(
        &gaitmap(&["analyze", s]),
        &["summary.csv", "a NUL byte at byte 0: not a text file"],
        "a 200 MB summary.csv of NULs",
    );
    std::fs::write(&summary, format!("robot,{}", "x".repeat(100_000))).unwrap();
    fails_with_one_line(
        &gaitmap(&["analyze", s]),
        &["summary.csv", "a line longer than 65536 bytes"],
        "one line of 100 kB",
    );
    // Valid rows, but more than the comparisons can hold: 20 002 runs in two cells
    // (1.6 M rows of this kind took 24 GB), or 65 values of σ.
    let header = good.lines().next().unwrap();
    let row = good.lines().nth(1).unwrap();
    let sigma = header.split(',').position(|c| c == "sigma").unwrap();
    let run = header.split(',').position(|c| c == "run").unwrap();
    let rows = |n: usize, sigma_of: &dyn Fn(usize) -> String| {
        let mut text = format!("{header}\n");
        for i in 0..n {
            let mut fields: Vec<String> = row.split(',').map(String::from).collect();
            fields[sigma] = sigma_of(i);
            fields[run] = i.to_string();
            text += &(fields.join(",") + "\n");
        }
        text
    };
    std::fs::write(&summary, rows(20_002, &|i| ["0.2", "0.8"][i % 2].into())).unwrap();
    fails_with_one_line(
        &gaitmap(&["analyze", s]),
        &["the comparisons would pair 100020001 runs", "100000000"],
        "20 002 runs in two cells",
    );
    std::fs::write(&summary, rows(65 * 3, &|i| format!("0.{}", 100 + i % 65))).unwrap();
    fails_with_one_line(
        &gaitmap(&["analyze", s]),
        &["65 values of sigma", "more than the 64"],
        "65 values of σ",
    );
    std::fs::write(&summary, &good).unwrap();
    // An archive's fitness must be finite and ≥ 0: NaN or −50 flipped a normalised δ.
    let run = std::fs::read_dir(sweep.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.join("archive.csv").is_file())
        .unwrap();
    let archive = run.join("archive.csv");
    let kept = std::fs::read_to_string(&archive).unwrap();
    for value in ["NaN", "-50"] {
        set_csv_field(&archive, 1, "fitness", value);
        fails_with_one_line(
            &gaitmap(&["analyze", s, "--normalised", "--resamples", "99"]),
            &["archive.csv", "line 2", "fitness"],
            &format!("archive fitness {value}"),
        );
        std::fs::write(&archive, &kept).unwrap();
    }
    // Flags that cannot be combined say so instead of dropping one.
    let out = gaitmap(&["analyze", s, "--normalised", "--at", "15,final"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("cannot be used with"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn sizes_a_sweep_would_not_finish_are_refused_with_their_limit() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, want) in [
        (
            "sigma",
            "[sweep]\nsigmas = [1e300]\n",
            "sigma must be in [0.0001, 10]",
        ),
        (
            "tiny-sigma",
            "[sweep]\nsigmas = [1e-300]\n",
            "sigma must be in [0.0001, 10]",
        ),
        (
            "resolution",
            "[sweep]\nresolutions = [1000]\n",
            "sweep.resolutions: 1000 is beyond 100",
        ),
    ] {
        let config = dir.path().join(format!("{name}.toml"));
        std::fs::write(&config, text).unwrap();
        fails_with_one_line(
            &gaitmap(&["sweep", "--dry-run", "--config", config.to_str().unwrap()]),
            &[want],
            name,
        );
    }
    // More threads than cores: capped, with a note.
    let out = gaitmap(&["sweep", "--dry-run", "--threads", "100000"]);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--threads 100000 is more than"), "{err}");
    // The probe's flag too (it started 100 000 threads before), and 0 is refused.
    let out = gaitmap(&[
        "probe",
        "--robot",
        "robot2",
        "--runs",
        "1",
        "--evaluations",
        "101",
        "--noise-elites",
        "0",
        "--threads",
        "100000",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--threads 100000 is more than"), "{err}");
    for command in [&["probe", "--robot", "robot2"][..], &["bench"], &["sweep"]] {
        fails_with_one_line(
            &gaitmap(&[command, &["--threads", "0"]].concat()),
            &["--threads must be at least 1"],
            command[0],
        );
    }
}
