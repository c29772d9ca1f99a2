//! gaitmap's CMA-ME (`gaitmap::emitter`, the emitters a run uses) on the linear-projection
//! sphere of the CMA-ME paper (Fontaine et al. 2020), as pyribs' sphere tutorial sets it
//! up, so that `scripts/check-cma-me` can run pyribs' own CMA-ME on the same problem and
//! compare: n-D sphere shifted to x_i = 2.048, its objective scaled to [0, 100]; the two
//! measures the sums of the first and second halves of x, each coordinate beyond ±5.12
//! folded to 5.12/x_i; a 100 × 100 grid over ±5.12·n/2. The map starts with x0 = 0, then
//! E emitters (λ each, σ0) take turns until the budget. One CSV line per seed on stdout:
//! `seed,qd_score,coverage,evaluations` (QD score: the sum of the elites' objectives).
//!
//!     cargo run --release --example cma_me_sphere -- [SEEDS] [EVALUATIONS] [EMITTERS] [DIM]
//!
//! Defaults: 5 seeds (0..5), 50 000 evaluations, 5 emitters, 20 dimensions; λ is pyribs'
//! default 4 + ⌊3 ln n⌋, σ0 = 0.5, the restart rule `no-improvement` and the parents
//! `filter`, as pyribs' defaults are.

use gaitmap::archive::{Archive, Grid};
use gaitmap::controller::{Gene, GeneKind};
use gaitmap::emitter::{Batch, Outcome, Scheduler, Setup, cma_me};
use gaitmap::mutation::{MutationOperator, SomeK};
use rand::SeedableRng;
use rand_pcg::Pcg64;

const SHIFT: f64 = 5.12 * 0.4;
const FOLD: f64 = 5.12;

/// The objective in [0, 100] (100 at the optimum) and the two measures.
fn evaluate(x: &[f64]) -> (f64, [f64; 2]) {
    let n = x.len();
    let worst = (-FOLD - SHIFT).powi(2) * n as f64;
    let raw: f64 = x.iter().map(|v| (v - SHIFT).powi(2)).sum();
    let objective = (raw - worst) / (0.0 - worst) * 100.0;
    let fold = |v: f64| if v.abs() > FOLD { FOLD / v } else { v };
    let half = |part: &[f64]| part.iter().map(|&v| fold(v)).sum();
    (objective, [half(&x[..n / 2]), half(&x[n / 2..])])
}

fn run(seed: u64, evaluations: u64, emitters: usize, dim: usize) -> (f64, f64, u64) {
    let bound = FOLD * dim as f64 / 2.0;
    let mut archive = Archive::new(Grid {
        resolution: 100,
        turn_rate_extent: [-bound, bound],
        forward_speed_extent: [-bound, bound],
    });
    let layout: Vec<Gene> = (0..dim)
        .map(|i| Gene {
            name: format!("x{i}"),
            kind: GeneKind::Phase,
        })
        .collect();
    let setup = Setup {
        operator: MutationOperator::AllHard,
        sigma: 0.5,
        layout: &layout,
        cells: archive.grid().cells(),
        variation: "gaussian",
        selection: "uniform",
        line_sigma: 0.2,
        some_k: SomeK::Genes,
        cma: cma_me::Parameters::default(),
        bandit_sigmas: &[0.5],
        sigma_bounds: [0.01, 1.0],
        seed: 0,
    };
    let mut scheduler = Scheduler::new("cma-me", emitters, setup, seed).expect("CMA-ME");
    let mut rng = Pcg64::seed_from_u64(seed);
    let x0 = vec![0.0; dim];
    let (f, [b1, b2]) = evaluate(&x0);
    archive.insert(&x0, b1, b2, f);
    let mut done = 1;
    let (mut batch, mut outcomes) = (Batch::default(), Vec::new());
    while done < evaluations {
        scheduler.ask(&archive, &mut rng, &mut batch).expect("ask");
        outcomes.clear();
        for k in 0..batch.len() {
            let (f, b) = evaluate(batch.genome(k));
            outcomes.push(Outcome::insert(&mut archive, batch.genome(k), b, f, false));
        }
        done += batch.len() as u64;
        scheduler
            .tell(&archive, &batch, &outcomes, &mut rng)
            .expect("tell");
    }
    let m = archive.measures();
    (m.qd_score, m.coverage, done)
}

fn main() {
    let arg = |i: usize, default: u64| {
        std::env::args()
            .nth(i)
            .map_or(default, |a| a.parse().expect("a whole number"))
    };
    let (seeds, evaluations) = (arg(1, 5), arg(2, 50_000));
    let (emitters, dim) = (arg(3, 5) as usize, arg(4, 20) as usize);
    println!("seed,qd_score,coverage,evaluations");
    for seed in 0..seeds {
        let (qd, coverage, done) = run(seed, evaluations, emitters, dim);
        println!("{seed},{qd},{coverage},{done}");
    }
}
