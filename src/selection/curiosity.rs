//! Curiosity-score parent selection (Cully & Demiris, IEEE TEC 2018, "Quality and
//! diversity optimization: a unifying modular framework", §IV-C and their sferes2
//! `modular_QD` code): every elite has a curiosity score, 0 when it enters the map; it
//! rises by 1 each time a child of it enters the map and falls by 0.5 each time one does
//! not. Parents are drawn in proportion to score − the lowest score among the elites
//! (their score-proportionate selector; not a tournament), uniformly while all scores
//! are equal. The score belongs to the elite: a child that replaces its own parent
//! starts at 0 like any new elite.

use rand::RngExt;
use rand_pcg::Pcg64;

use super::ParentSelection;
use super::uniform::Uniform;
use crate::archive::{Archive, Insertion};

/// Added to a parent's score when its child enters the map.
pub const REWARD: f64 = 1.0;
/// Added to a parent's score when its child does not.
pub const PENALTY: f64 = -0.5;

/// The scores of the map's elites, by cell.
#[derive(Debug, Clone)]
pub struct Curiosity {
    scores: Vec<f64>,
}

pub(super) fn build(cells: usize) -> Box<dyn ParentSelection> {
    Box::new(Curiosity::new(cells))
}

impl Curiosity {
    pub fn new(cells: usize) -> Curiosity {
        Curiosity {
            scores: vec![0.0; cells],
        }
    }

    /// The score of the elite in `cell` (0 for an empty cell).
    pub fn score(&self, cell: usize) -> f64 {
        self.scores[cell]
    }
}

impl ParentSelection for Curiosity {
    fn select(&mut self, archive: &Archive, rng: &mut Pcg64) -> usize {
        let lowest = archive
            .elites()
            .map(|(cell, _)| self.scores[cell])
            .fold(f64::INFINITY, f64::min);
        let total: f64 = archive
            .elites()
            .map(|(cell, _)| self.scores[cell] - lowest)
            .sum();
        if total <= 0.0 {
            return Uniform.select(archive, rng);
        }
        let mut r = rng.random_range(0.0..total);
        let mut last = None;
        for (cell, _) in archive.elites() {
            let weight = self.scores[cell] - lowest;
            if weight > 0.0 {
                if r < weight {
                    return cell;
                }
                r -= weight;
                last = Some(cell);
            }
        }
        // Rounding left r at the very end: the last cell of positive weight.
        last.expect("total > 0, so some weight is positive")
    }

    fn save(&self) -> Vec<f64> {
        self.scores.clone()
    }

    fn restore(&mut self, state: &[f64]) -> Result<(), String> {
        if state.len() != self.scores.len() {
            return Err(format!(
                "{} scores for a map of {} cells",
                state.len(),
                self.scores.len()
            ));
        }
        self.scores.copy_from_slice(state);
        Ok(())
    }

    fn observe(&mut self, parent: Option<usize>, candidate: Insertion) {
        if let Some(parent) = parent {
            self.scores[parent] += if candidate.inserted { REWARD } else { PENALTY };
        }
        if let (true, Some(cell)) = (candidate.inserted, candidate.cell) {
            self.scores[cell] = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::archive::Grid;
    use rand::SeedableRng;

    fn archive_with(cells: &[(f64, f64)]) -> Archive {
        let mut a = Archive::new(Grid {
            resolution: 5,
            turn_rate_extent: [-3.0, 3.0],
            forward_speed_extent: [-0.75, 0.75],
        });
        for &(t, f) in cells {
            assert!(a.insert(&[0.0], t, f, 1.0).inserted);
        }
        a
    }

    #[test]
    fn a_parent_gains_one_when_its_child_enters_the_map_and_loses_half_when_not() {
        let mut c = Curiosity::new(25);
        let entered = Insertion {
            cell: Some(7),
            inserted: true,
        };
        let refused = Insertion {
            cell: Some(7),
            inserted: false,
        };
        c.observe(Some(3), entered);
        c.observe(Some(3), entered);
        c.observe(Some(3), refused);
        assert_eq!(c.score(3), 2.0 * REWARD + PENALTY);
        assert_eq!(c.score(7), 0.0, "a new elite starts at 0");
        // An unstable candidate (no cell) still costs its parent.
        c.observe(
            Some(3),
            Insertion {
                cell: None,
                inserted: false,
            },
        );
        assert_eq!(c.score(3), 1.0);
        // A child that replaces its own parent starts afresh.
        c.observe(
            Some(3),
            Insertion {
                cell: Some(3),
                inserted: true,
            },
        );
        assert_eq!(c.score(3), 0.0);
        // The initial population credits no one.
        c.observe(None, entered);
        assert_eq!(c.scores.iter().filter(|s| **s != 0.0).count(), 0);
    }

    /// Frequencies in proportion to score − lowest: scores 2, 1, −1 give weights 3, 2, 0.
    #[test]
    fn parents_are_drawn_in_proportion_to_score_above_the_lowest() {
        let archive = archive_with(&[(-2.5, 0.0), (0.0, 0.0), (2.5, 0.0)]);
        let cells: Vec<usize> = archive.elites().map(|(c, _)| c).collect();
        let mut c = Curiosity::new(25);
        c.scores[cells[0]] = 2.0;
        c.scores[cells[1]] = 1.0;
        c.scores[cells[2]] = -1.0;
        let mut rng = Pcg64::seed_from_u64(1);
        let n = 50_000usize;
        let mut counts = [0usize; 3];
        for _ in 0..n {
            let pick = c.select(&archive, &mut rng);
            counts[cells.iter().position(|&x| x == pick).unwrap()] += 1;
        }
        let share = |i: usize| counts[i] as f64 / n as f64;
        assert!((share(0) - 0.6).abs() < 0.01, "{counts:?}");
        assert!((share(1) - 0.4).abs() < 0.01, "{counts:?}");
        assert_eq!(counts[2], 0, "the lowest score has weight 0");
    }

    #[test]
    fn equal_scores_draw_uniformly_and_empty_cells_never() {
        let archive = archive_with(&[(-2.5, 0.0), (0.0, 0.0), (2.5, 0.0), (0.0, 0.6)]);
        let cells: Vec<usize> = archive.elites().map(|(c, _)| c).collect();
        let mut c = Curiosity::new(25);
        // An empty cell's stale score counts for nothing.
        let empty = (0..25).find(|i| !cells.contains(i)).unwrap();
        c.scores[empty] = 100.0;
        let mut rng = Pcg64::seed_from_u64(2);
        let mut counts = [0usize; 4];
        for _ in 0..40_000 {
            let pick = c.select(&archive, &mut rng);
            counts[cells
                .iter()
                .position(|&x| x == pick)
                .expect("a filled cell")] += 1;
        }
        for k in counts {
            assert!((k as f64 / 40_000.0 - 0.25).abs() < 0.01, "{counts:?}");
        }
    }
}
