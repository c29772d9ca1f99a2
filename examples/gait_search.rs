//! The small random search that found the walking and turning gaits stored under
//! tests/data/genomes/: `cargo run --release --example gait_search -- 400`. Each random
//! genome is evaluated twice from the initial pose; the second evaluation is scored.
use gaitmap::evaluation::{EvaluationConfig, Evaluator, evaluate_repeatedly};
use gaitmap::morphology::{ROBOT_NAMES, robot, to_mjcf};
use gaitmap::sim::Model;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use std::sync::Arc;
fn main() {
    let n: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    std::fs::create_dir_all("tests/data/genomes").unwrap();
    for name in ROBOT_NAMES {
        let r = robot(name).unwrap();
        let m = Arc::new(Model::from_xml(name, &to_mjcf(&r)).unwrap());
        let mut e = Evaluator::new(
            &r,
            m,
            EvaluationConfig::default(),
            Default::default(),
            Default::default(),
        )
        .unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        let layout = gaitmap::controller::genome_layout(&r);
        let normal = Normal::new(0.0, 1.0).unwrap();
        let mut best_f = (f64::MIN, vec![], None);
        let mut best_t = (f64::MIN, vec![], None);
        for _ in 0..n {
            let g: Vec<f64> = layout
                .iter()
                .map(|gene| {
                    let x = gene.kind.neutral() + normal.sample(&mut rng);
                    if gene.kind.is_bounded() {
                        x.clamp(-1.0, 1.0)
                    } else {
                        x
                    }
                })
                .collect();
            let (res, _) = evaluate_repeatedly(&mut e, &g, 2).unwrap();
            if res.iter().any(|x| x.tilted || x.unstable) {
                continue;
            }
            let b = res[1].behaviour;
            let fwd = b.forward_speed - 0.2 * b.turn_rate.abs();
            if fwd > best_f.0 {
                best_f = (fwd, g.clone(), Some(b));
            }
            if b.turn_rate.abs() > best_t.0 {
                best_t = (b.turn_rate.abs(), g.clone(), Some(b));
            }
        }
        for (kind, best) in [("forward", &best_f), ("turn", &best_t)] {
            let b = best.2.unwrap();
            println!(
                "{name} {kind}: turn_rate={:.3} forward_speed={:.3} se_r={:.4} fitness={:.2}",
                b.turn_rate, b.forward_speed, b.se_r, b.fitness
            );
            std::fs::write(
                format!("tests/data/genomes/{name}-{kind}.json"),
                serde_json::to_string(&best.1).unwrap(),
            )
            .unwrap();
        }
    }
}
