//! The paper's parent selection (docs/experiment.md, "MAP-Elites"): one filled cell, every
//! one equally likely (one draw of an index among the filled cells, in cell order).

use rand::RngExt;
use rand_pcg::Pcg64;

use super::ParentSelection;
use crate::archive::Archive;

/// Uniform over the filled cells.
#[derive(Debug, Clone, Copy, Default)]
pub struct Uniform;

pub(super) fn build(_cells: usize) -> Box<dyn ParentSelection> {
    Box::new(Uniform)
}

impl ParentSelection for Uniform {
    fn select(&mut self, archive: &Archive, rng: &mut Pcg64) -> usize {
        let pick = rng.random_range(0..archive.filled());
        archive.nth_cell(pick).expect("pick < filled cells")
    }
}
