//! Evaluations that `gaitmap::cma_es` needs to reach f < 1e-8 on the 10-D sphere (from
//! x0 = 3·1, σ0 = 2) and the 10-D Rosenbrock function (from x0 = 0, σ0 = 0.5), with the
//! default λ, one run per seed, as CSV on stdout. `scripts/check-cma-es` runs the same
//! problems with the `cmaes` package and compares.
//!
//!     cargo run --release --example cma_es_bench -- [SEEDS]
//!
//! SEEDS defaults to 10 (seeds 0..SEEDS). Evaluations count whole generations up to the
//! first one with a candidate under the target; a run that has not reached it within the
//! problem's budget prints an empty `evaluations`.

use gaitmap::cma_es::CmaEs;
use nalgebra::DVector;

/// One benchmark problem, the columns of the CSV that the reference run reads back.
struct Problem {
    name: &'static str,
    f: fn(&DVector<f64>) -> f64,
    x0: f64,
    sigma0: f64,
    budget: usize,
}

const DIMENSION: usize = 10;
const TARGET: f64 = 1e-8;

fn sphere(x: &DVector<f64>) -> f64 {
    x.norm_squared()
}

fn rosenbrock(x: &DVector<f64>) -> f64 {
    (0..x.len() - 1)
        .map(|i| 100.0 * (x[i + 1] - x[i] * x[i]).powi(2) + (1.0 - x[i]).powi(2))
        .sum()
}

const PROBLEMS: [Problem; 2] = [
    Problem {
        name: "sphere",
        f: sphere,
        x0: 3.0,
        sigma0: 2.0,
        budget: 20_000,
    },
    Problem {
        name: "rosenbrock",
        f: rosenbrock,
        x0: 0.0,
        sigma0: 0.5,
        budget: 100_000,
    },
];

fn evaluations_to_target(problem: &Problem, seed: u64) -> (usize, Option<usize>) {
    let start = DVector::from_element(DIMENSION, problem.x0);
    let mut es = CmaEs::new(start, problem.sigma0, None, seed).expect("valid parameters");
    let mut evaluations = 0;
    while evaluations < problem.budget {
        let values: Vec<f64> = es.ask().iter().map(problem.f).collect();
        evaluations += values.len();
        if values.iter().any(|&v| v < TARGET) {
            return (es.lambda(), Some(evaluations));
        }
        let mut ranking: Vec<usize> = (0..values.len()).collect();
        ranking.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
        es.tell(&ranking)
            .expect("a ranking of the candidates asked");
    }
    (es.lambda(), None)
}

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .map_or(10, |s| s.parse().expect("SEEDS: a count"));
    println!("function,dimension,seed,lambda,x0,sigma0,target,budget,evaluations");
    for problem in &PROBLEMS {
        for seed in 0..seeds {
            let (lambda, evaluations) = evaluations_to_target(problem, seed);
            let evaluations = evaluations.map_or(String::new(), |e| e.to_string());
            println!(
                "{},{DIMENSION},{seed},{lambda},{},{},{TARGET:e},{},{evaluations}",
                problem.name, problem.x0, problem.sigma0, problem.budget
            );
        }
    }
}
