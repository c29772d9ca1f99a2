//! The report page, `index.html`: one self-contained document (inline CSS, one small
//! inline script, images and videos by relative path) with the robots' pictures, the
//! figures, the effect-size tables in the layout of the paper's Table III (significant
//! deltas in bold, the partial order beneath), the run counts, the configuration and the
//! versions. The final maps are clickable: a filled cell with a video plays it beside the
//! map (without scripts the cell links to the video file). Only formatting; every number
//! comes from [`super::data`], the analysis or [`super::media`].
//!
//! The page is built with [`maud::html!`], which escapes every spliced value (text and
//! attributes alike), so no name, path, reason or note from a sweep reaches the page
//! unescaped. The only raw HTML is this file's own [`CSS`] and [`SCRIPT`], each passed
//! through [`PreEscaped`] where it is used.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use maud::{DOCTYPE, Markup, PreEscaped, html};

use super::AnalysisSource;
use super::data::SweepData;
use super::figures::{FigureFile, FigureKind, MapGeometry, robots, values_in_order};
use super::media::{CellVideo, MapVideos, Media};
use crate::compare::{BOX_MEASURES, BOX_ROBOT, CellComparison, PaperComparison};
use crate::stats::study::{Direction, Study};
use crate::stats::{Analysis, EffectTable, Measure, Parameter, Value};

/// What the page is made of.
pub(crate) struct Page<'a> {
    pub data: &'a SweepData,
    pub analysis: &'a Analysis,
    pub source: &'a AnalysisSource,
    pub figures: &'a [FigureFile],
    pub media: &'a Media,
    /// The sweep against the paper's Table III and robot3's box plots.
    pub paper: &'a PaperComparison,
    /// The rows of `effects-at.csv`, empty when there is none.
    pub budget: &'a [crate::stats::budget::BudgetEffectRow],
}

const CSS: &str = "
body { font-family: 'DejaVu Sans', Verdana, sans-serif; margin: 0 auto; max-width: 1260px;
       padding: 1em 2em 4em; color: #222; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { border-bottom: 2px solid #ddd; padding-bottom: 0.2em; margin-top: 2em; }
h3 { margin-bottom: 0.3em; }
nav a { margin-right: 1.2em; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #444; max-width: 60em; }
table { border-collapse: collapse; margin: 0.5em 0 0.3em; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: center; }
th { background: #f4f4f4; }
td.left, th.left { text-align: left; }
td .ci { display: block; font-size: 0.82em; color: #555; }
td.insufficient { color: #888; font-style: italic; }
.order { margin: 0.2em 0 1.2em; }
.tables { display: flex; flex-wrap: wrap; gap: 0 2.5em; }
.note { color: #555; font-size: 0.9em; }
pre { background: #f7f7f7; border: 1px solid #e4e4e4; padding: 0.8em; overflow-x: auto;
      font-size: 0.85em; }
.grid2 { display: grid; grid-template-columns: 1fr 1fr; gap: 0 1.5em; }
.robots { display: flex; flex-wrap: wrap; gap: 1em; }
.robots figure { margin: 0.5em 0; }
.map-player { display: flex; flex-wrap: wrap; gap: 1.5em; align-items: flex-start; margin: 1.5em 0; }
.map-player figure { margin: 0; flex: 1 1 480px; max-width: 820px; }
.map { position: relative; display: inline-block; max-width: 100%; }
.map img { display: block; }
.map a.cell { position: absolute; box-sizing: border-box; border: 2px solid transparent; }
.map a.cell:hover { border-color: #fff; }
.map a.cell.selected { border: 3px solid #e8341c; }
.player { flex: 0 1 480px; }
.player video { width: 100%; height: auto; background: #333; display: block; }
.player .elite { font-size: 0.9em; min-height: 3.5em; }
";

/// Plays a clicked cell's video in the player beside its map, with its numbers.
const SCRIPT: &str = "
document.querySelectorAll('.map-player').forEach(function (box) {
  var video = box.querySelector('video');
  var text = box.querySelector('.elite');
  box.querySelectorAll('a.cell').forEach(function (cell) {
    cell.addEventListener('click', function (event) {
      event.preventDefault();
      box.querySelectorAll('a.cell.selected').forEach(function (c) { c.classList.remove('selected'); });
      cell.classList.add('selected');
      video.src = cell.getAttribute('href');
      video.dataset.cell = cell.dataset.cell;
      text.textContent = cell.dataset.info;
      video.play().catch(function () {});
    });
  });
});
";

/// The whole page.
pub(crate) fn render_page(page: &Page) -> String {
    let data = page.data;
    let dir = data.dir.display().to_string();
    let coverage_note = if data.folders.is_empty() {
        html! {
            p.note {
                "No run folder with a progress.csv was found under runs/, so the plots show \
                 the final half-dominated areas only, without traces."
            }
        }
    } else {
        html! {}
    };
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { "gaitmap report: " (dir) }
                // Safe raw: CSS is this file's constant, no sweep value is in it.
                style { (PreEscaped(CSS)) }
            }
            body {
                h1 { "MAP-Elites sweep report" }
                p.note {
                    "Sweep folder " code { (dir) }
                    (format!(
                        ": {} runs in summary.csv, {} run folders read. Multi-objective analysis \
                         after “Multi-objective Analysis of MAP-Elites Performance”: precision P, \
                         coverage C, reliability G = P·C of the final maps.",
                        data.runs.len(),
                        data.folders.len()
                    ))
                }
                (nav())
                (robots_section(page.media))
                (figure_section(page.figures, FigureKind::BoxPlots, "boxplots",
                    "Box plots of the final measures", html! {}))
                (figure_section(page.figures, FigureKind::CoveragePrecision, "coverage-precision",
                    "Coverage and precision", coverage_note))
                (effects_section(page))
                (budget_section(page.budget, page.figures, "gaitmap analyze DIR --at …",
                    "A run that ended before a mark counts with its final map."))
                (paper_section(page.paper))
                (maps_section(page))
                (runs_section(data))
                (configuration_section(data))
                // Safe raw: SCRIPT is this file's constant, no sweep value is in it.
                script { (PreEscaped(SCRIPT)) }
            }
        }
    }
    .into_string()
}

/// What the page of a table of runs (`gaitmap analyze --table`) is made of.
pub(crate) struct TablePage<'a> {
    pub table: &'a Path,
    pub study: &'a Study,
    pub analysis: &'a Analysis,
    /// The rows of `effects-at.csv` when `--at` made them, else empty.
    pub budget: &'a [crate::stats::budget::BudgetEffectRow],
    pub figures: &'a [FigureFile],
}

/// The page of a table of runs: what was compared, the box plots, the effect sizes with
/// their figures and orders, and the run counts.
pub(crate) fn render_table_page(page: &TablePage) -> String {
    let (study, a) = (page.study, page.analysis);
    let table = page.table.display().to_string();
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { "gaitmap analysis: " (table) }
                // Safe raw: CSS is this file's constant, no table value is in it.
                style { (PreEscaped(CSS)) }
            }
            body {
                h1 { "Effect sizes of a table of runs" }
                p.note {
                    "Table " code { (table) } (format!(": {} runs. ", study.runs.len()))
                    "Multi-objective analysis after “Multi-objective Analysis of MAP-Elites \
                     Performance”: the Pareto delta over the objectives and Cliff's delta on \
                     each, stratified by the groupings below."
                }
                (study_list(study))
                (figure_section(page.figures, FigureKind::BoxPlots, "boxplots",
                    "Box plots of the objectives", html! {}))
                @if page.figures.iter().any(|f| f.kind == FigureKind::CoveragePrecision) {
                    (figure_section(page.figures, FigureKind::CoveragePrecision, "traces",
                        "Traces of the first two objectives", html! {}))
                }
                (effects_note(a, html! { "From this analysis." }))
                @for measure in a.measures() { (measure_tables(a, page.figures, measure)) }
                (budget_section(page.budget, page.figures, "gaitmap analyze --table … --traces … --at …",
                    "A run counts with its last trace row at or before each mark."))
                (value_counts(study))
                p.note { (format!("gaitmap {}.", env!("CARGO_PKG_VERSION"))) }
            }
        }
    }
    .into_string()
}

/// The objectives with their directions and the factors with their groupings.
fn study_list(study: &Study) -> Markup {
    html! {
        ul {
            li {
                "Objectives: "
                @for (i, o) in study.objectives.iter().enumerate() {
                    @if i > 0 { ", " }
                    code { (o.measure.name()) }
                    @match o.direction {
                        Direction::Maximise => " (larger is better)",
                        Direction::Minimise => " (smaller is better)",
                    }
                }
            }
            @for f in &study.factors {
                li {
                    "Factor " code { (f.parameter.name()) } ", grouped by "
                    (crate::stats::grouping_text(&f.grouped_by))
                }
            }
        }
    }
}

/// Runs per value of each factor.
fn value_counts(study: &Study) -> Markup {
    html! {
        h2 #runs { "Runs" }
        table {
            tr { th.left { "factor" } th.left { "value" } th { "runs" } }
            @for f in &study.factors {
                @let column = study.column(f.parameter);
                @for v in crate::stats::in_order(study.runs.iter().map(|r| r.values[column].clone())) {
                    tr {
                        td.left { (f.parameter.name()) }
                        td.left { (v.text()) }
                        td { (study.runs.iter().filter(|r| r.values[column] == v).count()) }
                    }
                }
            }
        }
    }
}

fn nav() -> Markup {
    let links = [
        ("#robots", "Robots"),
        ("#boxplots", "Box plots"),
        ("#coverage-precision", "Coverage and precision"),
        ("#effects", "Effect sizes"),
        ("#paper", "Against the paper"),
        ("#archives", "Final maps"),
        ("#runs", "Runs"),
        ("#configuration", "Configuration and versions"),
    ];
    html! { nav { @for (href, text) in links { a href=(href) { (text) } } } }
}

fn figure_section(
    figures: &[FigureFile],
    kind: FigureKind,
    id: &str,
    title: &str,
    note: Markup,
) -> Markup {
    let figures: Vec<&FigureFile> = figures.iter().filter(|f| f.kind == kind).collect();
    let grid = kind == FigureKind::Archive && figures.len() > 1;
    let all = html! { @for f in &figures { (figure(f)) } };
    html! {
        h2 id=(id) { (title) }
        (note)
        @if grid { div.grid2 { (all) } } @else { (all) }
    }
}

fn robots_section(media: &Media) -> Markup {
    html! {
        h2 #robots { "Robots" }
        @if let Some(why) = &media.unavailable {
            p.note { "Pictures and videos are left out: " (why) }
        }
        @if media.stills.is_empty() {
            @if media.unavailable.is_none() {
                p.note { "No robot pictures in this report." }
            }
        } @else {
            p.note { "Each robot standing (all set points 0), drawn by MuJoCo's renderer." }
            div.robots {
                @for s in &media.stills {
                    figure {
                        img src=(s.file) width=(s.size.0) height=(s.size.1)
                            alt=(format!("{} standing", s.robot));
                        figcaption { (s.robot) }
                    }
                }
            }
        }
    }
}

fn maps_section(page: &Page) -> Markup {
    let media = page.media;
    let maps = page
        .figures
        .iter()
        .filter(|f| f.kind == FigureKind::Archive);
    html! {
        h2 #archives { "Final maps of the best runs" }
        @if page.data.folders.is_empty() {
            p.note { "No run folders found: no maps to show." }
        }
        @if media.maps.iter().any(|m| !m.videos.is_empty()) {
            p.note { (videos_note(media)) }
        }
        @for f in maps { (map_figure(f, media)) }
    }
}

/// How the videos were made and what a click shows.
fn videos_note(media: &Media) -> String {
    let limits = media.limits.unwrap_or_default();
    format!(
        "Click a filled cell to play its elite's gait: one evaluation (1 s pre-evaluation, then \
         4 sampled periods; blue dots mark the samples) replayed from the standing pose, so its \
         descriptors may differ from those the elite had in the run, where it started from \
         wherever the previous gait left the robot. The red disc and arrow mark the start \
         position and heading, the yellow line the torso's path; squares are 0.5 m. At most {} \
         videos per robot (the fittest) and {} MB in all; this report holds {} videos, {:.1} MB \
         ({} × {}, {} frames/s, drawn with {} in {:.0} s).",
        limits.videos_per_robot,
        limits.total_bytes / 1_000_000,
        media.maps.iter().map(|m| m.videos.len()).sum::<usize>(),
        media.total_bytes as f64 / 1e6,
        limits.video.width,
        limits.video.height,
        limits.frames_per_s,
        media.platform,
        media.wall_s
    )
}

/// A final map: clickable beside its player when it has videos, else a plain figure.
fn map_figure(f: &FigureFile, media: &Media) -> Markup {
    let videos = f.map.as_ref().and_then(|g| {
        media
            .maps
            .iter()
            .find(|m| m.robot == g.robot)
            .map(|m| (g, m))
    });
    match videos {
        Some((geometry, m)) if !m.videos.is_empty() => map_player(f, geometry, m),
        _ => html! {
            (figure(f))
            @if let Some((_, m)) = videos { (left_out(m)) }
        },
    }
}

fn map_player(f: &FigureFile, geometry: &MapGeometry, m: &MapVideos) -> Markup {
    let png = f.png();
    html! {
        div.map-player id=(format!("player-{}", f.stem)) {
            figure id=(f.stem) {
                div.map {
                    img src=(png) width=(f.size.0) height=(f.size.1) alt=(f.caption);
                    @for v in &m.videos { (cell_link(geometry, m, v)) }
                }
                figcaption {
                    (f.caption) " Cells with a white edge under the pointer have a video. "
                    a href=(f.svg()) { "SVG" } " · " a href=(png) { "PNG" }
                }
            }
            div.player {
                video controls muted loop playsinline preload="none" width="480" height="360" {}
                p.elite {
                    (format!(
                        "{} videos of {} filled cells of {}'s map (runs/{}): click a cell.",
                        m.videos.len(), m.filled, m.robot, m.run
                    ))
                }
                ul.note {
                    @for v in &m.videos {
                        li {
                            a href=(v.file) data-duration=(format!("{:.3}", v.duration_s)) {
                                "cell " (v.elite.cell)
                            }
                            (format!(": fitness {:.3} in the run", v.elite.fitness))
                        }
                    }
                }
                (left_out(m))
            }
        }
    }
}

/// A transparent link over one filled cell of the map, to its video.
fn cell_link(geometry: &MapGeometry, m: &MapVideos, v: &CellVideo) -> Markup {
    let [left, top, right, bottom] = geometry.grid;
    let r = geometry.resolution.max(1) as f64;
    let (cw, ch) = ((right - left) / r, (bottom - top) / r);
    let e = &v.elite;
    let x = left + e.turn_index as f64 * cw;
    // Forward speed grows upwards; pixel rows grow downwards.
    let y = bottom - (e.forward_index as f64 + 1.0) * ch;
    let info = format!(
        "{} cell {} (turn rate cell {}, forward speed cell {}). In the run: b_T = {:.3} rad/s, \
         b_F = {:.3} m/s, fitness {:.3}. This replay from standing: b_T = {:.3} rad/s, \
         b_F = {:.3} m/s, fitness {:.3}. Video {:.2} s, {} frames.",
        m.robot,
        e.cell,
        e.turn_index,
        e.forward_index,
        e.turn_rate,
        e.forward_speed,
        e.fitness,
        v.replay_turn_rate,
        v.replay_forward_speed,
        v.replay_fitness,
        v.duration_s,
        v.frames
    );
    let style = format!(
        "left:{:.3}%;top:{:.3}%;width:{:.3}%;height:{:.3}%",
        100.0 * x,
        100.0 * y,
        100.0 * cw,
        100.0 * ch
    );
    html! {
        a.cell href=(v.file) data-cell=(e.cell) data-info=(info) title=(info) style=(style) {}
    }
}

/// The filled cells without a video, and why.
fn left_out(m: &MapVideos) -> Markup {
    if m.left_out.is_empty() {
        return html! {};
    }
    let mut reasons: BTreeMap<&str, Vec<String>> = BTreeMap::new();
    for (cell, why) in &m.left_out {
        let cell = if *cell == usize::MAX {
            "all".to_string()
        } else {
            cell.to_string()
        };
        reasons.entry(why.as_str()).or_default().push(cell);
    }
    let parts: Vec<String> = reasons
        .iter()
        .map(|(why, cells)| format!("cells {} ({why})", cells.join(", ")))
        .collect();
    html! { p.note { "Left out of " (m.robot) "'s videos: " (parts.join("; ")) "." } }
}

fn signed(x: f64) -> String {
    let s = format!("{x:+.3}");
    let s = if s == "-0.000" {
        "+0.000".to_string()
    } else {
        s
    };
    s.replace('-', "−")
}

/// `delta` in bold when significant.
fn bold_if(significant: bool, delta: String) -> Markup {
    html! { @if significant { b { (delta) } } @else { (delta) } }
}

fn effects_section(page: &Page) -> Markup {
    let a = page.analysis;
    let source = html! {
        @match page.source {
            AnalysisSource::File(p) => { "From " code { (p.display().to_string()) } "." }
            AnalysisSource::Computed { reason } => { (reason) }
        }
    };
    html! {
        (effects_note(a, source))
        @for measure in a.measures() { (measure_tables(a, page.figures, measure)) }
    }
}

/// The heading of the effect sizes and how to read them; `source` says where they come
/// from.
fn effects_note(a: &Analysis, source: Markup) -> Markup {
    html! {
        h2 #effects { "Effect sizes" }
        p.note {
            (source)
            (format!(
                " Row a against column b; a delta > 0 means a tends to be better. Beneath each \
                 delta its {} % stratified percentile bootstrap interval (B = {}); ",
                (a.options.confidence * 1000.0).round() / 10.0,
                a.options.resamples
            ))
            b { "bold" }
            (format!(
                " when the interval excludes 0. The order beneath a table is the partial order \
                 the significant pairs imply. A comparison needs at least {} runs of each value \
                 in every group; with fewer (or with an interval that cannot vary) it is marked † ",
                a.options.min_runs_per_arm
            ))
            i { "insufficient data" }
            ", never significant, and its reason is given beneath the table."
        }
        @if a.tables.is_empty() {
            p.note { (crate::stats::table::no_tables_reason(a)) }
        }
    }
}

/// The tables of one measure, one per parameter, and its figure.
fn measure_tables(analysis: &Analysis, figures: &[FigureFile], measure: Measure) -> Markup {
    let tables: Vec<&EffectTable> = analysis
        .tables
        .iter()
        .filter(|t| t.measure == measure)
        .collect();
    if tables.is_empty() {
        return html! {};
    }
    let heading = match measure {
        Measure::Pareto => html! {
            "Pareto delta d" sub { "ab" } " over (" (analysis.pareto_names().join(", ")) ")"
        },
        m @ (Measure::NormalisedPrecision | Measure::GlobalReliability) => html! {
            "Cliff's delta δ" sub { "ab" } " on " (m.name())
            " (Mouret & Clune 2015, not the paper's measure)"
        },
        m => html! { "Cliff's delta δ" sub { "ab" } " on " (m.name()) },
    };
    let stem = format!("effects-{}", measure.name());
    let figure_file = figures
        .iter()
        .find(|f| f.kind == FigureKind::EffectSizes && f.stem == stem);
    html! {
        h3 { (heading) }
        div.tables { @for t in tables { (effect_table(t)) } }
        @if let Some(f) = figure_file { (figure(f)) }
    }
}

/// Effects over the budget: the figures of `effects-at.csv` and the verdicts that change.
fn budget_section(
    budget: &[crate::stats::budget::BudgetEffectRow],
    figures: &[FigureFile],
    command: &str,
    which_map: &str,
) -> Markup {
    if budget.is_empty() {
        return html! {};
    }
    let changes: Vec<_> = crate::stats::budget::verdict_changes_in(budget)
        .into_iter()
        .filter(|c| c.measure == Measure::Pareto)
        .collect();
    html! {
        h2 #budget { "Effects over the budget" }
        p.note {
            "The Pareto deltas of the tables above, computed from the maps the runs had after \
             each number of evaluations ("
            code { "effects-at.csv" }
            ", made by "
            code { (command) }
            "; every measure is in the file). " (which_map)
        }
        @if changes.is_empty() {
            p { "Every Pareto verdict holds from the first mark to the last." }
        } @else {
            p { "Where a Pareto verdict changes:" }
            ul { @for c in &changes { li { (c.sentence()) } } }
        }
        @for f in figures.iter().filter(|f| f.kind == FigureKind::Budget) { (figure(f)) }
    }
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// Our Table III beside the paper's, cell by cell, the orders, robot3's medians.
fn paper_section(c: &PaperComparison) -> Markup {
    html! {
        h2 #paper { "Against the paper" }
        (paper_intro(c))
        (paper_cells(c))
        (paper_orders(c))
        (paper_medians(c))
    }
}

fn paper_intro(c: &PaperComparison) -> Markup {
    let size = &c.size;
    let evaluations = size
        .evaluations
        .map_or_else(|| "unknown".to_string(), |e| e.to_string());
    html! {
        p.note {
            "The paper's Table III (Pareto deltas with the half-widths of their 99 % intervals, \
             bold when significant) beside this sweep's, and robot3's final medians read off the \
             paper's box plots (see "
            code { "reference/README.md" }
            (format!(
                "). This sweep: {} runs, {}–{} per combination, {evaluations} evaluations per run. ",
                size.runs, size.runs_per_combination[0], size.runs_per_combination[1]
            ))
            @if c.smaller.is_empty() {
                "It has the paper's full size."
            } @else {
                b { "Smaller than the paper's" } ": " (c.smaller.join("; "))
                "; only what both have is compared."
            }
        }
        @if let Some(note) = &c.sigma_reading {
            p.note { "σ: " (note) "." }
        }
        @for name in &c.not_builtin {
            p.note {
                (name) " here is another robot description called " (name) ", not gaitmap's \
                 built-in " (name) "; it is compared with the paper's " (name) " all the same."
            }
        }
    }
}

/// Table III, the paper's cell beside ours.
fn paper_cells(c: &PaperComparison) -> Markup {
    html! {
        p { b { (c.summary_line()) } "." }
        table {
            tr {
                th { "parameter" } th { "a" } th { "b" }
                th { "paper d" sub { "ab" } } th { "ours d" sub { "ab" } " [interval]" }
                th { "sign agrees" } th { "significance agrees" }
                th { "paper's value in our interval" }
            }
            @for cell in &c.cells { (paper_cell_row(cell)) }
        }
    }
}

fn paper_cell_row(cell: &CellComparison) -> Markup {
    let paper = format!(
        "{} ± {:.3}",
        signed(cell.paper_delta),
        cell.paper_half_width
    );
    html! {
        tr {
            td.left { (cell.parameter.title()) } td { (cell.a) } td { (cell.b) }
            td.paper { (bold_if(cell.paper_significant, paper)) }
            @match &cell.ours {
                Some(o) => {
                    td {
                        (bold_if(o.significant, signed(o.delta)))
                        @if let (false, Some(why)) = (o.significant, &o.insufficient_data) {
                            span title=(why) { "†" }
                        }
                        (format!(" [{}, {}]", signed(o.low), signed(o.high)))
                    }
                    td { (yes(o.sign_agrees)) }
                    td { (yes(o.significance_agrees)) }
                    td { (yes(o.paper_inside)) }
                }
                None => { td colspan="4" class="note" { "not in this sweep" } }
            }
        }
    }
}

fn paper_orders(c: &PaperComparison) -> Markup {
    html! {
        h3 { "Orders" }
        table {
            tr { th { "parameter" } th { "paper" } th { "ours" } }
            @for o in &c.orders {
                tr {
                    td.left { (o.parameter.title()) }
                    td { (o.paper) }
                    td {
                        @match &o.ours {
                            Some(x) if x.is_empty() => { "no significant difference" }
                            Some(x) => { (x) }
                            None => { "not in this sweep" }
                        }
                    }
                }
            }
        }
    }
}

/// robot3's medians read off the paper's box plots beside ours.
fn paper_medians(c: &PaperComparison) -> Markup {
    let mut keys: Vec<(Parameter, &str)> = Vec::new();
    for m in &c.medians {
        if !keys.contains(&(m.parameter, m.value.as_str())) {
            keys.push((m.parameter, m.value.as_str()));
        }
    }
    html! {
        h3 { (BOX_ROBOT) "'s final medians" }
        table {
            tr {
                th { "parameter" } th { "value" }
                @for m in BOX_MEASURES { th { (m.name()) " paper | ours (runs)" } }
            }
            @for (p, v) in keys {
                tr {
                    td.left { (p.title()) } td { (v) }
                    @for measure in BOX_MEASURES { td { (median_cell(c, p, v, measure)) } }
                }
            }
        }
        p {
            (c.boxes_line()) " (✓ inside, ✗ outside; the paper's quartiles are in "
            code { "reference/paper.toml" } ")."
        }
    }
}

/// `paper | ours (runs) ✓`, or `paper | –` without our runs.
fn median_cell(c: &PaperComparison, p: Parameter, v: &str, measure: Measure) -> String {
    c.medians
        .iter()
        .find(|m| m.parameter == p && m.value == v && m.measure == measure)
        .map(|m| match (m.ours, m.inside()) {
            (Some((o, n)), Some(inside)) => format!(
                "{:.3} | {o:.3} ({n}) {}",
                m.paper,
                if inside { "✓" } else { "✗" }
            ),
            _ => format!("{:.3} | –", m.paper),
        })
        .unwrap_or_default()
}

/// One figure: the PNG (drawn with the bundled font), linking to the SVG.
fn figure(f: &FigureFile) -> Markup {
    let (svg, png) = (f.svg(), f.png());
    html! {
        figure id=(f.stem) {
            a href=(svg) { img src=(png) width=(f.size.0) height=(f.size.1) alt=(f.caption); }
            figcaption { (f.caption) " " a href=(svg) { "SVG" } " · " a href=(png) { "PNG" } }
        }
    }
}

fn effect_table(t: &EffectTable) -> Markup {
    let columns = &t.values[..t.values.len().saturating_sub(1)];
    html! {
        div {
            h4 { (t.parameter.title()) " " span.note { "grouped by " (t.grouping()) } }
            table {
                tr { th { "a \\ b" } @for b in columns { th { (b) } } }
                @for (row, a) in t.values.iter().enumerate().skip(1) {
                    tr {
                        th { (a) }
                        @for (col, b) in columns.iter().enumerate() {
                            @if col >= row { td {} } @else { (effect_cell(t, a, b)) }
                        }
                    }
                }
            }
            @for (why, n) in t.insufficient_reasons() {
                p.note {
                    (format!(
                        "† insufficient data ({n} of {}), never significant: {why}",
                        t.comparisons.len()
                    ))
                }
            }
            p.order { "Order: " (t.order_line()) }
        }
    }
}

/// Row `a`, column `b`: the delta (bold when significant) over its interval.
fn effect_cell(t: &EffectTable, a: &str, b: &str) -> Markup {
    let Some(c) = t.cell(a, b) else {
        return html! { td { "–" } };
    };
    let why = c.insufficient_data.as_ref();
    html! {
        td class=[why.map(|_| "insufficient")] title=[why] {
            (bold_if(c.significant, signed(c.delta)))
            @if why.is_some() { " †" }
            span.ci { (format!("[{}, {}]", signed(c.interval.low), signed(c.interval.high))) }
        }
    }
}

fn runs_section(data: &SweepData) -> Markup {
    let combos: BTreeMap<(&str, &Value, &Value, String), usize> =
        data.runs.iter().fold(BTreeMap::new(), |mut m, r| {
            let key = (
                r.robot.as_str(),
                &r.resolution,
                &r.sigma,
                r.mutation.to_string(),
            );
            *m.entry(key).or_insert(0) += 1;
            m
        });
    let (lo, hi) = combos
        .values()
        .fold((usize::MAX, 0), |(lo, hi), &n| (lo.min(n), hi.max(n)));
    let each = if lo == hi {
        lo.to_string()
    } else {
        format!("{lo}–{hi}")
    };
    let reasons: Vec<String> = data
        .stop_reasons
        .iter()
        .map(|(r, n)| format!("{r} {n}"))
        .collect();
    html! {
        h2 #runs { "Runs" }
        p {
            (format!(
                "{} finished runs in summary.csv over {} combinations of robot, resolution, σ and \
                 mutation operator ({each} runs each); {} run folders read under runs/.",
                data.runs.len(), combos.len(), data.folders.len()
            ))
        }
        @if !reasons.is_empty() {
            p {
                "Stop reasons: " (reasons.join(", ")) "."
                @if let Some(u) = data.unstable_evaluations {
                    (format!(" Unstable evaluations (not inserted), all runs: {u}."))
                }
            }
        }
        (runs_table(data))
        (unreadable_list(data))
    }
}

/// Runs per robot and parameter value.
fn runs_table(data: &SweepData) -> Markup {
    let mut columns = Vec::new();
    for p in [Parameter::Resolution, Parameter::Sigma, Parameter::Mutation] {
        for v in values_in_order(&data.runs, p) {
            let label = match p {
                Parameter::Resolution => format!("r = {v}"),
                Parameter::Sigma => format!("σ = {v}"),
                _ => v.to_string(),
            };
            columns.push((p, v, label));
        }
    }
    html! {
        table {
            tr { th.left { "runs" } @for (_, _, label) in &columns { th { (label) } } th { "all" } }
            @for robot in robots(&data.runs) {
                @let mine: Vec<_> = data.runs.iter().filter(|r| r.robot == robot).collect();
                tr {
                    td.left { (robot) }
                    @for (p, v, _) in &columns {
                        td { (mine.iter().filter(|r| p.value(r) == *v).count()) }
                    }
                    td { (mine.len()) }
                }
            }
        }
    }
}

fn unreadable_list(data: &SweepData) -> Markup {
    if data.unreadable.is_empty() {
        return html! {};
    }
    html! {
        p { (data.unreadable.len()) " run folders could not be read and are left out:" }
        ul {
            @for (path, why) in &data.unreadable {
                li { code { (path.display().to_string()) } ": " (why.to_string()) }
            }
        }
    }
}

fn configuration_section(data: &SweepData) -> Markup {
    html! {
        h2 #configuration { "Configuration and versions" }
        table {
            @for (k, v) in version_rows(data) {
                tr { th.left { (k) } td.left { (v) } }
            }
        }
        @match &data.sweep_config {
            Some((name, text)) => {
                h3 { "Sweep configuration " code { (name) } }
                pre { (text) }
            }
            None => { p.note { "No sweep configuration file in the sweep folder." } }
        }
        // The settings every run depends on, from the first run's meta.json.
        @if let Some(folder) = data.folders.first() {
            h3 {
                "Run settings "
                span.note {
                    "from " code { (folder.path.join(crate::logs::META_FILE).display().to_string()) }
                }
            }
            pre { (serde_json::to_string_pretty(&folder.meta.settings).unwrap_or_default()) }
        }
    }
}

/// The versions the runs and the report were made with, and the budget.
fn version_rows(data: &SweepData) -> [(&'static str, String); 5] {
    let listed = |field: fn(&crate::logs::Meta) -> &str| -> String {
        let v: BTreeSet<&str> = data.folders.iter().map(|f| field(&f.meta)).collect();
        if v.is_empty() {
            "not recorded (no meta.json)".to_string()
        } else {
            v.into_iter().collect::<Vec<_>>().join(", ")
        }
    };
    let marks: Vec<String> = data.grid.marks.iter().map(|(e, _)| e.to_string()).collect();
    [
        ("runs made with gaitmap", listed(|m| &m.gaitmap_version)),
        ("from git commit", listed(|m| &m.git_commit)),
        ("with MuJoCo", listed(|m| &m.mujoco_version)),
        (
            "report made by gaitmap",
            format!(
                "{} (MuJoCo {})",
                env!("CARGO_PKG_VERSION"),
                gaitmap_mujoco::version_string()
            ),
        ),
        (
            "evaluation budget",
            format!("{} (trace marks at {})", data.grid.budget, marks.join(", ")),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A value a sweep could bring in (a folder, robot, reason or note), hostile.
    const HOSTILE: &str = "<script>alert(\"x\" & 'y')</script>";
    const ESCAPED: &str = "&lt;script&gt;alert(&quot;x&quot; &amp; 'y')&lt;/script&gt;";

    fn hostile_page(render: impl FnOnce(&Page) -> String) -> String {
        let data = SweepData {
            dir: std::path::PathBuf::from(HOSTILE),
            rows: Vec::new(),
            runs: Vec::new(),
            stop_reasons: BTreeMap::from([(HOSTILE.to_string(), 2)]),
            unstable_evaluations: None,
            grid: super::super::data::SampleGrid::new(30),
            folders: Vec::new(),
            unreadable: Vec::new(),
            sweep_config: Some((HOSTILE.to_string(), HOSTILE.to_string())),
        };
        let analysis = Analysis {
            options: Default::default(),
            runs: 0,
            objectives: crate::stats::study::sweep_objectives().0,
            pareto: crate::stats::study::sweep_objectives().1,
            tables: Vec::new(),
            single_values: vec![HOSTILE.to_string()],
        };
        let source = AnalysisSource::Computed {
            reason: HOSTILE.to_string(),
        };
        let media = Media {
            stills: vec![super::super::media::Still {
                robot: HOSTILE.to_string(),
                file: HOSTILE.to_string(),
                size: (4, 3),
            }],
            unavailable: Some(HOSTILE.to_string()),
            ..Media::default()
        };
        let paper = PaperComparison {
            size: crate::compare::SweepSize {
                runs: 0,
                robots: Vec::new(),
                sigmas: Vec::new(),
                resolutions: Vec::new(),
                mutations: Vec::new(),
                runs_per_combination: [0, 0],
                evaluations: None,
            },
            smaller: vec![HOSTILE.to_string()],
            cells: Vec::new(),
            orders: vec![crate::compare::OrderComparison {
                parameter: Parameter::Sigma,
                paper: HOSTILE.to_string(),
                ours: Some(HOSTILE.to_string()),
            }],
            medians: Vec::new(),
            not_builtin: vec![HOSTILE.to_string()],
            compared: 0,
            agreeing: 0,
            analysis: HOSTILE.to_string(),
            sigma_reading: Some(HOSTILE.to_string()),
            confidence: 0.99,
        };
        render(&Page {
            data: &data,
            analysis: &analysis,
            source: &source,
            figures: &[],
            media: &media,
            paper: &paper,
            budget: &[],
        })
    }

    #[test]
    fn every_value_from_the_sweep_is_escaped() {
        let page = hostile_page(render_page);
        // The page's own script is its only one: no value opened another.
        assert_eq!(page.matches("<script").count(), 1, "{page}");
        assert!(!page.contains("alert(\""), "{page}");
        // Folder (title, heading note), stop reason, configuration name and text, media
        // reason, robot (caption, alt), picture file, analysis reason, paper notes, orders.
        let places = page.matches(ESCAPED).count();
        assert!(places >= 14, "{places} escaped values in {page}");
        assert!(page.contains(&format!("src=\"{ESCAPED}\"")), "{page}");
        assert!(
            page.contains(&format!("alt=\"{ESCAPED} standing\"")),
            "{page}"
        );
        assert!(page.contains(&format!("<pre>{ESCAPED}</pre>")), "{page}");
    }

    #[test]
    fn signs_are_typographic() {
        assert_eq!(signed(-0.0001), "+0.000");
        assert_eq!(signed(-0.25), "−0.250");
    }
}
