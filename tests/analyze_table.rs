//! `gaitmap analyze --table`: the paper's analysis of any tool's table of runs. The deltas
//! are checked against values worked out by hand; the bad tables against one-line errors.

mod common;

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
