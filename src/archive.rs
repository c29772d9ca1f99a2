//! The MAP-Elites map of docs/experiment.md, "MAP-Elites": a fixed r × r grid over (turn
//! rate, forward speed), one elite per cell, and the measures of a map (precision,
//! coverage, reliability, QD-score). Fixed size: it never grows after construction beyond
//! one genome per cell. It does not evaluate or mutate.

use serde::{Deserialize, Serialize};

/// The grid's extents and resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub resolution: usize,
    /// [lo, hi] of b_T, rad/s.
    pub turn_rate_extent: [f64; 2],
    /// [lo, hi] of b_F, m/s.
    pub forward_speed_extent: [f64; 2],
}

/// ⌊(b − lo)/(hi − lo)·r⌋, with descriptors outside [lo, hi) sent to the edge cell
/// (docs/experiment.md, "MAP-Elites"). `hi` itself belongs to the last cell. NaN has no cell.
pub fn cell_index(b: f64, [lo, hi]: [f64; 2], r: usize) -> Option<usize> {
    if b.is_nan() || r == 0 {
        return None;
    }
    let x = ((b - lo) / (hi - lo) * r as f64).floor();
    Some(if x <= 0.0 {
        0
    } else {
        // `as` saturates for +∞.
        (x as usize).min(r - 1)
    })
}

impl Grid {
    pub fn cells(&self) -> usize {
        self.resolution * self.resolution
    }

    /// Flat cell index `turn_index · r + forward_index`, or None for NaN descriptors.
    pub fn cell(&self, turn_rate: f64, forward_speed: f64) -> Option<usize> {
        let r = self.resolution;
        let t = cell_index(turn_rate, self.turn_rate_extent, r)?;
        let f = cell_index(forward_speed, self.forward_speed_extent, r)?;
        Some(t * r + f)
    }

    /// (turn index, forward index) of a flat cell index.
    pub(crate) fn coordinates(&self, cell: usize) -> (usize, usize) {
        (cell / self.resolution, cell % self.resolution)
    }
}

/// The best genome found for one cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Elite {
    pub genome: Vec<f64>,
    pub turn_rate: f64,
    pub forward_speed: f64,
    pub fitness: f64,
}

/// The measures of docs/experiment.md, "MAP-Elites" for one map, with m(x) the elite's
/// fitness or 0: their one definition. A row that logs a map carries this struct
/// (`progress.csv`'s rows, the map after some evaluation in the statistics and the report);
/// `summary.csv` and `done.json` spell the final ones in their own column order, each
/// converted in one place ([`crate::logs::Done::new`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Measures {
    /// C = n / N, with n the filled cells and N all cells.
    #[serde(serialize_with = "crate::spelling::float")]
    pub coverage: f64,
    /// P = QD-score / n, 0 for an empty map.
    #[serde(serialize_with = "crate::spelling::float")]
    pub precision: f64,
    /// G = QD-score / N = P·C.
    #[serde(serialize_with = "crate::spelling::float")]
    pub reliability: f64,
    /// Σ m(x) over all cells.
    #[serde(serialize_with = "crate::spelling::float")]
    pub qd_score: f64,
}

impl Measures {
    /// Every measure is a finite number.
    pub fn is_finite(&self) -> bool {
        [
            self.coverage,
            self.precision,
            self.reliability,
            self.qd_score,
        ]
        .iter()
        .all(|v| v.is_finite())
    }
}

/// What [`Archive::insert`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Insertion {
    /// The candidate's cell (None for NaN descriptors).
    pub cell: Option<usize>,
    /// The candidate is now the cell's elite.
    pub inserted: bool,
}

/// The grid of elites.
#[derive(Debug, Clone)]
pub struct Archive {
    grid: Grid,
    cells: Vec<Option<Elite>>,
    filled: usize,
}

impl Archive {
    pub fn new(grid: Grid) -> Archive {
        Archive {
            grid,
            cells: vec![None; grid.cells()],
            filled: 0,
        }
    }

    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    pub fn filled(&self) -> usize {
        self.filled
    }

    pub fn is_empty(&self) -> bool {
        self.filled == 0
    }

    pub fn get(&self, cell: usize) -> Option<&Elite> {
        self.cells.get(cell).and_then(Option::as_ref)
    }

    /// Filled cells in index order.
    pub fn elites(&self) -> impl Iterator<Item = (usize, &Elite)> {
        self.cells
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.as_ref().map(|e| (i, e)))
    }

    /// The `index`-th filled cell in index order (for picking an elite uniformly).
    pub(crate) fn nth_cell(&self, index: usize) -> Option<usize> {
        self.elites().nth(index).map(|(cell, _)| cell)
    }

    /// The elite of the `index`-th filled cell in index order.
    pub(crate) fn nth_elite(&self, index: usize) -> Option<&Elite> {
        self.elites().nth(index).map(|(_, e)| e)
    }

    /// Offers a candidate to its cell: it becomes the elite when the cell is empty or its
    /// fitness is strictly higher than the incumbent's (ties keep the incumbent). NaN
    /// fitness or descriptors are never inserted. The cell's genome buffer is reused.
    pub fn insert(
        &mut self,
        genome: &[f64],
        turn_rate: f64,
        forward_speed: f64,
        fitness: f64,
    ) -> Insertion {
        let cell = self.grid.cell(turn_rate, forward_speed);
        let Some(index) = cell else {
            return Insertion {
                cell,
                inserted: false,
            };
        };
        if fitness.is_nan() {
            return Insertion {
                cell,
                inserted: false,
            };
        }
        let inserted = match &mut self.cells[index] {
            Some(e) if e.fitness >= fitness => false,
            Some(e) => {
                e.genome.clear();
                e.genome.extend_from_slice(genome);
                e.turn_rate = turn_rate;
                e.forward_speed = forward_speed;
                e.fitness = fitness;
                true
            }
            slot @ None => {
                *slot = Some(Elite {
                    genome: genome.to_vec(),
                    turn_rate,
                    forward_speed,
                    fitness,
                });
                self.filled += 1;
                true
            }
        };
        Insertion { cell, inserted }
    }

    /// Precision, coverage, reliability and QD-score, summed in cell order (so the value
    /// is exact and independent of insertion history).
    pub fn measures(&self) -> Measures {
        let qd_score: f64 = self.elites().map(|(_, e)| e.fitness).sum();
        let n = self.filled;
        let total = self.grid.cells() as f64;
        Measures {
            precision: if n == 0 { 0.0 } else { qd_score / n as f64 },
            coverage: n as f64 / total,
            reliability: qd_score / total,
            qd_score,
        }
    }

    /// The highest fitness in the map (0 when empty).
    pub fn max_fitness(&self) -> f64 {
        self.elites().map(|(_, e)| e.fitness).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn grid(r: usize) -> Grid {
        Grid {
            resolution: r,
            turn_rate_extent: [-3.0, 3.0],
            forward_speed_extent: [-0.75, 0.75],
        }
    }

    #[test]
    fn cell_index_follows_the_formula() {
        let e = [-3.0, 3.0];
        assert_eq!(cell_index(-3.0, e, 5), Some(0));
        assert_eq!(cell_index(-1.81, e, 5), Some(0));
        assert_eq!(cell_index(-1.79, e, 5), Some(1));
        assert_eq!(cell_index(0.0, e, 5), Some(2));
        assert_eq!(cell_index(1.79, e, 5), Some(3));
        assert_eq!(cell_index(1.81, e, 5), Some(4));
        assert_eq!(cell_index(2.999, e, 5), Some(4));
        // The upper edge and beyond go to the last cell, below the lower edge to the first.
        assert_eq!(cell_index(3.0, e, 5), Some(4));
        assert_eq!(cell_index(7.0, e, 5), Some(4));
        assert_eq!(cell_index(f64::INFINITY, e, 5), Some(4));
        assert_eq!(cell_index(-3.5, e, 5), Some(0));
        assert_eq!(cell_index(f64::NEG_INFINITY, e, 5), Some(0));
        assert_eq!(cell_index(f64::NAN, e, 5), None);
        assert_eq!(cell_index(0.123, e, 1), Some(0));
        // r = 9 over [−0.75, 0.75]: width 1/6 m/s.
        let f = [-0.75, 0.75];
        assert_eq!(cell_index(0.0, f, 9), Some(4));
        assert_eq!(cell_index(0.75 - 1.0 / 6.0 + 1e-9, f, 9), Some(8));
        assert_eq!(cell_index(0.75 - 1.0 / 6.0 - 1e-9, f, 9), Some(7));
    }

    #[test]
    fn flat_index_is_turn_major() {
        let g = grid(5);
        assert_eq!(g.cell(-3.0, -0.75), Some(0));
        assert_eq!(g.cell(-3.0, 0.75), Some(4));
        assert_eq!(g.cell(3.0, -0.75), Some(20));
        assert_eq!(g.cell(10.0, 10.0), Some(24));
        assert_eq!(g.cell(0.0, 0.0), Some(12));
        assert_eq!(g.coordinates(13), (2, 3));
        assert_eq!(g.cell(f64::NAN, 0.0), None);
    }

    #[test]
    fn insertion_keeps_the_best() {
        let mut a = Archive::new(grid(5));
        let ins = a.insert(&[1.0], 0.0, 0.0, 2.0);
        assert_eq!(
            ins,
            Insertion {
                cell: Some(12),
                inserted: true
            }
        );
        assert!(!a.insert(&[2.0], 0.1, 0.01, 1.5).inserted);
        assert!(
            !a.insert(&[3.0], 0.1, 0.01, 2.0).inserted,
            "ties keep the incumbent"
        );
        assert_eq!(a.get(12).unwrap().genome, vec![1.0]);
        assert!(a.insert(&[4.0], 0.2, 0.02, 2.5).inserted);
        let e = a.get(12).unwrap();
        assert_eq!(
            (e.genome.as_slice(), e.fitness, e.turn_rate),
            (&[4.0][..], 2.5, 0.2)
        );
        assert_eq!(a.filled(), 1);
        assert!(!a.insert(&[5.0], 0.0, 0.0, f64::NAN).inserted);
        assert!(!a.insert(&[5.0], f64::NAN, 0.0, 9.0).inserted);
        assert_eq!(a.filled(), 1);
    }

    #[test]
    fn measures_of_a_hand_made_archive() {
        let mut a = Archive::new(grid(5));
        let m = a.measures();
        assert_eq!(
            (m.precision, m.coverage, m.reliability, m.qd_score),
            (0.0, 0.0, 0.0, 0.0)
        );
        // Three cells with fitness 1, 2 and 4.5 (and a worse candidate that loses).
        a.insert(&[0.0], -3.0, -0.75, 1.0);
        a.insert(&[0.0], 0.0, 0.0, 2.0);
        a.insert(&[0.0], 0.0, 0.0, 0.5);
        a.insert(&[0.0], 3.0, 0.75, 4.5);
        let m = a.measures();
        assert_eq!(a.filled(), 3);
        assert_abs_diff_eq!(m.qd_score, 7.5);
        assert_abs_diff_eq!(m.precision, 2.5);
        assert_abs_diff_eq!(m.coverage, 3.0 / 25.0);
        assert_abs_diff_eq!(m.reliability, 7.5 / 25.0);
        assert_abs_diff_eq!(m.reliability, m.precision * m.coverage, epsilon = 1e-15);
        assert_eq!(a.max_fitness(), 4.5);
        let cells: Vec<usize> = a.elites().map(|(c, _)| c).collect();
        assert_eq!(cells, vec![0, 12, 24]);
        assert_eq!(a.nth_elite(2).unwrap().fitness, 4.5);
        assert_eq!(a.nth_cell(1), Some(12));
    }
}
