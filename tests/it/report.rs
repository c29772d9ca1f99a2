//! `gaitmap report` on synthetic sweep folders generated here (summary.csv, run folders
//! with progress.csv / archive.csv / meta.json, effects.csv from `stats::analyze_dir`):
//! the page and every figure it references exist, the page is offline, and bad input is a
//! one-line error with a non-zero exit.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::Path;

use gaitmap::report::{self, AnalysisSource, figures::FigureKind};
use gaitmap::stats::{self, AnalyzeOptions};

use crate::common;
use common::gaitmap;

const SUMMARY_HEADER: &str = "robot,resolution,mutation,sigma,run,seed,evaluations,stop_reason,\
                              precision,coverage,reliability,qd_score,max_fitness,\
                              unstable_evaluations,wall_s";
const PROGRESS_HEADER: &str = "evaluation,coverage,precision,reliability,qd_score,fitness,\
                               turn_rate,forward_speed,cell,inserted,tilted,unstable";

/// The grid of a synthetic sweep.
struct Grid {
    robots: Vec<&'static str>,
    resolutions: Vec<u32>,
    sigmas: Vec<&'static str>,
    mutations: Vec<&'static str>,
    runs: u32,
    budget: u64,
    /// Write run folders (else summary.csv only).
    folders: bool,
}

impl Grid {
    fn small() -> Grid {
        Grid {
            robots: vec!["robot2", "robot3"],
            resolutions: vec![5, 7],
            sigmas: vec!["0.05", "0.4"],
            mutations: vec!["all-hard", "some-soft"],
            runs: 3,
            budget: 400,
            folders: true,
        }
    }
}

/// A tiny deterministic generator (SplitMix64) so the fixture needs no RNG crate.
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    }
}

/// Writes a sweep folder whose runs behave like the paper's: a larger σ gives more
/// coverage and less precision, a coarser map is better, robot2 is more precise and
/// covers less, the operators hardly matter. Coverage and precision approach their final
/// values exponentially over the evaluations.
fn write_sweep(dir: &Path, grid: &Grid) {
    let mut noise = Noise(7);
    let mut summary = format!("{SUMMARY_HEADER}\n");
    let mut seed = 0u64;
    for robot in &grid.robots {
        for &r in &grid.resolutions {
            for sigma in &grid.sigmas {
                for mutation in &grid.mutations {
                    for run in 0..grid.runs {
                        seed += 1;
                        let s: f64 = sigma.parse().unwrap();
                        let robot2 = *robot == "robot2";
                        let c_final = ((0.25 + 0.5 * (s / 0.8).sqrt())
                            * if robot2 { 0.5 } else { 1.0 }
                            - 0.02 * f64::from(r - 5)
                            + 0.1 * noise.next())
                        .clamp(0.05, 1.0);
                        let p_final = (if robot2 { 6.0 } else { 3.0 }) * (1.0 - 0.4 * s)
                            - 0.1 * f64::from(r - 5)
                            + 0.6 * noise.next();
                        let cells = f64::from(r * r);
                        let filled = (c_final * cells).round().max(1.0);
                        let c_final = filled / cells;
                        let (reliability, qd) = (p_final * c_final, p_final * filled);
                        let _ = writeln!(
                            summary,
                            "{robot},{r},{mutation},{sigma},{run},{seed},{},budget,{p_final},\
                             {c_final},{reliability},{qd},{},0,1.25",
                            grid.budget,
                            p_final * 1.5
                        );
                        if grid.folders {
                            let name = format!("{robot}-r{r}-{mutation}-s{sigma}-{run:02}");
                            let folder = dir.join("runs").join(name);
                            std::fs::create_dir_all(&folder).unwrap();
                            write_run(&folder, grid.budget, r, (c_final, p_final), &mut noise);
                            // meta.json as gaitmap writes it (logs::Meta), with the
                            // settings' defaults but for the budget.
                            // The run of this build's engine, as a sweep of it writes.
                            let engine = gaitmap::sim::engine::tag();
                            let meta = serde_json::json!({
                                "run": {"robot": robot, "resolution": r, "sigma": s,
                                        "mutation": mutation, "run": run, "seed": seed,
                                        "engine": engine},
                                "settings": {"map_elites": {
                                    "turn_rate_extent": [-3.0, 3.0],
                                    "forward_speed_extent": [-0.75, 0.75],
                                    "initial_population": 100,
                                    "evaluations": grid.budget}},
                                "gaitmap_version": "0.1.0",
                                "git_commit": "0123abc",
                                "mujoco_version": "3.3.0",
                                "host": "node1",
                                "started": "2026-01-01T00:00:00Z",
                                "ended": "2026-01-01T00:00:02Z",
                                "process_peak_rss_kib": 51200,
                            });
                            std::fs::write(folder.join("meta.json"), meta.to_string()).unwrap();
                            std::fs::write(folder.join("done.json"), "{}").unwrap();
                        }
                    }
                }
            }
        }
    }
    std::fs::write(dir.join("summary.csv"), summary).unwrap();
    std::fs::write(
        dir.join("sweep.toml"),
        "[sweep]\nrobots = [\"robot2\", \"robot3\"]\nruns = 3\n",
    )
    .unwrap();
}

fn write_run(folder: &Path, budget: u64, r: u32, (c, p): (f64, f64), noise: &mut Noise) {
    let mut progress = format!("{PROGRESS_HEADER}\n");
    let tau = budget as f64 / 8.0;
    for e in 1..=budget {
        let t = e as f64;
        // The last row is the run's final map, as summary.csv states it (analyze --at
        // refuses a progress file that ends elsewhere).
        let approach = |scale: f64| {
            if e == budget {
                1.0
            } else {
                1.0 - (-t / scale).exp()
            }
        };
        let coverage = c * approach(tau);
        let precision = p * approach(tau * 0.5);
        let _ = writeln!(
            progress,
            "{e},{coverage},{precision},{},{},1.5,0.1,0.2,3,1,0,0",
            coverage * precision,
            coverage * precision * f64::from(r * r)
        );
    }
    std::fs::write(folder.join("progress.csv"), progress).unwrap();
    let mut archive =
        String::from("cell,turn_index,forward_index,turn_rate,forward_speed,fitness,g0,g1\n");
    let cells = r * r;
    let filled = (c * f64::from(cells)).round() as u32;
    // A stride prime to the number of cells, so that no cell is filled twice (7 was not,
    // for 7 × 7: the archive held each of 7 cells several times).
    let gcd = |mut a: u32, mut b: u32| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let stride = (7..).find(|s| gcd(*s, cells) == 1).unwrap();
    for k in 0..filled.max(1) {
        let cell = (k * stride) % cells;
        let (t, f) = (cell / r, cell % r);
        let _ = writeln!(
            archive,
            "{cell},{t},{f},{},{},{},0.1,0.2",
            -3.0 + 6.0 * (f64::from(t) + 0.5) / f64::from(r),
            -0.75 + 1.5 * (f64::from(f) + 0.5) / f64::from(r),
            p * (0.5 + noise.next())
        );
    }
    std::fs::write(folder.join("archive.csv"), archive).unwrap();
}

fn quick() -> AnalyzeOptions {
    AnalyzeOptions {
        resamples: 199,
        ..AnalyzeOptions::default()
    }
}

/// Values of `attribute="…"` in `html`.
fn attribute_values(html: &str, attribute: &str) -> Vec<String> {
    let needle = format!("{attribute}=\"");
    html.match_indices(&needle)
        .map(|(i, _)| {
            let rest = &html[i + needle.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
        .collect()
}

fn assert_page_is_complete(out: &Path) -> String {
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "offline page"
    );
    assert!(!html.contains("<script src"), "no script files");
    let referenced: BTreeSet<String> = attribute_values(&html, "src")
        .into_iter()
        .chain(
            attribute_values(&html, "href")
                .into_iter()
                .filter(|h| !h.starts_with('#')),
        )
        .collect();
    assert!(!referenced.is_empty());
    for file in &referenced {
        let path = out.join(file);
        let len = std::fs::metadata(&path)
            .unwrap_or_else(|_| panic!("{file} is referenced but missing"))
            .len();
        assert!(len > 0, "{file} is empty");
    }
    // Every figure has its SVG twin, and the files are what they say.
    for png in attribute_values(&html, "src") {
        if png.starts_with("media/") {
            let bytes = std::fs::read(out.join(&png)).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png}");
            continue;
        }
        let stem = png.strip_suffix(".png").expect("images are PNG");
        assert!(
            referenced.contains(&format!("{stem}.svg")),
            "{stem}.svg linked"
        );
        let bytes = std::fs::read(out.join(&png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png}");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg"
        );
    }
    html
}

#[test]
fn write_report_on_a_synthetic_sweep_references_only_existing_figures() {
    let dir = tempfile::tempdir().unwrap();
    write_sweep(dir.path(), &Grid::small());
    stats::analyze_dir(dir.path(), &quick()).unwrap();

    let summary = report::write_report(dir.path()).unwrap();
    assert_eq!(summary.runs, 48);
    assert_eq!(summary.run_folders, 48);
    assert_eq!(summary.unreadable_folders, 0);
    assert_eq!(
        summary.analysis,
        AnalysisSource::File(dir.path().join("effects.csv"))
    );
    let out = dir.path().join("report");
    assert_eq!(summary.index, out.join("index.html"));
    let count = |kind| summary.figures.iter().filter(|f| f.kind == kind).count();
    assert_eq!(count(FigureKind::BoxPlots), 2, "one per robot");
    assert_eq!(
        count(FigureKind::CoveragePrecision),
        3,
        "resolution, σ, operator"
    );
    assert_eq!(count(FigureKind::EffectSizes), 4, "one per measure");
    assert_eq!(count(FigureKind::Archive), 2, "one per robot");
    for f in &summary.figures {
        for file in [f.svg(), f.png()] {
            assert!(
                std::fs::metadata(out.join(&file)).unwrap().len() > 0,
                "{file}"
            );
        }
    }

    let html = assert_page_is_complete(&out);
    // A picture of each robot; the synthetic archives hold no genomes, so no videos, and
    // the page says why.
    assert_eq!(summary.media.unavailable, None, "OpenGL for rendering");
    let stills: Vec<&str> = summary
        .media
        .stills
        .iter()
        .map(|s| s.robot.as_str())
        .collect();
    assert_eq!(stills, ["robot2", "robot3"]);
    assert!(html.contains("id=\"robots\"") && html.contains("media/robot-robot2.png"));
    assert!(summary.media.maps.iter().all(|m| m.videos.is_empty()));
    assert!(
        html.contains("Left out of robot2's videos"),
        "says what was left out"
    );
    // σ = 0.4 beats 0.05 on coverage in every group: significant, bold, ordered.
    assert!(html.contains("<b>"), "significant deltas in bold");
    assert!(
        html.contains("Order: 0.4 ≻ 0.05"),
        "the order beneath the table"
    );
    assert!(html.contains("Map resolutions"));
    // Against the paper: its Table III cell 0.4 vs 0.05 (bold), a summary line, and the
    // shortfall of this small sweep named.
    assert!(html.contains("id=\"paper\""));
    assert!(html.contains("<b>+0.337 ± 0.0"), "the paper's cell, bold");
    assert!(html.contains("cells agree in sign and significance"));
    assert!(html.contains("Smaller than the paper's"));
    assert!(html.contains("robot3's final medians"));
    // Counts, configuration and versions.
    assert!(html.contains("48 finished runs"));
    assert!(html.contains("3.3.0"), "MuJoCo version of the runs");
    assert!(html.contains("sweep.toml"));
    assert!(html.contains(&gaitmap::sim::version_string()));
    // Marks scaled to the budget of 400: 350/20000 · 400 = 7, 25, 100.
    assert!(html.contains("evaluations 7, 25 and 100"), "scaled marks");
    // No temporary files left behind.
    for entry in std::fs::read_dir(&out).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left over: {name}");
    }
}

#[test]
fn a_summary_alone_gives_a_page_without_traces_or_maps() {
    let dir = tempfile::tempdir().unwrap();
    let grid = Grid {
        folders: false,
        ..Grid::small()
    };
    write_sweep(dir.path(), &grid);
    let summary = report::write_report(dir.path()).unwrap();
    assert_eq!(summary.run_folders, 0);
    assert!(matches!(summary.analysis, AnalysisSource::Computed { .. }));
    let kinds: BTreeSet<FigureKind> = summary.figures.iter().map(|f| f.kind).collect();
    assert!(!kinds.contains(&FigureKind::Archive));
    assert!(kinds.contains(&FigureKind::CoveragePrecision));
    let html = assert_page_is_complete(&dir.path().join("report"));
    assert!(html.contains("effects.csv is missing"));
    // Nothing is written beside the summary.
    assert!(!dir.path().join("effects.csv").exists());
}

#[test]
fn an_unreadable_run_folder_is_listed_not_fatal() {
    let dir = tempfile::tempdir().unwrap();
    write_sweep(dir.path(), &Grid::small());
    let broken = dir.path().join("runs").join("broken");
    std::fs::create_dir_all(&broken).unwrap();
    std::fs::write(broken.join("progress.csv"), "evaluation,coverage\n1,0.1\n").unwrap();
    let summary = report::write_report(dir.path()).unwrap();
    assert_eq!(summary.unreadable_folders, 1);
    let html = std::fs::read_to_string(summary.index).unwrap();
    assert!(html.contains("could not be read"));
}

#[test]
fn the_command_writes_the_page_and_says_where() {
    let dir = tempfile::tempdir().unwrap();
    write_sweep(dir.path(), &Grid::small());
    stats::analyze_dir(dir.path(), &quick()).unwrap();
    let out = gaitmap(&["report", dir.path().to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("index.html"), "{stderr}");
    assert!(dir.path().join("report/index.html").is_file());
}

#[test]
fn bad_input_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-sweep");
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let bad = dir.path().join("bad");
    std::fs::create_dir(&bad).unwrap();
    std::fs::write(bad.join("summary.csv"), "robot,resolution\nrobot2,5\n").unwrap();
    for (folder, expected) in [
        (&missing, "does not exist"),
        (&empty, "summary.csv is missing"),
        (&bad, "has no column"),
    ] {
        let out = gaitmap(&["report", folder.to_str().unwrap()]);
        assert!(!out.status.success(), "{folder:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.starts_with("gaitmap: error: "), "{stderr}");
        assert!(stderr.contains(expected), "{stderr}");
        assert!(!folder.join("report").exists());
    }
}

/// Writes a paper-shaped synthetic sweep and its report to `$GAITMAP_REPORT_FIXTURE` for
/// looking at the figures: `GAITMAP_REPORT_FIXTURE=/tmp/fixture cargo test --test it report::
/// -- --ignored`.
#[test]
#[ignore]
fn write_a_paper_shaped_fixture_for_viewing() {
    let Ok(dir) = std::env::var("GAITMAP_REPORT_FIXTURE") else {
        return;
    };
    let dir = Path::new(&dir);
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).unwrap();
    write_sweep(
        dir,
        &Grid {
            robots: vec!["robot2", "robot3", "robot4", "robot5"],
            resolutions: vec![5, 7, 9],
            sigmas: vec!["0.05", "0.1", "0.2", "0.4", "0.8"],
            mutations: vec!["all-hard", "all-soft", "some-hard", "some-soft"],
            runs: 2,
            budget: 2000,
            folders: true,
        },
    );
    stats::analyze_dir(
        dir,
        &AnalyzeOptions {
            resamples: 999,
            ..quick()
        },
    )
    .unwrap();
    let summary = report::write_report(dir).unwrap();
    eprintln!("wrote {}", summary.index.display());
}

#[test]
fn a_budget_analysis_adds_one_figure_per_parameter_and_its_verdicts() {
    let tmp = tempfile::tempdir().unwrap();
    write_sweep(tmp.path(), &Grid::small());
    let dir = tmp.path().to_str().unwrap();
    let o = gaitmap(&["analyze", dir, "--at", "7,100,final", "--resamples", "199"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary =
        report::write_report_with(tmp.path(), &report::ReportOptions::with_media(false)).unwrap();
    let budget: Vec<&str> = summary
        .figures
        .iter()
        .filter(|f| f.kind == FigureKind::Budget)
        .map(|f| f.stem.as_str())
        .collect();
    // Resolution, σ, selection, bounds and the operators all have two values or more.
    assert_eq!(
        budget,
        [
            "budget-resolution",
            "budget-sigma",
            "budget-selection",
            "budget-bounds",
            "budget-mutation"
        ]
    );
    let html = assert_page_is_complete(&tmp.path().join("report"));
    assert!(html.contains("id=\"budget\""));
    assert!(html.contains("budget-sigma.png"));
    assert!(
        html.contains("after 7, 100, final evaluations"),
        "the marks, in order"
    );
}

#[test]
fn normalised_measures_are_extra_tables_named_as_mouret_and_clunes() {
    let tmp = tempfile::tempdir().unwrap();
    write_sweep(tmp.path(), &Grid::small());
    let dir = tmp.path().to_str().unwrap();
    let o = gaitmap(&["analyze", dir, "--normalised", "--resamples", "199"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let effects = std::fs::read_to_string(tmp.path().join("effects.csv")).unwrap();
    for m in [
        "normalised_precision",
        "global_reliability",
        "pareto",
        "precision",
    ] {
        assert!(effects.contains(&format!(",{m},")), "{m} rows");
    }
    report::write_report_with(tmp.path(), &report::ReportOptions::with_media(false)).unwrap();
    let html = std::fs::read_to_string(tmp.path().join("report/index.html")).unwrap();
    assert!(
        html.contains("on normalised_precision (Mouret &amp; Clune 2015, not the paper's measure)")
    );
    assert!(html.contains("on global_reliability (Mouret &amp; Clune 2015"));
}
