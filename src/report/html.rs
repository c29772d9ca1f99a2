//! The report page, `index.html`: one self-contained document (inline CSS, one small
//! inline script, images and videos by relative path) with the robots' pictures, the
//! figures, the effect-size tables in the layout of the paper's Table III (significant
//! deltas in bold, the partial order beneath), the run counts, the configuration and the
//! versions. The final maps are clickable: a filled cell with a video plays it beside the
//! map (without scripts the cell links to the video file). Only formatting; every number
//! comes from [`super::data`], the analysis or [`super::media`].

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

use super::AnalysisSource;
use super::data::SweepData;
use super::figures::{FigureFile, FigureKind, robots, values_in_order};
use super::media::{MapVideos, Media};
use crate::compare::{BOX_MEASURES, BOX_ROBOT, PaperComparison};
use crate::stats::{Analysis, EffectTable, Measure, Parameter};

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

/// Escapes text for HTML content and attribute values.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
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
    let mut h = String::new();
    let data = page.data;
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>gaitmap report: {}</title>\n<style>{CSS}</style>\n</head>\n<body>\n",
        escape(&data.dir.display().to_string())
    );
    let _ = writeln!(
        h,
        "<h1>MAP-Elites sweep report</h1>\n<p class=\"note\">Sweep folder <code>{}</code>: \
         {} runs in summary.csv, {} run folders read. Multi-objective analysis after \
         “Multi-objective Analysis of MAP-Elites Performance”: precision P, coverage C, \
         reliability G = P·C of the final maps.</p>",
        escape(&data.dir.display().to_string()),
        data.runs.len(),
        data.folders.len()
    );
    h.push_str(
        "<nav><a href=\"#robots\">Robots</a><a href=\"#boxplots\">Box plots</a><a href=\"#coverage-precision\">Coverage and \
         precision</a><a href=\"#effects\">Effect sizes</a><a href=\"#paper\">Against the paper</a><a href=\"#archives\">Final maps</a>\
         <a href=\"#runs\">Runs</a><a href=\"#configuration\">Configuration and versions</a></nav>\n",
    );

    robots_section(&mut h, page.media);
    figure_section(
        &mut h,
        page.figures,
        FigureKind::BoxPlots,
        "boxplots",
        "Box plots of the final measures",
        "",
    );
    figure_section(
        &mut h,
        page.figures,
        FigureKind::CoveragePrecision,
        "coverage-precision",
        "Coverage and precision",
        if data.folders.is_empty() {
            "<p class=\"note\">No run folder with a progress.csv was found under runs/, so \
             the plots show the final half-dominated areas only, without traces.</p>"
        } else {
            ""
        },
    );
    effects_section(&mut h, page);
    budget_section(&mut h, page);
    paper_section(&mut h, page.paper);
    maps_section(&mut h, page);
    runs_section(&mut h, data);
    configuration_section(&mut h, data);
    let _ = write!(h, "<script>{SCRIPT}</script>\n</body>\n</html>\n");
    h
}

fn figure_section(
    h: &mut String,
    figures: &[FigureFile],
    kind: FigureKind,
    id: &str,
    title: &str,
    note: &str,
) {
    let _ = writeln!(h, "<h2 id=\"{id}\">{}</h2>", escape(title));
    h.push_str(note);
    let figures: Vec<&FigureFile> = figures.iter().filter(|f| f.kind == kind).collect();
    let grid = kind == FigureKind::Archive && figures.len() > 1;
    if grid {
        h.push_str("<div class=\"grid2\">\n");
    }
    for f in figures {
        figure(h, f);
    }
    if grid {
        h.push_str("</div>\n");
    }
}

fn robots_section(h: &mut String, media: &Media) {
    let _ = writeln!(h, "<h2 id=\"robots\">Robots</h2>");
    if let Some(why) = &media.unavailable {
        let _ = writeln!(
            h,
            "<p class=\"note\">Pictures and videos are left out: {}</p>",
            escape(why)
        );
    }
    if media.stills.is_empty() {
        if media.unavailable.is_none() {
            h.push_str("<p class=\"note\">No robot pictures in this report.</p>\n");
        }
        return;
    }
    h.push_str(
        "<p class=\"note\">Each robot standing (all set points 0), drawn by MuJoCo's renderer.</p>\n<div class=\"robots\">\n",
    );
    for s in &media.stills {
        let _ = writeln!(
            h,
            "<figure><img src=\"{file}\" width=\"{w}\" height=\"{hh}\" alt=\"{robot} standing\">\
             <figcaption>{robot}</figcaption></figure>",
            file = escape(&s.file),
            w = s.size.0,
            hh = s.size.1,
            robot = escape(&s.robot)
        );
    }
    h.push_str("</div>\n");
}

fn maps_section(h: &mut String, page: &Page) {
    let _ = writeln!(h, "<h2 id=\"archives\">Final maps of the best runs</h2>");
    let maps: Vec<&FigureFile> = page
        .figures
        .iter()
        .filter(|f| f.kind == FigureKind::Archive)
        .collect();
    if page.data.folders.is_empty() {
        h.push_str("<p class=\"note\">No run folders found: no maps to show.</p>");
    }
    let media = page.media;
    if media.maps.iter().any(|m| !m.videos.is_empty()) {
        let limits = media.limits.unwrap_or_default();
        let _ = writeln!(
            h,
            "<p class=\"note\">Click a filled cell to play its elite's gait: one evaluation \
             (1 s pre-evaluation, then 4 sampled periods; blue dots mark the samples) replayed \
             from the standing pose, so its descriptors may differ from those the elite had in \
             the run, where it started from wherever the previous gait left the robot. The red \
             disc and arrow mark the start position and heading, the yellow line the torso's \
             path; squares are 0.5 m. At most {} videos per robot (the fittest) and {} MB in \
             all; this report holds {} videos, {:.1} MB ({} × {}, {} frames/s, drawn with {} in \
             {:.0} s).</p>",
            limits.videos_per_robot,
            limits.total_bytes / 1_000_000,
            media.maps.iter().map(|m| m.videos.len()).sum::<usize>(),
            media.total_bytes as f64 / 1e6,
            limits.video.width,
            limits.video.height,
            limits.frames_per_s,
            escape(&media.platform),
            media.wall_s
        );
    }
    for f in maps {
        let videos = f.map.as_ref().and_then(|g| {
            media
                .maps
                .iter()
                .find(|m| m.robot == g.robot)
                .map(|m| (g, m))
        });
        match videos {
            Some((geometry, m)) if !m.videos.is_empty() => map_player(h, f, geometry, m),
            _ => {
                figure(h, f);
                if let Some((_, m)) = videos {
                    left_out(h, m);
                }
            }
        }
    }
}

fn map_player(
    h: &mut String,
    f: &FigureFile,
    geometry: &super::figures::MapGeometry,
    m: &MapVideos,
) {
    let id = format!("player-{}", f.stem);
    let _ = writeln!(
        h,
        "<div class=\"map-player\" id=\"{}\">\n<figure id=\"{stem}\"><div class=\"map\"><img src=\"{png}\" width=\"{w}\" height=\"{hh}\" alt=\"{alt}\">",
        escape(&id),
        stem = escape(&f.stem),
        png = escape(&f.png()),
        w = f.size.0,
        hh = f.size.1,
        alt = escape(&f.caption)
    );
    let [left, top, right, bottom] = geometry.grid;
    let r = geometry.resolution.max(1) as f64;
    let (cw, ch) = ((right - left) / r, (bottom - top) / r);
    for v in &m.videos {
        let e = &v.elite;
        let x = left + e.turn_index as f64 * cw;
        // Forward speed grows upwards; pixel rows grow downwards.
        let y = bottom - (e.forward_index as f64 + 1.0) * ch;
        let info = format!(
            "{} cell {} (turn rate cell {}, forward speed cell {}). In the run: b_T = {:.3} rad/s,              b_F = {:.3} m/s, fitness {:.3}. This replay from standing: b_T = {:.3} rad/s,              b_F = {:.3} m/s, fitness {:.3}. Video {:.2} s, {} frames.",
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
        let _ = writeln!(
            h,
            "<a class=\"cell\" href=\"{file}\" data-cell=\"{cell}\" data-info=\"{info}\" title=\"{info}\" \
             style=\"left:{:.3}%;top:{:.3}%;width:{:.3}%;height:{:.3}%\"></a>",
            100.0 * x,
            100.0 * y,
            100.0 * cw,
            100.0 * ch,
            file = escape(&v.file),
            cell = e.cell,
            info = escape(&info)
        );
    }
    let _ = writeln!(
        h,
        "</div><figcaption>{alt} Cells with a white edge under the pointer have a video. \
         <a href=\"{svg}\">SVG</a> · <a href=\"{png}\">PNG</a></figcaption></figure>",
        alt = escape(&f.caption),
        svg = escape(&f.svg()),
        png = escape(&f.png())
    );
    let _ = writeln!(
        h,
        "<div class=\"player\"><video controls muted loop playsinline preload=\"none\" width=\"480\" height=\"360\"></video>\
         <p class=\"elite\">{} videos of {} filled cells of {}'s map (runs/{}): click a cell.</p>",
        m.videos.len(),
        m.filled,
        escape(&m.robot),
        escape(&m.run)
    );
    h.push_str("<ul class=\"note\">\n");
    for v in &m.videos {
        let _ = writeln!(
            h,
            "<li><a href=\"{}\" data-duration=\"{:.3}\">cell {}</a>: fitness {:.3} in the run</li>",
            escape(&v.file),
            v.duration_s,
            v.elite.cell,
            v.elite.fitness
        );
    }
    h.push_str("</ul>\n");
    left_out(h, m);
    h.push_str("</div>\n</div>\n");
}

/// The filled cells without a video, and why.
fn left_out(h: &mut String, m: &MapVideos) {
    if m.left_out.is_empty() {
        return;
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
    let _ = write!(
        h,
        "<p class=\"note\">Left out of {}'s videos: ",
        escape(&m.robot)
    );
    let parts: Vec<String> = reasons
        .iter()
        .map(|(why, cells)| format!("cells {} ({})", cells.join(", "), escape(why)))
        .collect();
    let _ = writeln!(h, "{}.</p>", parts.join("; "));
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

fn effects_section(h: &mut String, page: &Page) {
    let a = page.analysis;
    let _ = writeln!(h, "<h2 id=\"effects\">Effect sizes</h2>");
    let source = match page.source {
        AnalysisSource::File(p) => {
            format!("From <code>{}</code>.", escape(&p.display().to_string()))
        }
        AnalysisSource::Computed { reason } => escape(reason),
    };
    let _ = writeln!(
        h,
        "<p class=\"note\">{source} Row a against column b; a delta &gt; 0 means a tends to be \
         better. Beneath each delta its {} % stratified percentile bootstrap interval \
         (B = {}); <b>bold</b> when the interval excludes 0. The order beneath a table is the \
         partial order the significant pairs imply. A comparison needs at least {} runs of \
         each value in every group; with fewer (or with an interval that cannot vary) it is \
         marked † <i>insufficient data</i>, never significant, and its reason is given \
         beneath the table.</p>",
        (a.options.confidence * 1000.0).round() / 10.0,
        a.options.resamples,
        a.options.min_runs_per_arm
    );
    if a.tables.is_empty() {
        let _ = writeln!(
            h,
            "<p class=\"note\">{}</p>",
            escape(&crate::stats::table::no_tables_reason(a))
        );
    }
    for measure in Measure::EVERY {
        let tables: Vec<&EffectTable> = a.tables.iter().filter(|t| t.measure == measure).collect();
        if tables.is_empty() {
            continue;
        }
        let heading = match measure {
            Measure::Pareto => "Pareto delta d<sub>ab</sub> over (precision, coverage)".into(),
            m @ (Measure::NormalisedPrecision | Measure::GlobalReliability) => format!(
                "Cliff's delta δ<sub>ab</sub> on {} (Mouret &amp; Clune 2015, not the paper's measure)",
                m.name()
            ),
            m => format!("Cliff's delta δ<sub>ab</sub> on {}", m.name()),
        };
        let _ = writeln!(h, "<h3>{heading}</h3>\n<div class=\"tables\">");
        for t in tables {
            effect_table(h, t);
        }
        h.push_str("</div>\n");
        if let Some(f) = page.figures.iter().find(|f| {
            f.kind == FigureKind::EffectSizes && f.stem == format!("effects-{}", measure.name())
        }) {
            figure(h, f);
        }
    }
}

/// Effects over the budget: the figures of `effects-at.csv` and the verdicts that change.
fn budget_section(h: &mut String, page: &Page) {
    if page.budget.is_empty() {
        return;
    }
    let _ = writeln!(h, "<h2 id=\"budget\">Effects over the budget</h2>");
    let _ = writeln!(
        h,
        "<p class=\"note\">The Pareto deltas of the tables above, computed from the maps \
         the runs had after each number of evaluations (<code>effects-at.csv</code>, made by \
         <code>gaitmap analyze DIR --at …</code>; every measure is in the file). A run that \
         ended before a mark counts with its final map.</p>"
    );
    let changes: Vec<_> = crate::stats::budget::verdict_changes_in(page.budget)
        .into_iter()
        .filter(|c| c.measure == Measure::Pareto)
        .collect();
    if changes.is_empty() {
        h.push_str("<p>Every Pareto verdict holds from the first mark to the last.</p>\n");
    } else {
        h.push_str("<p>Where a Pareto verdict changes:</p>\n<ul>\n");
        for c in &changes {
            let _ = writeln!(h, "<li>{}</li>", escape(&c.sentence()));
        }
        h.push_str("</ul>\n");
    }
    for f in page.figures.iter().filter(|f| f.kind == FigureKind::Budget) {
        figure(h, f);
    }
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// Our Table III beside the paper's, cell by cell, the orders, robot3's medians.
fn paper_section(h: &mut String, c: &PaperComparison) {
    let _ = writeln!(h, "<h2 id=\"paper\">Against the paper</h2>");
    let size = &c.size;
    let _ = writeln!(
        h,
        "<p class=\"note\">The paper's Table III (Pareto deltas with the half-widths of their \
         99 % intervals, bold when significant) beside this sweep's, and robot3's final \
         medians read off the paper's box plots (see <code>reference/README.md</code>). This \
         sweep: {} runs, {}–{} per combination, {} evaluations per run. {}</p>",
        size.runs,
        size.runs_per_combination[0],
        size.runs_per_combination[1],
        size.evaluations
            .map_or_else(|| "unknown".to_string(), |e| e.to_string()),
        if c.smaller.is_empty() {
            "It has the paper's full size.".to_string()
        } else {
            format!(
                "<b>Smaller than the paper's</b>: {}; only what both have is compared.",
                escape(&c.smaller.join("; "))
            )
        }
    );
    if let Some(note) = &c.sigma_reading {
        let _ = writeln!(h, "<p class=\"note\">σ: {}.</p>", escape(note));
    }
    let _ = writeln!(
        h,
        "<p><b>{}</b>.</p>\n<table>\n<tr><th>parameter</th><th>a</th><th>b</th>\
         <th>paper d<sub>ab</sub></th><th>ours d<sub>ab</sub> [interval]</th>\
         <th>sign agrees</th><th>significance agrees</th><th>paper's value in our interval</th></tr>",
        escape(&c.summary_line())
    );
    for cell in &c.cells {
        let paper = format!(
            "{} ± {:.3}",
            signed(cell.paper_delta),
            cell.paper_half_width
        );
        let paper = if cell.paper_significant {
            format!("<b>{paper}</b>")
        } else {
            paper
        };
        let _ = write!(
            h,
            "<tr><td class=\"left\">{}</td><td>{}</td><td>{}</td><td class=\"paper\">{paper}</td>",
            escape(cell.parameter.title()),
            escape(&cell.a),
            escape(&cell.b)
        );
        match &cell.ours {
            Some(o) => {
                let delta = signed(o.delta);
                let delta = if o.significant {
                    format!("<b>{delta}</b>")
                } else if let Some(why) = &o.insufficient_data {
                    format!("{delta}<span title=\"{}\">†</span>", escape(why))
                } else {
                    delta
                };
                let _ = writeln!(
                    h,
                    "<td>{delta} [{}, {}]</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    signed(o.low),
                    signed(o.high),
                    yes(o.sign_agrees),
                    yes(o.significance_agrees),
                    yes(o.paper_inside)
                );
            }
            None => h.push_str("<td colspan=\"4\" class=\"note\">not in this sweep</td></tr>\n"),
        }
    }
    h.push_str("</table>\n<h3>Orders</h3>\n<table>\n<tr><th>parameter</th><th>paper</th><th>ours</th></tr>\n");
    for o in &c.orders {
        let ours = match &o.ours {
            Some(x) if x.is_empty() => "no significant difference".to_string(),
            Some(x) => x.clone(),
            None => "not in this sweep".into(),
        };
        let _ = writeln!(
            h,
            "<tr><td class=\"left\">{}</td><td>{}</td><td>{}</td></tr>",
            escape(o.parameter.title()),
            escape(&o.paper),
            escape(&ours)
        );
    }
    let _ = writeln!(
        h,
        "</table>\n<h3>{BOX_ROBOT}'s final medians</h3>\n<table>\n<tr><th>parameter</th><th>value</th>"
    );
    for m in BOX_MEASURES {
        let _ = write!(h, "<th>{} paper | ours (runs)</th>", m.name());
    }
    h.push_str("</tr>\n");
    let mut keys: Vec<(Parameter, &str)> = Vec::new();
    for m in &c.medians {
        if !keys.contains(&(m.parameter, m.value.as_str())) {
            keys.push((m.parameter, m.value.as_str()));
        }
    }
    for (p, v) in keys {
        let _ = write!(
            h,
            "<tr><td class=\"left\">{}</td><td>{}</td>",
            escape(p.title()),
            escape(v)
        );
        for measure in BOX_MEASURES {
            let cell = c
                .medians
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
                .unwrap_or_default();
            let _ = write!(h, "<td>{cell}</td>");
        }
        h.push_str("</tr>\n");
    }
    let _ = writeln!(
        h,
        "</table>\n<p>{} (✓ inside, ✗ outside; the paper's quartiles are in \
         <code>reference/paper.toml</code>).</p>",
        escape(&c.boxes_line())
    );
}

/// One figure: the PNG (drawn with the bundled font), linking to the SVG.
fn figure(h: &mut String, f: &FigureFile) {
    let _ = writeln!(
        h,
        "<figure id=\"{stem}\"><a href=\"{svg}\"><img src=\"{png}\" width=\"{w}\" height=\"{h}\" alt=\"{alt}\"></a>\
         <figcaption>{alt} <a href=\"{svg}\">SVG</a> · <a href=\"{png}\">PNG</a></figcaption>\
         </figure>",
        stem = escape(&f.stem),
        svg = escape(&f.svg()),
        png = escape(&f.png()),
        alt = escape(&f.caption),
        w = f.size.0,
        h = f.size.1,
    );
}

fn effect_table(h: &mut String, t: &EffectTable) {
    let _ = writeln!(
        h,
        "<div><h4>{} <span class=\"note\">grouped by {}</span></h4>\n<table>",
        escape(t.parameter.title()),
        escape(&t.parameter.grouping())
    );
    let columns = &t.values[..t.values.len().saturating_sub(1)];
    let _ = write!(h, "<tr><th>a \\ b</th>");
    for b in columns {
        let _ = write!(h, "<th>{}</th>", escape(b));
    }
    h.push_str("</tr>\n");
    for (row, a) in t.values.iter().enumerate().skip(1) {
        let _ = write!(h, "<tr><th>{}</th>", escape(a));
        for (col, b) in columns.iter().enumerate() {
            if col >= row {
                h.push_str("<td></td>");
                continue;
            }
            match t.cell(a, b) {
                None => h.push_str("<td>–</td>"),
                Some(c) => {
                    let delta = signed(c.delta);
                    let delta = if c.significant {
                        format!("<b>{delta}</b>")
                    } else {
                        delta
                    };
                    let (class, mark) = match &c.insufficient_data {
                        Some(why) => (
                            format!(" class=\"insufficient\" title=\"{}\"", escape(why)),
                            " †",
                        ),
                        None => (String::new(), ""),
                    };
                    let _ = write!(
                        h,
                        "<td{class}>{delta}{mark}<span class=\"ci\">[{}, {}]</span></td>",
                        signed(c.interval.low),
                        signed(c.interval.high)
                    );
                }
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    for (why, n) in t.insufficient_reasons() {
        let _ = writeln!(
            h,
            "<p class=\"note\">† insufficient data ({n} of {}), never significant: {}</p>",
            t.comparisons.len(),
            escape(&why)
        );
    }
    let _ = writeln!(
        h,
        "<p class=\"order\">Order: {}</p></div>",
        escape(&t.order_line())
    );
}

fn runs_section(h: &mut String, data: &SweepData) {
    let _ = writeln!(h, "<h2 id=\"runs\">Runs</h2>");
    let combos: BTreeMap<(String, String, String, String), usize> =
        data.runs.iter().fold(BTreeMap::new(), |mut m, r| {
            *m.entry((
                r.robot.clone(),
                r.resolution.clone(),
                r.sigma.clone(),
                r.mutation.to_string(),
            ))
            .or_insert(0) += 1;
            m
        });
    let (lo, hi) = combos
        .values()
        .fold((usize::MAX, 0), |(lo, hi), &n| (lo.min(n), hi.max(n)));
    let _ = writeln!(
        h,
        "<p>{} finished runs in summary.csv over {} combinations of robot, resolution, σ and \
         mutation operator ({} runs each); {} run folders read under runs/.</p>",
        data.runs.len(),
        combos.len(),
        if lo == hi {
            lo.to_string()
        } else {
            format!("{lo}–{hi}")
        },
        data.folders.len()
    );
    if !data.stop_reasons.is_empty() {
        let reasons: Vec<String> = data
            .stop_reasons
            .iter()
            .map(|(r, n)| format!("{} {n}", escape(r)))
            .collect();
        let _ = writeln!(h, "<p>Stop reasons: {}.", reasons.join(", "));
        if let Some(u) = data.unstable_evaluations {
            let _ = write!(h, " Unstable evaluations (not inserted), all runs: {u}.");
        }
        h.push_str("</p>\n");
    }
    // Runs per robot and parameter value.
    let robots = robots(&data.runs);
    let parameters = [Parameter::Resolution, Parameter::Sigma, Parameter::Mutation];
    h.push_str("<table>\n<tr><th class=\"left\">runs</th>");
    let mut columns = Vec::new();
    for p in parameters {
        for v in values_in_order(&data.runs, p) {
            let label = match p {
                Parameter::Resolution => format!("r = {v}"),
                Parameter::Sigma => format!("σ = {v}"),
                _ => v.clone(),
            };
            let _ = write!(h, "<th>{}</th>", escape(&label));
            columns.push((p, v));
        }
    }
    h.push_str("<th>all</th></tr>\n");
    for robot in &robots {
        let _ = write!(h, "<tr><td class=\"left\">{}</td>", escape(robot));
        let mine: Vec<_> = data.runs.iter().filter(|r| &r.robot == robot).collect();
        for (p, v) in &columns {
            let n = mine.iter().filter(|r| p.value(r) == v).count();
            let _ = write!(h, "<td>{n}</td>");
        }
        let _ = writeln!(h, "<td>{}</td></tr>", mine.len());
    }
    h.push_str("</table>\n");
    if !data.unreadable.is_empty() {
        let _ = writeln!(
            h,
            "<p>{} run folders could not be read and are left out:</p>\n<ul>",
            data.unreadable.len()
        );
        for (path, why) in &data.unreadable {
            let _ = writeln!(
                h,
                "<li><code>{}</code>: {}</li>",
                escape(&path.display().to_string()),
                escape(&why.to_string())
            );
        }
        h.push_str("</ul>\n");
    }
}

fn configuration_section(h: &mut String, data: &SweepData) {
    let _ = writeln!(
        h,
        "<h2 id=\"configuration\">Configuration and versions</h2>"
    );
    let distinct = |field: fn(&crate::logs::Meta) -> &str| -> Vec<String> {
        data.folders
            .iter()
            .map(|f| field(&f.meta).to_string())
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect()
    };
    let listed = |v: Vec<String>| {
        if v.is_empty() {
            "not recorded (no meta.json)".to_string()
        } else {
            escape(&v.join(", "))
        }
    };
    h.push_str("<table>\n");
    let rows = [
        (
            "runs made with gaitmap",
            listed(distinct(|m| &m.gaitmap_version)),
        ),
        ("from git commit", listed(distinct(|m| &m.git_commit))),
        ("with MuJoCo", listed(distinct(|m| &m.mujoco_version))),
        (
            "report made by gaitmap",
            escape(&format!(
                "{} (MuJoCo {})",
                env!("CARGO_PKG_VERSION"),
                crate::sim::version_string()
            )),
        ),
        (
            "evaluation budget",
            format!(
                "{} (trace marks at {})",
                data.grid.budget,
                data.grid
                    .marks
                    .iter()
                    .map(|(e, _)| e.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
    ];
    for (k, v) in rows {
        let _ = writeln!(
            h,
            "<tr><th class=\"left\">{k}</th><td class=\"left\">{v}</td></tr>"
        );
    }
    h.push_str("</table>\n");
    match &data.sweep_config {
        Some((name, text)) => {
            let _ = writeln!(
                h,
                "<h3>Sweep configuration <code>{}</code></h3>\n<pre>{}</pre>",
                escape(name),
                escape(text)
            );
        }
        None => {
            h.push_str("<p class=\"note\">No sweep configuration file in the sweep folder.</p>\n");
        }
    }
    // The settings every run depends on, from the first run's meta.json.
    if let Some(folder) = data.folders.first() {
        let text = serde_json::to_string_pretty(&folder.meta.settings).unwrap_or_default();
        let _ = writeln!(
            h,
            "<h3>Run settings <span class=\"note\">from <code>{}</code></span></h3>\n<pre>{}</pre>",
            escape(
                &folder
                    .path
                    .join(crate::logs::META_FILE)
                    .display()
                    .to_string()
            ),
            escape(&text)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup() {
        assert_eq!(escape("a<b & \"c\"'"), "a&lt;b &amp; &quot;c&quot;&#39;");
        assert_eq!(signed(-0.0001), "+0.000");
        assert_eq!(signed(-0.25), "−0.250");
    }
}
