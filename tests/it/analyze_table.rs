//! `gaitmap analyze --table`: the paper's analysis of any tool's table of runs. The deltas
//! are checked against values worked out by hand; the bad tables against one-line errors.

use crate::common;

use std::path::Path;

use common::{fails_with_one_line, gaitmap};

/// Two tasks × two learning rates × 3 runs. In task t1 every run of lr 0.1 dominates every
/// run of lr 0.01 (more qd, less cost); in t2 lr 0.1 has more qd but more cost too.
const TABLE: &str = "\
run,task,lr,qd,cost
1,t1,0.01,1,10
2,t1,0.01,2,11
3,t1,0.01,3,12
4,t1,0.1,5,5
5,t1,0.1,6,6
6,t1,0.1,7,7
7,t2,0.01,1,1
8,t2,0.01,2,2
9,t2,0.01,3,3
10,t2,0.1,5,8
11,t2,0.1,6,9
12,t2,0.1,7,10
";

fn analyze(dir: &Path, table: &str, extra: &[&str]) -> std::process::Output {
    let path = dir.join("runs.csv");
    std::fs::write(&path, table).unwrap();
    let out = dir.join("out");
    let mut args = vec![
        "analyze",
        "--table",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--resamples",
        "199",
    ];
    args.extend(extra);
    gaitmap(&args)
}

/// effects.csv's delta and group count of one comparison.
fn delta(dir: &Path, parameter: &str, measure: &str) -> (f64, usize) {
    let mut r = csv::Reader::from_path(dir.join("out/effects.csv")).unwrap();
    let headers = r.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    for row in r.records() {
        let row = row.unwrap();
        if &row[col("parameter")] == parameter && &row[col("measure")] == measure {
            return (
                row[col("delta")].parse().unwrap(),
                row[col("groups")].parse().unwrap(),
            );
        }
    }
    panic!("no {parameter} {measure} row");
}

#[test]
fn deltas_are_those_worked_out_by_hand_with_the_directions_given() {
    let dir = tempfile::tempdir().unwrap();
    let out = analyze(
        dir.path(),
        TABLE,
        &["--objectives", "qd:max,cost:min", "--factor", "lr:task"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Pareto: t1 +1 (dominates), t2 0 (incomparable), mean over the 2 groups +0.5.
    assert_eq!(delta(dir.path(), "lr", "pareto"), (0.5, 2));
    // qd: lr 0.1 higher in both tasks.
    assert_eq!(delta(dir.path(), "lr", "qd"), (1.0, 2));
    // cost, minimised: lower in t1 (+1), higher in t2 (−1).
    assert_eq!(delta(dir.path(), "lr", "cost"), (0.0, 2));
    let md = std::fs::read_to_string(dir.path().join("out/effects.md")).unwrap();
    assert!(
        md.contains("Pareto delta d_ab over (qd, cost (minimised))"),
        "{md}"
    );
    assert!(md.contains("### lr — grouped by task"), "{md}");

    // Pooled (no grouping): one group, 6 runs against 6, counted pair by pair below:
    // every run of lr 0.1 beats the three t1 runs of lr 0.01 (more qd, no more cost) and
    // is incomparable with the three t2 runs (more qd, more cost): 18 wins of 36.
    let out = analyze(
        dir.path(),
        TABLE,
        &["--objectives", "qd:max,cost:min", "--factor", "lr"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, b): (Vec<[f64; 2]>, Vec<[f64; 2]>) = (
        vec![[5., 5.], [6., 6.], [7., 7.], [5., 8.], [6., 9.], [7., 10.]],
        vec![
            [1., 10.],
            [2., 11.],
            [3., 12.],
            [1., 1.],
            [2., 2.],
            [3., 3.],
        ],
    );
    let mut wins = 0i32;
    for x in &a {
        for y in &b {
            // a better: qd ≥ and cost ≤, one strictly (qd differs in every pair).
            if x[0] >= y[0] && x[1] <= y[1] {
                wins += 1;
            } else if x[0] <= y[0] && x[1] >= y[1] {
                wins -= 1;
            }
        }
    }
    assert_eq!(wins, 18);
    assert_eq!(
        delta(dir.path(), "lr", "pareto"),
        (f64::from(wins) / 36.0, 1)
    );
}

#[test]
fn crlf_line_ends_quoted_fields_and_a_study_file_give_the_same_tables() {
    let dir = tempfile::tempdir().unwrap();
    let flags = ["--objectives", "qd:max,cost:min", "--factor", "lr:task"];
    assert!(analyze(dir.path(), TABLE, &flags).status.success());
    let plain = std::fs::read(dir.path().join("out/effects.csv")).unwrap();
    let crlf = TABLE.replace('\n', "\r\n");
    assert!(analyze(dir.path(), &crlf, &flags).status.success());
    assert_eq!(
        std::fs::read(dir.path().join("out/effects.csv")).unwrap(),
        plain,
        "CRLF"
    );
    let quoted: String = TABLE
        .lines()
        .map(|l| {
            let fields: Vec<String> = l.split(',').map(|f| format!("\"{f}\"")).collect();
            fields.join(",") + "\n"
        })
        .collect();
    assert!(analyze(dir.path(), &quoted, &flags).status.success());
    assert_eq!(
        std::fs::read(dir.path().join("out/effects.csv")).unwrap(),
        plain,
        "quoted"
    );

    let study = dir.path().join("study.toml");
    std::fs::write(
        &study,
        "table = \"runs.csv\"\nobjectives = [\"qd:max\", \"cost:min\"]\nfactors = [\"lr:task\"]\n",
    )
    .unwrap();
    let out2 = dir.path().join("out2");
    let out = gaitmap(&[
        "analyze",
        "--study",
        study.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
        "--resamples",
        "199",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read(out2.join("effects.csv")).unwrap(),
        plain,
        "study file"
    );
}

#[test]
fn bad_tables_are_one_line_errors_that_write_nothing() {
    let ok = ["--objectives", "qd:max,cost:min", "--factor", "lr:task"];
    let cases: Vec<(&str, String, Vec<&str>, Vec<&str>)> = vec![
        (
            "misspelled column",
            TABLE.into(),
            vec!["--objectives", "qd:max,cots:min", "--factor", "lr"],
            vec!["no column `cots`", "did you mean `cost`"],
        ),
        (
            "missing factor column",
            TABLE.into(),
            vec!["--objectives", "qd:max,cost:min", "--factor", "alpha"],
            vec!["no column `alpha`", "its columns: run, task, lr, qd, cost"],
        ),
        (
            "non-numeric objective",
            TABLE.replace("4,t1,0.1,5,5", "4,t1,0.1,five,5"),
            ok.to_vec(),
            vec!["line 5", "`qd`", "`five`", "not a finite number"],
        ),
        (
            "NaN objective",
            TABLE.replace("4,t1,0.1,5,5", "4,t1,0.1,NaN,5"),
            ok.to_vec(),
            vec!["line 5", "`NaN`"],
        ),
        (
            "objective without direction",
            TABLE.into(),
            vec!["--objectives", "qd,cost:min", "--factor", "lr"],
            vec!["objective `qd`", "qd:max", "qd:min"],
        ),
        (
            "one objective",
            TABLE.into(),
            vec!["--objectives", "qd:max", "--factor", "lr"],
            vec!["at least two"],
        ),
        (
            "factor with one value",
            TABLE.replace(",0.1,", ",0.01,"),
            ok.to_vec(),
            vec!["factor `lr` has one value (`0.01`)"],
        ),
        ("empty file", String::new(), ok.to_vec(), vec!["empty"]),
        (
            "header only",
            "run,task,lr,qd,cost\n".into(),
            ok.to_vec(),
            vec!["a header but no runs"],
        ),
        (
            "short row",
            TABLE.replace("4,t1,0.1,5,5", "4,t1,0.1,5"),
            ok.to_vec(),
            vec!["runs.csv", "fields"],
        ),
        (
            "empty factor value",
            TABLE.replace("4,t1,0.1,5,5", "4,t1,,5,5"),
            ok.to_vec(),
            vec!["line 5", "column `lr` is empty"],
        ),
        (
            "factor grouped by itself",
            TABLE.into(),
            vec!["--objectives", "qd:max,cost:min", "--factor", "lr:lr"],
            vec!["grouped by itself"],
        ),
        (
            "objective as factor",
            TABLE.into(),
            vec!["--objectives", "qd:max,cost:min", "--factor", "qd"],
            vec!["both an objective and a factor"],
        ),
    ];
    for (what, table, flags, want) in cases {
        let dir = tempfile::tempdir().unwrap();
        let out = analyze(dir.path(), &table, &flags);
        fails_with_one_line(&out, &want, what);
        assert!(
            !dir.path().join("out").exists(),
            "{what}: wrote {:?}",
            dir.path().join("out")
        );
    }
}

/// TABLE's runs after 100 evaluations: in both tasks every run of lr 0.01 dominates every
/// run of lr 0.1 (qd 10 against 0, cost 1 against 20); after 200, their final scores.
fn traces_of_table() -> String {
    let mut s = String::from("run,evaluation,qd,cost\n");
    for line in TABLE.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let (qd, cost) = if f[2] == "0.1" { (0, 20) } else { (10, 1) };
        s.push_str(&format!("{},100,{qd},{cost}\n", f[0]));
        s.push_str(&format!("{},200,{},{}\n", f[0], f[3], f[4]));
    }
    s
}

/// effects-at.csv's Pareto delta of lr at each mark, in the file's order.
fn pareto_at(dir: &Path) -> Vec<(String, f64)> {
    let mut r = csv::Reader::from_path(dir.join("out/effects-at.csv")).unwrap();
    let headers = r.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    r.records()
        .map(Result::unwrap)
        .filter(|row| &row[col("parameter")] == "lr" && &row[col("measure")] == "pareto")
        .map(|row| {
            (
                row[col("at")].to_string(),
                row[col("delta")].parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn traces_give_the_tables_after_each_mark_and_the_report_draws_them() {
    let dir = tempfile::tempdir().unwrap();
    let traces = dir.path().join("traces.csv");
    std::fs::write(&traces, traces_of_table()).unwrap();
    let out = analyze(
        dir.path(),
        TABLE,
        &[
            "--objectives",
            "qd:max,cost:min",
            "--factor",
            "lr:task",
            "--traces",
            traces.to_str().unwrap(),
            "--at",
            "100,150,final",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // After 100 (and 150: the row at 100 is in force) lr 0.1 is dominated in both tasks;
    // at the end, +0.5 as in the final table.
    let want = [("100", -1.0), ("150", -1.0), ("final", 0.5)];
    let got = pareto_at(dir.path());
    assert_eq!(got.len(), 3, "{got:?}");
    for ((at, d), (want_at, want_d)) in got.iter().zip(want) {
        assert_eq!((at.as_str(), *d), (want_at, want_d));
    }
    assert_eq!(delta(dir.path(), "lr", "pareto"), (0.5, 2));
    let page = std::fs::read_to_string(dir.path().join("out/report/index.html")).unwrap();
    assert!(
        page.contains("Effects over the budget"),
        "no budget section"
    );
    // Cost is minimised, so no trace figure (its shading assumes maxima); the budget
    // figure of lr is there.
    assert!(page.contains("budget-lr.svg"));
    assert!(!dir.path().join("out/report/traces-lr.svg").exists());
}

#[test]
fn bad_traces_are_one_line_errors_that_write_nothing() {
    let good = traces_of_table();
    let cases: Vec<(&str, String, &str, Vec<&str>)> = vec![
        (
            "a mark before a run's first row",
            good.clone(),
            "50,final",
            vec!["--at 50", "run `1`", "its first is at 100"],
        ),
        (
            "a run of the table without rows",
            good.lines()
                .filter(|l| !l.starts_with("12,"))
                .collect::<Vec<_>>()
                .join("\n"),
            "final",
            vec!["traces.csv", "run `12` of the table has no rows"],
        ),
        (
            "a run not in the table",
            format!("{good}13,100,1,1\n"),
            "final",
            vec!["line 26", "run `13` is not in the table"],
        ),
        (
            "a fractional evaluation",
            good.replacen(",100,", ",100.5,", 1),
            "final",
            vec!["line 2", "`100.5`", "whole number"],
        ),
        (
            "no evaluation column",
            good.replacen("evaluation", "evals", 1),
            "final",
            vec!["no column `evaluation`"],
        ),
        (
            "the same evaluation twice",
            format!("{good}1,100,3,3\n"),
            "final",
            vec!["run `1` has two rows at evaluation 100"],
        ),
    ];
    for (what, traces, at, want) in cases {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("traces.csv");
        std::fs::write(&path, traces).unwrap();
        let out = analyze(
            dir.path(),
            TABLE,
            &[
                "--objectives",
                "qd:max,cost:min",
                "--factor",
                "lr:task",
                "--traces",
                path.to_str().unwrap(),
                "--at",
                at,
            ],
        );
        fails_with_one_line(&out, &want, what);
        assert!(!dir.path().join("out").exists(), "{what}: wrote out/");
    }
    let dir = tempfile::tempdir().unwrap();
    let out = analyze(
        dir.path(),
        TABLE,
        &[
            "--objectives",
            "qd:max,cost:min",
            "--factor",
            "lr",
            "--at",
            "final",
        ],
    );
    fails_with_one_line(
        &out,
        &["--at on a table needs", "--traces"],
        "--at without traces",
    );
    assert!(
        !dir.path().join("out").exists(),
        "--at without traces wrote out/"
    );
}
