//! What a sweep costs before it runs: physics steps and core-hours at measured
//! single-core rates. Used by `--dry-run`; `gaitmap bench` measures the rates.

use crate::config::{Config, ConfigError, RunSettings};
use crate::identity::RunSpec;

/// Physics steps per second of one core, per robot: robot3's single-thread pipeline rate
/// of `gaitmap bench` (release build) on the 2-core development machine in a quiet hour,
/// and the other robots at their raw rates relative to robot3's, the mean of two
/// measurements with the calibrated robots (1.224 / 1 / 0.859 / 0.785; docs/performance.md).
/// Used by `--dry-run` to project core-hours; `gaitmap bench` measures them on your
/// machine.
pub const MEASURED_STEPS_PER_S: [(&str, f64); 4] = [
    ("robot2", 93_800.0),
    ("robot3", 76_600.0),
    ("robot4", 65_800.0),
    ("robot5", 60_100.0),
];

/// How much faster the second engine (MuJoCo 4.2.0) runs the pipeline per core than the
/// default: 1.74 on robot3 and 1.75 on robot5, measured side by side by
/// `scripts/bench-engines` (docs/engines.md, "Speed").
pub const SECOND_ENGINE_SPEEDUP: f64 = 1.74;

/// One core's projected rate for `robot` on this build's engine.
pub(crate) fn steps_per_s(robot: &str) -> f64 {
    let default_engine = MEASURED_STEPS_PER_S
        .iter()
        .find(|(r, _)| *r == robot)
        .map_or(45_000.0, |(_, s)| *s);
    if gaitmap_mujoco::engine::MODERN {
        default_engine * SECOND_ENGINE_SPEEDUP
    } else {
        default_engine
    }
}

/// What `--dry-run` prints: the runs and the projected cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Projection {
    pub runs: usize,
    /// Wide enough that no plan a configuration allows can wrap.
    pub evaluations: u128,
    pub physics_steps: u128,
    pub core_hours: f64,
}
/// Projected cost of `runs` at the full budget (early stops only make it cheaper), each
/// robot at its own time step, each run with its own `settings` (`sweep::run_settings`,
/// one per run: a setting factor such as `map_elites.evaluations` or
/// `evaluation.evaluation_periods` changes its cost).
pub fn projection(
    config: &Config,
    runs: &[RunSpec],
    settings: &[RunSettings],
) -> Result<Projection, ConfigError> {
    let mut timestep = std::collections::BTreeMap::new();
    for reference in &config.sweep.robots {
        let Ok(robot) = crate::morphology::load(reference) else {
            continue;
        };
        // Compiled and checked (docs/experiment.md, "Robots") as the sweep would, so that a
        // dry run refuses what the sweep would refuse; cheap (one 10 s stand), and a model
        // of one's own MJCF holds its time step.
        let dt = crate::model::compile(&robot)
            .map_err(|e| ConfigError::Invalid(e.to_string()))?
            .timestep_s();
        timestep.insert(robot.name, dt);
    }
    let (mut evaluations, mut steps, mut seconds) = (0u128, 0u128, 0.0);
    for (r, run_settings) in runs.iter().zip(settings) {
        let dt = timestep.get(&r.robot).copied().unwrap_or(1.0 / 128.0);
        let per_evaluation = run_settings
            .evaluation
            .steps_per_evaluation(dt)
            .map_err(|e| ConfigError::Invalid(format!("{}: {e}", r.robot)))?;
        let budget = u128::from(run_settings.map_elites.evaluations);
        let run_steps = budget * u128::from(per_evaluation);
        evaluations += budget;
        steps += run_steps;
        seconds += run_steps as f64 / steps_per_s(&r.robot);
    }
    Ok(Projection {
        runs: runs.len(),
        evaluations,
        physics_steps: steps,
        core_hours: seconds / 3600.0,
    })
}

/// "4.2 min", "3.1 h", "12.0 days".
pub fn duration(seconds: f64) -> String {
    if seconds < 3600.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 3.0 * 86_400.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1} days", seconds / 86_400.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{Preset, plan, run_settings};

    #[test]
    fn paper_projection_counts_steps() {
        let c = Preset::Paper.config();
        let runs = plan(&c);
        let p = projection(&c, &runs, &run_settings(&c, &runs)).unwrap();
        assert_eq!(p.runs, 2880);
        assert_eq!(p.evaluations, 2880 * 20_000);
        assert_eq!(p.physics_steps, 2880 * 20_000 * 640);
    }

    /// A factor over the budget or the evaluation's length costs each run its own.
    #[test]
    fn setting_factors_cost_each_run_its_own_settings() {
        let text = r#"
[sweep]
robots = ["robot2"]
sigmas = [0.2]
resolutions = [5]
mutations = ["all-hard"]
runs = 3

[sweep.factors]
"map_elites.evaluations" = [100, 300]
"evaluation.evaluation_periods" = [3, 6]
"#;
        let c = Config::from_toml(text, std::path::Path::new("t.toml")).unwrap();
        let runs = plan(&c);
        assert_eq!(runs.len(), 12);
        let p = projection(&c, &runs, &run_settings(&c, &runs)).unwrap();
        assert_eq!(p.evaluations, 6 * 100 + 6 * 300);
        let steps = |periods: u64| {
            let mut e = c.evaluation;
            e.evaluation_periods = periods as _;
            e.steps_per_evaluation(1.0 / 128.0).unwrap()
        };
        assert_eq!(
            p.physics_steps,
            u128::from(3 * (100 + 300) * (steps(3) + steps(6))),
            "every combination at its own budget and length"
        );
    }
}
