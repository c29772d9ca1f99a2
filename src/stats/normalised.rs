//! Mouret & Clune's (2015) normalised measures, beside the paper's own. The paper's
//! precision and reliability average raw fitness; Mouret & Clune scale each cell by the
//! best fitness found in that cell by any run, so a cell that is hard for everyone does
//! not count against a run:
//!
//! - f*(c): the best fitness of cell c over all runs of the same robot and resolution
//!   (their final maps: an elite is the best its run ever found in its cell);
//! - **normalised precision** of a run: the mean over the cells it filled of f(c)/f*(c);
//! - **global reliability** of a run: the sum of the same ratios divided by the number of
//!   cells that any run of the robot and resolution filled (cells nobody filled are out).
//!
//! A cell whose best fitness is 0 (fitness is max(0, ·)) has ratio 1 for every run that
//! filled it: each reached the best anyone found there.

use std::collections::BTreeMap;
use std::path::Path;

use rayon::prelude::*;

use super::{Normalised, RunSummary, StatsError};
use crate::logs::{self, SummaryRow};

/// One run's final map: its group (robot, resolution) and (cell, fitness) per elite.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FinalMap {
    pub group: (String, u32),
    pub cells: Vec<(usize, f64)>,
}

/// The normalised measures of every map, against the best of its group.
pub(crate) fn normalise(maps: &[FinalMap]) -> Vec<Normalised> {
    let mut best: BTreeMap<&(String, u32), BTreeMap<usize, f64>> = BTreeMap::new();
    for m in maps {
        let cells = best.entry(&m.group).or_default();
        for &(cell, f) in &m.cells {
            let b = cells.entry(cell).or_insert(f);
            *b = b.max(f);
        }
    }
    maps.iter()
        .map(|m| {
            let cells = &best[&m.group];
            let ratio = |&(cell, f): &(usize, f64)| {
                let b = cells[&cell];
                if b > 0.0 { f / b } else { 1.0 }
            };
            let sum: f64 = m.cells.iter().map(ratio).sum();
            Normalised {
                precision: if m.cells.is_empty() {
                    0.0
                } else {
                    sum / m.cells.len() as f64
                },
                reliability: sum / cells.len().max(1) as f64,
            }
        })
        .collect()
}

/// Reads every run's `archive.csv` (folder `dir/runs/<name>` of each row) and sets the
/// runs' normalised measures. `runs[i]` belongs to `rows[i]`.
pub(crate) fn attach(
    dir: &Path,
    rows: &[SummaryRow],
    runs: &mut [RunSummary],
) -> Result<(), StatsError> {
    let maps: Vec<FinalMap> = rows
        .par_iter()
        .enumerate()
        .map(|(i, row)| {
            let folder = super::summary::run_folder(
                dir,
                rows,
                i,
                "the run index, to find the run's archive.csv under runs/",
            )?;
            let (archive, _genes) = logs::read_archive(&folder)?;
            Ok(FinalMap {
                group: (row.robot.clone(), row.resolution),
                cells: archive.iter().map(|r| (r.cell, r.fitness)).collect(),
            })
        })
        .collect::<Result<_, StatsError>>()?;
    for (run, n) in runs.iter_mut().zip(normalise(&maps)) {
        run.normalised = Some(n);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(robot: &str, cells: &[(usize, f64)]) -> FinalMap {
        FinalMap {
            group: (robot.into(), 5),
            cells: cells.to_vec(),
        }
    }

    #[test]
    fn two_runs_worked_by_hand() {
        // Run A fills cells 0 (f 2) and 1 (f 4); run B fills 1 (f 8) and 2 (f 3).
        // Best per cell: 0 → 2 (A), 1 → 8 (B), 2 → 3 (B); three cells filled by anyone.
        // A: ratios 2/2 = 1 and 4/8 = 0.5: precision 0.75, global reliability 1.5/3 = 0.5.
        // B: ratios 8/8 = 1 and 3/3 = 1: precision 1, global reliability 2/3.
        // (The paper's precision would be 3 and 5.5: raw fitness, no scaling.)
        let n = normalise(&[
            map("robot2", &[(0, 2.0), (1, 4.0)]),
            map("robot2", &[(1, 8.0), (2, 3.0)]),
        ]);
        assert_eq!(
            n[0],
            Normalised {
                precision: 0.75,
                reliability: 0.5
            }
        );
        assert_eq!(n[1].precision, 1.0);
        assert!((n[1].reliability - 2.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn groups_are_separate_and_empty_maps_and_zero_bests_are_defined() {
        let n = normalise(&[
            map("robot2", &[(0, 2.0)]),
            // Another robot's better elite in the same cell does not scale robot2's.
            map("robot3", &[(0, 9.0), (1, 0.0)]),
            map("robot3", &[]),
        ]);
        assert_eq!(
            n[0],
            Normalised {
                precision: 1.0,
                reliability: 1.0
            }
        );
        // Cell 1's best is 0: ratio 1 for the run that filled it.
        assert_eq!(
            n[1],
            Normalised {
                precision: 1.0,
                reliability: 1.0
            }
        );
        assert_eq!(
            n[2],
            Normalised {
                precision: 0.0,
                reliability: 0.0
            }
        );
    }
}
