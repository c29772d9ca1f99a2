//! `gaitmap analyze` as a whole program: a summary.csv in, effects.{csv,md,tex} out, and
//! one-line errors for bad input.

use std::path::Path;

use crate::common;
use common::gaitmap;

const HEADER: &str = "robot,resolution,mutation,sigma,run,seed,evaluations,stop_reason,\
                      precision,coverage,reliability,qd_score,max_fitness,\
                      unstable_evaluations,wall_s";

/// A small sweep with one strong effect: every σ = 0.4 run dominates every σ = 0.05 run in
/// (precision, coverage) within its robot × resolution group (levels differ by robot, so
/// only stratified comparisons see it cleanly). Resolution and operators are noise.
fn strong_sigma_effect() -> String {
    let mut csv = format!("{HEADER}\n");
    let mut k = 0u32;
    for (robot, level) in [("robot2", 5.0), ("robot3", 1.0)] {
        for sigma in ["0.05", "0.4"] {
            for resolution in ["5", "7"] {
                for mutation in ["all-hard", "all-soft", "some-hard", "some-soft"] {
                    for run in 0..3 {
                        k += 1;
                        // Deterministic jitter in [0, 0.3).
                        let jitter = f64::from((k * 7919) % 300) / 1000.0;
                        let (precision, coverage) = if sigma == "0.4" {
                            (level + 0.5 + jitter, 0.6 + jitter)
                        } else {
                            (level + jitter * 0.9, 0.2 + jitter)
                        };
                        let reliability = precision * coverage;
                        csv.push_str(&format!(
                            "{robot},{resolution},{mutation},{sigma},{run},{k},20000,budget,\
                             {precision},{coverage},{reliability},1,1,0,1.5\n"
                        ));
                    }
                }
            }
        }
    }
    csv
}

fn row<'a>(
    rows: &'a [csv::StringRecord],
    header: &csv::StringRecord,
    want: &[(&str, &str)],
) -> &'a csv::StringRecord {
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let matching: Vec<&csv::StringRecord> = rows
        .iter()
        .filter(|r| want.iter().all(|(k, v)| &r[col(k)] == *v))
        .collect();
    assert_eq!(matching.len(), 1, "rows matching {want:?}");
    matching[0]
}

#[test]
fn analyze_finds_a_strong_effect_and_writes_all_tables() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("summary.csv"), strong_sigma_effect()).unwrap();
    let out = gaitmap(&[
        "analyze",
        dir.path().to_str().unwrap(),
        "--resamples",
        "999",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );

    let mut reader = csv::Reader::from_path(dir.path().join("effects.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    for column in [
        "parameter",
        "a",
        "b",
        "measure",
        "delta",
        "ci_low",
        "ci_high",
        "q25",
        "q75",
        "significant",
        "groups",
        "n_a",
        "n_b",
    ] {
        assert!(
            header.iter().any(|h| h == column),
            "effects.csv lacks {column}"
        );
    }
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let num = |r: &csv::StringRecord, name: &str| r[col(name)].parse::<f64>().unwrap();

    // σ: a = 0.4 (the later value) against b = 0.05, complete domination on every measure.
    for measure in ["pareto", "precision", "coverage", "reliability"] {
        let r = row(
            &rows,
            &header,
            &[
                ("parameter", "sigma"),
                ("a", "0.4"),
                ("b", "0.05"),
                ("measure", measure),
            ],
        );
        assert_eq!(num(r, "delta"), 1.0, "{measure}");
        assert_eq!(
            (num(r, "ci_low"), num(r, "ci_high")),
            (1.0, 1.0),
            "{measure}"
        );
        assert_eq!(&r[col("significant")], "true");
        // Grouped by robot × resolution: 4 groups of 4 operators × 3 runs per arm.
        assert_eq!(
            (&r[col("groups")], &r[col("n_a")], &r[col("n_b")]),
            ("4", "48", "48")
        );
    }
    // Every parameter has its comparisons: 1 + 1 + 1 + 1 + 6 pairs on 4 measures.
    assert_eq!(rows.len(), 40);
    let ops = row(
        &rows,
        &header,
        &[
            ("parameter", "mutation"),
            ("a", "some-soft"),
            ("b", "all-hard"),
            ("measure", "pareto"),
        ],
    );
    assert_eq!((&ops[col("groups")], &ops[col("n_a")]), ("8", "24"));
    for r in &rows {
        let (lo, hi, q25, q75, d) = (
            num(r, "ci_low"),
            num(r, "ci_high"),
            num(r, "q25"),
            num(r, "q75"),
            num(r, "delta"),
        );
        assert!(
            -1.0 <= lo && lo <= q25 && q25 <= q75 && q75 <= hi && hi <= 1.0,
            "{r:?}"
        );
        assert!((-1.0..=1.0).contains(&d));
        assert_eq!(
            &r[col("significant")] == "true",
            (lo > 0.0 || hi < 0.0) && r[col("insufficient_data")].is_empty(),
            "{r:?}"
        );
    }

    let md = std::fs::read_to_string(dir.path().join("effects.md")).unwrap();
    assert_eq!(stdout, md, "the command prints the Markdown tables");
    assert!(md.contains("| a \\ b | 0.05 |"), "{md}");
    assert!(md.contains("| 0.4 | **+1.000** [+1.000, +1.000] |"), "{md}");
    assert!(md.contains("Order: 0.4 ≻ 0.05"), "{md}");
    let tex = std::fs::read_to_string(dir.path().join("effects.tex")).unwrap();
    assert!(tex.contains(r"$0.4 \succ 0.05$"), "{tex}");
    assert!(tex.contains(r"\mathbf{+1.000}"), "{tex}");
}

fn assert_one_line_error(dir: &Path, expect: &[&str]) {
    let out = gaitmap(&["analyze", dir.to_str().unwrap(), "--resamples", "99"]);
    assert!(!out.status.success());
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "stderr: {stderr}");
    assert!(stderr.starts_with("gaitmap: error: "), "stderr: {stderr}");
    for part in expect {
        assert!(stderr.contains(part), "stderr {stderr:?} lacks {part:?}");
    }
    assert!(!stderr.contains("panicked"));
    assert!(
        !dir.join("effects.csv").exists(),
        "no output after an error"
    );
}

#[test]
fn malformed_summaries_fail_with_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("summary.csv");

    assert_one_line_error(dir.path(), &["summary.csv", "cannot read"]);

    std::fs::write(&summary, "").unwrap();
    assert_one_line_error(dir.path(), &["summary.csv", "empty"]);

    let good_row = "robot3,7,some-soft,0.4,2,99,20000,budget,1.5,0.25,0.375,18.4,3.0,1,12.5";
    let no_coverage = HEADER.replace("coverage,", "");
    std::fs::write(
        &summary,
        format!("{no_coverage}\nrobot3,7,some-soft,0.4,2,99,20000,budget,1.5,0.375,1,1,1,1\n"),
    )
    .unwrap();
    assert_one_line_error(dir.path(), &["column `coverage`"]);

    std::fs::write(
        &summary,
        format!(
            "{HEADER}\n{good_row}\n{}\n",
            good_row.replace("0.25", "1/4")
        ),
    )
    .unwrap();
    assert_one_line_error(dir.path(), &["line 3", "coverage", "1/4"]);

    std::fs::write(&summary, format!("{HEADER}\n{good_row}\nrobot3,7\n")).unwrap();
    assert_one_line_error(dir.path(), &["summary.csv"]);

    std::fs::write(&summary, format!("{HEADER}\n")).unwrap();
    assert_one_line_error(dir.path(), &["no runs"]);

    std::fs::write(&summary, format!("{HEADER}\n{good_row}\n")).unwrap();
    let out = gaitmap(&[
        "analyze",
        dir.path().to_str().unwrap(),
        "--confidence",
        "99",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--confidence"));
}

/// A sweep whose σ verdict reverses with the budget: up to evaluation 400 every σ 0.1 run
/// has the larger map (coverage 0.3 against 0.1, equal precision), from evaluation 401 on
/// every σ 0.4 run (0.6 against 0.3). One robot, one resolution, one operator, 4 runs each,
/// 1 000 evaluations; progress.csv rows written out by hand (the measures only change
/// at evaluation 401).
fn write_reversing_sweep(dir: &Path) {
    let mut summary = format!("{HEADER}\n");
    for (sigma, before, after) in [("0.1", 0.3, 0.3), ("0.4", 0.1, 0.6)] {
        for run in 0..4u32 {
            let name = format!("robot2-r5-all-hard-s{sigma}-{run:02}");
            let folder = dir.join("runs").join(name);
            std::fs::create_dir_all(&folder).unwrap();
            let mut progress = String::from(
                "evaluation,coverage,precision,reliability,qd_score,fitness,turn_rate,\
                 forward_speed,cell,inserted,tilted,unstable\n",
            );
            for e in 1..=1000u32 {
                // A tiny per-run offset keeps runs distinct but never crosses the gap.
                let c = if e <= 400 { before } else { after } + f64::from(run) * 0.001;
                progress.push_str(&format!(
                    "{e},{c},4,{},{},1,0,0,3,1,0,0\n",
                    4.0 * c,
                    4.0 * c * 25.0
                ));
            }
            std::fs::write(folder.join("progress.csv"), progress).unwrap();
            let c = after + f64::from(run) * 0.001;
            summary.push_str(&format!(
                "robot2,5,all-hard,{sigma},{run},{run},1000,budget,4,{c},{},1,1,0,1.0\n",
                4.0 * c
            ));
        }
    }
    std::fs::write(dir.join("summary.csv"), summary).unwrap();
}

#[test]
fn analyze_at_marks_reads_the_maps_after_each_budget_and_names_the_reversal() {
    let tmp = tempfile::tempdir().unwrap();
    write_reversing_sweep(tmp.path());
    let dir = tmp.path().to_str().unwrap();
    let o = gaitmap(&[
        "analyze",
        dir,
        "--at",
        "350,400,401,final",
        "--resamples",
        "999",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(tmp.path().join("effects-at.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    // Pareto and coverage: 0.4 vs 0.1 is −1 (every pair) up to 400, +1 from 401 on.
    for measure in ["pareto", "coverage"] {
        for (at, want) in [("350", "-1"), ("400", "-1"), ("401", "1"), ("final", "1")] {
            let r = row(
                &rows,
                &header,
                &[("at", at), ("parameter", "sigma"), ("measure", measure)],
            );
            let col = |n: &str| header.iter().position(|h| h == n).unwrap();
            assert_eq!(&r[col("delta")], want, "{measure} at {at}");
            assert_eq!(&r[col("significant")], "true", "{measure} at {at}");
        }
    }
    // Precision is equal everywhere: delta 0, never significant.
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("sigma 0.4 vs 0.1 (pareto) reverses (significant both times, opposite signs) from 400 (-1.000) to 401 (+1.000)"),
        "{stdout}"
    );
    assert_eq!(stdout.matches("reverses").count(), 1, "{stdout}");
    // A bad list is a one-line error.
    let o = gaitmap(&["analyze", dir, "--at", "350,oops"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("\"oops\" is not an evaluation count"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}
