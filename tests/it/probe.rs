//! `gaitmap probe`: the envelope and reach it reports agree with the elites of the same
//! runs made by hand, and bad input gets a one-line error.

use gaitmap::archive::cell_index;
use gaitmap::config::RunSettings;
use gaitmap::evaluation::Evaluator;
use gaitmap::identity::{RunSpec, derive_seed};
use gaitmap::mutation::MutationOperator;
use gaitmap::probe::{ProbeOptions, probe};
use gaitmap::run::{compile_robot, map_elites};

use crate::common;
use common::gaitmap;

#[test]
fn the_report_summarises_the_elites_of_its_runs() {
    let (robot, model) = compile_robot("robot3").unwrap();
    let settings = RunSettings::default();
    let options = ProbeOptions {
        runs: 2,
        evaluations: 150,
        resolution: 20,
        threads: 2,
        // The sensitivity figures have their own test; two elites keep this one short.
        noise_elites: 2,
        noise_repeats: 2,
        ..Default::default()
    };
    let report = probe(&robot, model.clone(), &settings, &options, &|_| {}).unwrap();

    // The same runs by hand: the probe's seeds, its fine grid over twice the extents.
    let mut fine = settings.clone();
    fine.map_elites.evaluations = 150;
    fine.map_elites.turn_rate_extent = [-6.0, 6.0];
    fine.map_elites.forward_speed_extent = [-1.5, 1.5];
    let mut elites = Vec::new();
    let mut cells_per_run = Vec::new();
    let mut initial_cells = Vec::new();
    for run in 0..2 {
        let spec = RunSpec {
            robot: "robot3".into(),
            robot_hash: robot.source.hash.clone(),
            resolution: 20,
            sigma: 0.4,
            mutation: MutationOperator::AllHard,
            factors: Default::default(),
            run,
            seed: derive_seed(2024, &format!("probe/robot3/run={run}")),
            engine: gaitmap::sim::engine::tag(),
        };
        let mut ev = Evaluator::new(
            &robot,
            model.clone(),
            fine.evaluation,
            fine.behaviour.behaviour_config(&fine.evaluation),
            fine.controller.phase_unit,
        )
        .unwrap();
        let mut initial = Vec::new();
        let out = map_elites(&spec, &fine, &robot, &mut ev, |step| {
            if step.evaluation <= 100 && !step.result.unstable {
                let b = &step.result.behaviour;
                initial.push((
                    cell_index(b.turn_rate, [-3.0, 3.0], 5).unwrap(),
                    cell_index(b.forward_speed, [-0.75, 0.75], 5).unwrap(),
                ));
            }
            Ok(())
        })
        .unwrap();
        initial.sort();
        initial.dedup();
        initial_cells.push(initial);
        assert_eq!(report.runs[run as usize].seed, spec.seed);
        assert_eq!(report.runs[run as usize].elites, out.archive.filled());
        let mine: Vec<(f64, f64)> = out
            .archive
            .elites()
            .map(|(_, e)| (e.turn_rate, e.forward_speed))
            .collect();
        let mut cells: Vec<(usize, usize)> = mine
            .iter()
            .map(|&(t, f)| {
                (
                    cell_index(t, [-3.0, 3.0], 5).unwrap(),
                    cell_index(f, [-0.75, 0.75], 5).unwrap(),
                )
            })
            .collect();
        cells.sort();
        cells.dedup();
        cells_per_run.push(cells);
        elites.extend(mine);
    }
    let min_t = elites.iter().map(|e| e.0).fold(f64::INFINITY, f64::min);
    let max_f = elites.iter().map(|e| e.1).fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(report.turn_rate.min, min_t);
    assert_eq!(report.forward_speed.max, max_f);
    let mut union: Vec<(usize, usize)> = cells_per_run.concat();
    union.sort();
    union.dedup();
    let r5 = report.reach.iter().find(|r| r.resolution == 5).unwrap();
    assert_eq!(r5.union, union.len() as f64 / 25.0);
    let median = (cells_per_run[0].len() + cells_per_run[1].len()) as f64 / 2.0 / 25.0;
    assert_eq!(r5.median_run, median);
    // The initial population's reach: the cells of its first 100 evaluations.
    let i5 = report
        .initial_reach
        .iter()
        .find(|r| r.resolution == 5)
        .unwrap();
    let median = (initial_cells[0].len() + initial_cells[1].len()) as f64 / 2.0 / 25.0;
    assert_eq!(i5.median_run, median);
    assert!(i5.union <= r5.union && i5.union > 0.0);
    // The suggested extents hold the envelope.
    let [tlo, thi] = report.suggested_turn_rate_extent;
    let [flo, fhi] = report.suggested_forward_speed_extent;
    assert!(tlo <= report.turn_rate.min && report.turn_rate.max <= thi && tlo == -thi);
    assert!(flo <= report.forward_speed.min && report.forward_speed.max <= fhi);
    assert_eq!(report.tilted_stops, 0);
}

#[test]
fn sensitivity_separates_noise_from_mutation_steps() {
    use MutationOperator::{AllHard, SomeHard};
    let (robot, model) = compile_robot("robot3").unwrap();
    let options = ProbeOptions {
        runs: 1,
        evaluations: 200,
        resolution: 20,
        noise_elites: 3,
        noise_repeats: 3,
        step_sigmas: vec![0.005, 0.8],
        step_mutations: vec![AllHard, SomeHard],
        ..Default::default()
    };
    let report = probe(&robot, model, &RunSettings::default(), &options, &|_| {}).unwrap();
    let s = report.sensitivity.expect("elites to re-evaluate");
    assert_eq!((s.elites, s.repeats), (3, 3));
    assert!(s.noise_turn_rate.is_finite() && s.noise_turn_rate >= 0.0);
    assert!(s.noise_forward_speed.is_finite() && s.noise_forward_speed >= 0.0);
    // Each re-evaluation starts from the state another elite left, so the same gait's
    // fitness differs between them (were they all from one state, the sd would be 0).
    assert!(
        s.noise_fitness > 0.0 && s.noise_fitness.is_finite(),
        "{s:?}"
    );
    assert!(s.fitness_excess.is_finite(), "{s:?}");
    // Operators outermost: all-hard at 0.005 and 0.8, then some-hard at both.
    let plan: Vec<_> = s.steps.iter().map(|m| (m.mutation, m.sigma)).collect();
    assert_eq!(
        plan,
        [
            (AllHard, 0.005),
            (AllHard, 0.8),
            (SomeHard, 0.005),
            (SomeHard, 0.8)
        ]
    );
    let (tiny, big) = (&s.steps[0], &s.steps[1]);
    // A σ of 0.8 scrambles a gait; σ 0.005 barely moves it (a few noise widths at most).
    assert!(
        big.forward_speed > 5.0 * tiny.forward_speed,
        "{big:?} vs {tiny:?}"
    );
    assert!(big.turn_rate > tiny.turn_rate, "{big:?} vs {tiny:?}");
    // Mutating every gene by 0.8 moves a gait further than mutating about one.
    let some_big = &s.steps[3];
    assert!(
        big.forward_speed > some_big.forward_speed,
        "{big:?} vs {some_big:?}"
    );
    // The shares of mutants leaving their cell: one per map resolution, and the scrambled
    // gaits leave their 9 × 9 cell more often than the barely moved ones (which, a few
    // noise widths from the mean, stay in it almost always).
    for step in &s.steps {
        let at: Vec<u32> = step.leaves_cell.iter().map(|c| c.resolution).collect();
        assert_eq!(at, [5, 7, 9]);
        assert!(
            step.leaves_cell
                .iter()
                .all(|c| (0.0..=1.0).contains(&c.share))
        );
    }
    assert!(big.leaves_cell[2].share > 0.5, "{big:?}");
    assert!(tiny.leaves_cell[2].share < 0.5, "{tiny:?}");
    // No elites to re-evaluate: no figures rather than made-up ones.
    let (robot, model) = compile_robot("robot2").unwrap();
    let none = ProbeOptions {
        noise_elites: 0,
        evaluations: 110,
        runs: 1,
        ..options
    };
    let report = probe(&robot, model, &RunSettings::default(), &none, &|_| {}).unwrap();
    assert!(report.sensitivity.is_none());
}

#[test]
fn the_command_prints_json_and_text() {
    let out = gaitmap(&[
        "probe",
        "--robot",
        "robot2",
        "--runs",
        "1",
        "--evaluations",
        "110",
        "--noise-elites",
        "1",
        "--noise-repeats",
        "2",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["robot"], "robot2");
    assert_eq!(v["runs"][0]["evaluations"], 110);
    assert_eq!(v["reach"].as_array().unwrap().len(), 3);
    assert_eq!(v["initial_reach"].as_array().unwrap().len(), 3);
    assert_eq!(v["sensitivity"]["steps"].as_array().unwrap().len(), 3);
    let out = gaitmap(&[
        "probe",
        "--robot",
        "robot2",
        "--runs",
        "1",
        "--evaluations",
        "110",
        "--noise-elites",
        "1",
        "--noise-repeats",
        "2",
        "--step-mutations",
        "all-hard,some-soft",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for needle in [
        "turn rate",
        "forward speed",
        "map cells reached at 5×5",
        "tilt rule",
        "extents that would fit",
        "map cells the 100 initial genomes reach at 9×9",
        "descriptor noise (sd over 2 re-evaluations",
        "fitness noise: sd ",
        "one all-hard mutation at σ 0.2: median |Δb_T|",
        "to another cell: ",
        "one some-soft mutation at σ 0.8: median |Δb_T|",
    ] {
        assert!(text.contains(needle), "{needle} missing from:\n{text}");
    }
}

#[test]
fn bad_input_gets_one_line() {
    for (args, needle) in [
        (vec!["probe", "--robot", "robot9"], "unknown robot"),
        (vec!["probe", "--robot", "robot2", "--sigma", "-1"], "sigma"),
        (vec!["probe", "--robot", "robot2", "--runs", "0"], "runs"),
        (
            vec!["probe", "--robot", "robot2", "--mutation", "all-firm"],
            "all-firm",
        ),
        (
            vec![
                "probe",
                "--robot",
                "robot2",
                "--step-mutations",
                "all-hard,some-firm",
            ],
            "some-firm",
        ),
        (
            vec!["probe", "--robot", "robot2", "--step-sigmas", "0.2,-0.1"],
            "sigma",
        ),
    ] {
        let out = gaitmap(&args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(
            err.trim().lines().filter(|l| !l.trim().is_empty()).count() <= 3,
            "{args:?}: {err}"
        );
    }
}
