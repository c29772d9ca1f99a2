//! The paper's source of candidates (docs/experiment.md, "MAP-Elites") as an emitter: one
//! child per batch, its parents drawn by the run's parent selection
//! (`map_elites.selection`) and varied by the run's variation operator
//! (`map_elites.variation`). Its draws are the loop's before emitters: the parents, then
//! the variation's, from the run's one stream.

use rand_pcg::Pcg64;

use super::{Batch, Emitter, EmitterError, Outcome, Setup};
use crate::archive::Archive;
use crate::selection::{self, ParentSelection};
use crate::variation::{self, Variation};

pub(super) fn build(setup: &Setup) -> Result<Box<dyn Emitter>, EmitterError> {
    let variation = variation::build(
        setup.variation,
        &variation::Setup {
            operator: setup.operator,
            sigma: setup.sigma,
            layout: setup.layout,
            line_sigma: setup.line_sigma,
            some_k: setup.some_k,
        },
    )?;
    Ok(Box::new(Paper {
        selection: selection::build(setup.selection, setup.cells)?,
        parents: Vec::with_capacity(variation.parents()),
        variation,
        children: 0,
    }))
}

/// Parent selection and variation, one child at a time.
pub struct Paper {
    selection: Box<dyn ParentSelection>,
    variation: Box<dyn Variation>,
    parents: Vec<usize>,
    children: u64,
}

impl Emitter for Paper {
    fn ask(
        &mut self,
        archive: &Archive,
        rng: &mut Pcg64,
        batch: &mut Batch,
    ) -> Result<(), EmitterError> {
        self.parents.clear();
        for _ in 0..self.variation.parents() {
            self.parents.push(self.selection.select(archive, rng));
        }
        let genomes: Vec<&[f64]> = self
            .parents
            .iter()
            .map(|&cell| archive.get(cell).expect("a filled cell").genome.as_slice())
            .collect();
        let child = batch.push(Some(self.parents[0]));
        self.variation.vary(&genomes, child, rng)?;
        Ok(())
    }

    fn tell(
        &mut self,
        _archive: &Archive,
        batch: &Batch,
        outcomes: &[Outcome],
        _rng: &mut Pcg64,
    ) -> Result<(), EmitterError> {
        super::observe_batch(self.selection.as_mut(), batch, outcomes);
        self.children += outcomes.len() as u64;
        Ok(())
    }

    fn observe(&mut self, parent: Option<usize>, outcome: &Outcome) {
        self.selection.observe(parent, outcome.insertion);
    }

    fn state(&self) -> serde_json::Value {
        serde_json::json!({ "emitter": "paper", "children": self.children })
    }

    fn save(&self) -> String {
        serde_json::json!({ "children": self.children, "selection": self.selection.save() })
            .to_string()
    }

    fn restore(&mut self, saved: &str) -> Result<(), EmitterError> {
        let s: Saved = super::read_saved("paper", saved)?;
        super::restore_selection("paper", self.selection.as_mut(), &s.selection)?;
        self.children = s.children;
        Ok(())
    }
}

#[derive(serde::Deserialize)]
struct Saved {
    children: u64,
    selection: Vec<f64>,
}
