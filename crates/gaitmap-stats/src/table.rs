//! Writing an [`Analysis`]: `effects.csv` (one row per comparison), and the effect-size
//! tables in Markdown and LaTeX in the layout of the paper's Table III — lower triangle,
//! row a against column b, significant deltas in bold, the implied order beneath. A
//! comparison with insufficient data is marked † and its reason follows the table. Only
//! formatting; every number comes from the analysis.

use std::fmt::Write;

use super::bootstrap::Interval;
use super::order::Notation;
use super::parameter::grouping_text;
use super::{Analysis, AnalyzeOptions, Comparison, EffectTable, Measure, Parameter};
use crate::spelling as format;

/// One row of `effects.csv`: a comparison, its interval, how it was stratified and the
/// analysis options. Written by [`render_csv`], read back by the report.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EffectRow {
    pub parameter: Parameter,
    pub a: String,
    pub b: String,
    pub measure: Measure,
    #[serde(serialize_with = "format::float")]
    pub delta: f64,
    #[serde(serialize_with = "format::float")]
    pub ci_low: f64,
    #[serde(serialize_with = "format::float")]
    pub ci_high: f64,
    #[serde(serialize_with = "format::float")]
    pub q25: f64,
    #[serde(serialize_with = "format::float")]
    pub q75: f64,
    pub significant: bool,
    pub groups: usize,
    pub n_a: usize,
    pub n_b: usize,
    /// The stratification factors, `+`-separated (e.g. `robot+sigma`).
    pub grouped_by: String,
    #[serde(serialize_with = "format::float")]
    pub confidence: f64,
    pub resamples: usize,
    /// The fewest runs of one value in one group (absent in older files: 0).
    #[serde(default)]
    pub fewest_runs_per_arm: usize,
    /// The analysis' minimum of runs per value and group (absent in older files: 0).
    #[serde(default)]
    pub min_runs_per_arm: usize,
    /// Empty when the data suffice; else why the comparison cannot be significant.
    #[serde(default)]
    pub insufficient_data: Option<String>,
}

impl crate::columns::Columns for EffectRow {
    const OPTIONAL: &'static [&'static str] = &[
        "fewest_runs_per_arm",
        "min_runs_per_arm",
        "insufficient_data",
    ];
}

impl EffectRow {
    pub fn new(c: &Comparison, grouped_by: &[Parameter], options: &AnalyzeOptions) -> EffectRow {
        let i = &c.interval;
        EffectRow {
            parameter: c.parameter,
            a: c.a.clone(),
            b: c.b.clone(),
            measure: c.measure,
            delta: c.delta,
            ci_low: i.low,
            ci_high: i.high,
            q25: i.q25,
            q75: i.q75,
            significant: c.significant,
            groups: c.groups,
            n_a: c.n_a,
            n_b: c.n_b,
            grouped_by: grouping_text(grouped_by).replace(", ", "+"),
            confidence: options.confidence,
            resamples: options.resamples,
            fewest_runs_per_arm: c.fewest_runs_per_arm,
            min_runs_per_arm: options.min_runs_per_arm,
            insufficient_data: c.insufficient_data.clone(),
        }
    }

    /// What the comparison was grouped by (`none`: nothing).
    pub fn grouping(&self) -> Vec<Parameter> {
        match self.grouped_by.trim() {
            "" | "none" => Vec::new(),
            text => text
                .split('+')
                .map(|g| Parameter::named(g.trim()))
                .collect(),
        }
    }

    /// The comparison this row records.
    pub fn comparison(&self) -> Comparison {
        Comparison {
            parameter: self.parameter,
            a: self.a.clone(),
            b: self.b.clone(),
            measure: self.measure,
            delta: self.delta,
            interval: Interval {
                low: self.ci_low,
                high: self.ci_high,
                q25: self.q25,
                q75: self.q75,
            },
            // A row marked insufficient is never significant, whatever its flag says.
            significant: self.significant && self.insufficient_data.is_none(),
            groups: self.groups,
            n_a: self.n_a,
            n_b: self.n_b,
            fewest_runs_per_arm: self.fewest_runs_per_arm,
            insufficient_data: self.insufficient_data.clone(),
        }
    }
}

/// effects.csv: one row per comparison, full precision.
pub fn render_csv(analysis: &Analysis) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let memory = "writing CSV to memory cannot fail";
    for t in &analysis.tables {
        for c in &t.comparisons {
            w.serialize(EffectRow::new(c, &t.grouped_by, &analysis.options))
                .expect(memory);
        }
    }
    String::from_utf8(w.into_inner().expect(memory)).expect("CSV of UTF-8 strings is UTF-8")
}

/// A delta as the paper prints it: sign and three decimals (no "−0.000").
fn signed(x: f64) -> String {
    let s = format!("{x:+.3}");
    if s == "-0.000" { "+0.000".into() } else { s }
}

fn measure_heading(measure: Measure, analysis: &Analysis) -> String {
    let minimised = |m: Measure| {
        analysis
            .objectives
            .iter()
            .any(|o| o.measure == m && o.direction == super::study::Direction::Minimise)
    };
    let spelled = |m: Measure| {
        if minimised(m) {
            format!("{} (minimised)", m.name())
        } else {
            m.name().to_string()
        }
    };
    match measure {
        Measure::Pareto => format!(
            "Pareto delta d_ab over ({})",
            analysis
                .pareto
                .iter()
                .map(|&k| spelled(analysis.objectives[k].measure))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        m if minimised(m) => format!(
            "Cliff's delta δ_ab on {} (minimised: a lower {} counts as better)",
            m.name(),
            m.name()
        ),
        m @ (Measure::NormalisedPrecision | Measure::GlobalReliability) => format!(
            "Cliff's delta δ_ab on {} (Mouret & Clune 2015, not the paper's measure)",
            m.name()
        ),
        m => format!("Cliff's delta δ_ab on {}", m.name()),
    }
}

pub fn percent(confidence: f64) -> String {
    format!("{}", (confidence * 1000.0).round() / 10.0)
}

/// All tables as Markdown, measure by measure (the Pareto delta first, as Table III).
pub fn render_markdown(analysis: &Analysis) -> String {
    let o = &analysis.options;
    let mut md = String::new();
    let _ = writeln!(md, "# Effect sizes\n");
    let _ = writeln!(
        md,
        "{} runs. Row a against column b: a delta > 0 means a tends to be better. \
         Intervals: {} % stratified percentile bootstrap, B = {}, seed {}; \
         **bold** when the interval excludes 0. † insufficient data (fewer than {} runs of \
         a value in some group, or an interval that cannot vary): never significant.",
        analysis.runs,
        percent(o.confidence),
        o.resamples,
        o.seed,
        o.min_runs_per_arm
    );
    if analysis.tables.is_empty() {
        let _ = writeln!(md, "\n{}", no_tables_reason(analysis));
    }
    let mut last_measure = None;
    for table in &analysis.tables {
        if last_measure != Some(table.measure) {
            let _ = writeln!(md, "\n## {}", measure_heading(table.measure, analysis));
            last_measure = Some(table.measure);
        }
        markdown_table(&mut md, table);
    }
    md
}

fn markdown_table(md: &mut String, t: &EffectTable) {
    let _ = writeln!(
        md,
        "\n### {} — grouped by {}\n",
        t.parameter.title(),
        t.grouping()
    );
    let columns = &t.values[..t.values.len() - 1];
    let _ = writeln!(md, "| a \\ b | {} |", columns.join(" | "));
    let _ = writeln!(md, "|---|{}", "---|".repeat(columns.len()));
    for (row, a) in t.values.iter().enumerate().skip(1) {
        let cells: Vec<String> = columns
            .iter()
            .enumerate()
            .map(|(col, b)| match (col < row, t.cell(a, b)) {
                (false, _) => String::new(),
                (true, None) => "–".into(),
                (true, Some(c)) => markdown_cell(c),
            })
            .collect();
        let _ = writeln!(md, "| {a} | {} |", cells.join(" | "));
    }
    for (why, n) in t.insufficient_reasons() {
        let _ = writeln!(
            md,
            "\n† insufficient data ({n} of {}): {why}",
            t.comparisons.len()
        );
    }
    let _ = writeln!(md, "\nOrder: {}", t.order_line());
}

/// Why an analysis has no tables, for the reader of an empty `effects.md`.
pub fn no_tables_reason(analysis: &Analysis) -> String {
    if analysis.single_values.is_empty() {
        "No comparisons: no parameter has two values with runs in a common group.".into()
    } else {
        format!(
            "No comparisons: every compared parameter has a single value in these {} runs ({}); \
             a table needs two.",
            analysis.runs,
            analysis.single_values.join(", ")
        )
    }
}

fn markdown_cell(c: &Comparison) -> String {
    let delta = signed(c.delta);
    let delta = if c.significant {
        format!("**{delta}**")
    } else {
        delta
    };
    let mark = if c.insufficient_data.is_some() {
        " †"
    } else {
        ""
    };
    format!(
        "{delta} [{}, {}]{mark}",
        signed(c.interval.low),
        signed(c.interval.high)
    )
}

/// Escapes text for LaTeX.
fn latex_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(ch);
            }
            '\\' => out.push_str("\\textbackslash{}"),
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            'σ' => out.push_str("$\\sigma$"),
            'δ' => out.push_str("$\\delta$"),
            _ => out.push(ch),
        }
    }
    out
}

/// A value in math mode: numbers as they are, names upright.
fn latex_math_value(v: &str) -> String {
    if v.parse::<f64>().is_ok() {
        v.to_string()
    } else {
        format!("\\textrm{{{}}}", latex_text(v))
    }
}

/// All tables as LaTeX, one `table` float per measure, laid out like the paper's Table III.
/// Needs `\usepackage{diagbox}`.
pub fn render_latex(analysis: &Analysis) -> String {
    let o = &analysis.options;
    let mut tex = String::new();
    let _ = writeln!(
        tex,
        "% Effect sizes by gaitmap analyze: {} runs, {} % stratified percentile bootstrap \
         intervals, B = {}, seed {}.\n% Needs \\usepackage{{diagbox}}.",
        analysis.runs,
        percent(o.confidence),
        o.resamples,
        o.seed
    );
    for measure in Measure::EVERY {
        let tables: Vec<&EffectTable> = analysis
            .tables
            .iter()
            .filter(|t| t.measure == measure)
            .collect();
        if tables.is_empty() {
            continue;
        }
        let caption = match measure {
            Measure::Pareto => "Pareto-based Cliff's delta effect sizes $d_{ab}$".to_string(),
            m => format!(
                "Cliff's delta effect sizes $\\delta_{{ab}}$ on {}",
                m.name()
            ),
        };
        let _ = writeln!(tex, "\n\\begin{{table}}");
        let _ = writeln!(
            tex,
            "\\caption{{{caption} for each pair of parameter values; bold: the {} \\% \
             interval (beneath) excludes 0}}",
            percent(o.confidence)
        );
        let _ = writeln!(tex, "\\label{{tbl:effects-{}}}", measure.name());
        let _ = writeln!(tex, "\\centering\\small");
        for (i, t) in tables.iter().enumerate() {
            latex_table(&mut tex, t, i + 1 == tables.len());
        }
        let _ = writeln!(tex, "\\end{{table}}");
    }
    tex
}

/// The order beneath `t` in the LaTeX table, for math mode (`$…$`): empty when there is
/// none.
pub fn latex_order(t: &EffectTable) -> String {
    let labels: Vec<String> = t.values.iter().map(|v| latex_math_value(v)).collect();
    t.order.render(&labels, Notation::Latex)
}

fn latex_table(tex: &mut String, t: &EffectTable, last: bool) {
    let columns = &t.values[..t.values.len() - 1];
    let _ = writeln!(
        tex,
        "{} --- grouped by {} \\\\",
        latex_text(t.parameter.title()),
        latex_text(&t.grouping()).replace("sigma", "$\\sigma$")
    );
    let _ = writeln!(tex, "\\begin{{tabular}}{{{}}}", "c".repeat(t.values.len()));
    let _ = writeln!(tex, "\\hline");
    let header: Vec<String> = columns.iter().map(|v| latex_text(v)).collect();
    let _ = writeln!(
        tex,
        " \\diagbox[height=1.5em]{{$a$}}{{$b$}} & {} \\\\",
        header.join(" & ")
    );
    let _ = writeln!(tex, "\\hline");
    for (row, a) in t.values.iter().enumerate().skip(1) {
        let cells: Vec<String> = columns
            .iter()
            .enumerate()
            .map(|(col, b)| match (col < row, t.cell(a, b)) {
                (false, _) => String::new(),
                (true, None) => "--".into(),
                (true, Some(c)) => latex_cell(c),
            })
            .collect();
        let _ = writeln!(tex, " {} & {} \\\\", latex_text(a), cells.join(" & "));
    }
    let _ = writeln!(tex, "\\hline");
    let _ = write!(tex, "\\end{{tabular}}");
    let order = latex_order(t);
    if !order.is_empty() {
        let _ = write!(tex, " \\\\\n${order}$");
    }
    for (why, n) in t.insufficient_reasons() {
        let _ = write!(
            tex,
            " \\\\\n{{\\footnotesize $^\\dagger$ insufficient data ({n} of {}), never \
             significant: {}}}",
            t.comparisons.len(),
            latex_text(&why)
        );
    }
    if last {
        let _ = writeln!(tex);
    } else {
        let _ = writeln!(tex, " \\\\[6pt]");
    }
}

fn latex_cell(c: &Comparison) -> String {
    let delta = signed(c.delta);
    let delta = if c.significant {
        format!("\\mathbf{{{delta}}}")
    } else {
        delta
    };
    let mark = if c.insufficient_data.is_some() {
        "^{\\dagger}"
    } else {
        ""
    };
    format!(
        "\\hspace{{-6pt}}$\\begin{{array}}{{c}}{delta}{mark} \\\\ \\lbrack {}, {} \\rbrack\\end{{array}}\\hspace{{-6pt}}$",
        signed(c.interval.low),
        signed(c.interval.high)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bootstrap::Interval;
    use crate::order::{PartialOrder, Significance};
    use crate::{AnalyzeOptions, Parameter};

    #[test]
    fn the_optional_effect_columns_are_those_serde_fills_in() {
        let a = paper_resolutions();
        let c = &a.tables[0].comparisons[0];
        // insufficient_data None is written as an empty field, read back as None whether
        // the column is there or not.
        let row = EffectRow::new(c, &a.tables[0].grouped_by, &a.options);
        assert_eq!(
            crate::columns::optional_by_serde(&row),
            <EffectRow as crate::columns::Columns>::OPTIONAL
        );
    }

    /// The paper's resolution table (Table III), with made-up symmetric intervals of the
    /// printed half-widths.
    fn paper_resolutions() -> Analysis {
        let cell = |a: &str, b: &str, delta: f64, half: f64| Comparison {
            parameter: Parameter::Resolution,
            a: a.into(),
            b: b.into(),
            measure: Measure::Pareto,
            delta,
            interval: Interval {
                low: delta - half,
                high: delta + half,
                q25: delta - half / 3.0,
                q75: delta + half / 3.0,
            },
            significant: true,
            groups: 20,
            n_a: 960,
            n_b: 960,
            fewest_runs_per_arm: 48,
            insufficient_data: None,
        };
        let mut s = Significance::new(3);
        s.set_better(0, 1);
        s.set_better(0, 2);
        s.set_better(1, 2);
        Analysis {
            options: AnalyzeOptions::default(),
            runs: 2880,
            objectives: crate::study::sweep_objectives().0,
            pareto: crate::study::sweep_objectives().1,
            tables: vec![EffectTable {
                parameter: Parameter::Resolution,
                grouped_by: Parameter::Resolution.paper_grouping().to_vec(),
                measure: Measure::Pareto,
                values: vec!["5".into(), "7".into(), "9".into()],
                comparisons: vec![
                    cell("7", "5", -0.172, 0.051),
                    cell("9", "5", -0.264, 0.055),
                    cell("9", "7", -0.147, 0.057),
                ],
                order: PartialOrder::from_significance(&s),
            }],
            single_values: Vec::new(),
        }
    }

    #[test]
    fn markdown_has_the_lower_triangle_bold_values_and_the_order() {
        let md = render_markdown(&paper_resolutions());
        assert!(md.contains("| a \\ b | 5 | 7 |"), "{md}");
        assert!(
            md.contains("| 7 | **-0.172** [-0.223, -0.121] |  |"),
            "{md}"
        );
        assert!(
            md.contains("| 9 | **-0.264** [-0.319, -0.209] | **-0.147** [-0.204, -0.090] |"),
            "{md}"
        );
        assert!(md.contains("Order: 5 ≻ 7 ≻ 9"), "{md}");
        assert!(
            md.contains("### Map resolutions — grouped by robot, sigma"),
            "{md}"
        );
    }

    #[test]
    fn latex_cells_follow_the_paper_source() {
        let tex = render_latex(&paper_resolutions());
        assert!(
            tex.contains(
                r"\hspace{-6pt}$\begin{array}{c}\mathbf{-0.172} \\ \lbrack -0.223, -0.121 \rbrack\end{array}\hspace{-6pt}$"
            ),
            "{tex}"
        );
        assert!(
            tex.contains(r"\diagbox[height=1.5em]{$a$}{$b$} & 5 & 7 \\"),
            "{tex}"
        );
        assert!(tex.contains(r"$5 \succ 7 \succ 9$"), "{tex}");
        assert!(
            tex.contains(r"Map resolutions --- grouped by robot, $\sigma$ \\"),
            "{tex}"
        );
        assert_eq!(tex.matches(r"\begin{tabular}").count(), 1);
        assert_eq!(
            tex.matches(r"\begin{table}").count(),
            tex.matches(r"\end{table}").count()
        );
    }

    #[test]
    fn csv_has_one_row_per_comparison_with_the_required_columns() {
        let csv = render_csv(&paper_resolutions());
        let mut lines = csv.lines();
        assert_eq!(
            lines.next().unwrap(),
            "parameter,a,b,measure,delta,ci_low,ci_high,q25,q75,significant,groups,n_a,n_b,\
             grouped_by,confidence,resamples,fewest_runs_per_arm,min_runs_per_arm,\
             insufficient_data"
        );
        let first: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(&first[..4], ["resolution", "7", "5", "pareto"]);
        assert_eq!(first[4].parse::<f64>().unwrap(), -0.172);
        assert_eq!(first[9], "true");
        assert_eq!(lines.count(), 2);
    }

    #[test]
    fn names_are_upright_and_escaped_in_latex() {
        assert_eq!(latex_math_value("0.05"), "0.05");
        assert_eq!(latex_math_value("some-soft"), r"\textrm{some-soft}");
        assert_eq!(latex_text("a_b & 5%"), r"a\_b \& 5\%");
        assert_eq!(signed(-0.0001), "+0.000");
        assert_eq!(signed(0.2364), "+0.236");
    }
}
