//! A synthetic, finished sweep folder of the paper's preset that `gaitmap merge` accepts:
//! every run of the plan gets a progress.csv of ROWS rows (the columns and float
//! precision of a real run's), an archive.csv filling a share of its map, a meta.json and
//! a sealed done.json with the files' sizes and hashes, written by the library's own
//! `Done::write`; plus the sweep.toml a sweep writes. No physics runs, so the folder
//! costs minutes to write, not the paper's core-months. For measuring merge at paper
//! scale (docs/performance.md, "Verifying and merging at paper scale").
//!
//!     cargo run --release --example paper_folder -- DIR [ROWS]
//!
//! ROWS defaults to the paper's 20 000 evaluations per run; the budget in the settings
//! stays the preset's, so the folder is the paper's sweep whatever ROWS is.

use std::io::Write;
use std::path::Path;
use std::time::{Instant, SystemTime};

use gaitmap::identity::StopReason;
use gaitmap::logs::{self, Done};
use gaitmap::sweep::{Preset, plan, run_dir};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = Path::new(args.get(1).map_or("target/paper-folder", String::as_str)).to_path_buf();
    let config = Preset::Paper.config();
    let settings = config.run_settings();
    let rows: u64 = args
        .get(2)
        .map_or(settings.map_elites.evaluations, |s| s.parse().unwrap());
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        out.join("sweep.toml"),
        gaitmap::sweep::sweep_file_text(&config),
    )
    .unwrap();
    let clock = Instant::now();
    let runs = plan(&config);
    for (i, spec) in runs.iter().enumerate() {
        let dir = run_dir(&out, spec);
        std::fs::create_dir_all(&dir).unwrap();
        // Deterministic, run-dependent values in (0.1, 1.1).
        let mut x = i as f64 + 0.123_456_789;
        let mut next = || {
            x = (x * 1.618_033_988_749_895).fract() + 0.1;
            x
        };
        let cells = spec.resolution * spec.resolution;
        let mut w =
            std::io::BufWriter::new(std::fs::File::create(dir.join(logs::PROGRESS_FILE)).unwrap());
        writeln!(w, "evaluation,coverage,precision,reliability,qd_score,fitness,turn_rate,forward_speed,cell,inserted,tilted,unstable").unwrap();
        let (mut coverage, mut precision) = (0.0, 0.0);
        for e in 1..=rows {
            let v = next();
            coverage = (e as f64 / rows as f64).sqrt() * 0.6;
            precision = 3.0 + v;
            writeln!(
                w,
                "{e},{coverage},{precision},{},{},{},{},{},{},1,0,0",
                coverage * precision,
                coverage * precision * f64::from(cells),
                v * 6.5,
                v - 0.5,
                v * 0.2,
                e % u64::from(cells)
            )
            .unwrap();
        }
        w.flush().unwrap();
        drop(w);
        let filled = ((coverage * f64::from(cells)).round() as u32).max(1);
        let mut archive =
            String::from("cell,turn_index,forward_index,turn_rate,forward_speed,fitness,g0,g1\n");
        for k in 0..filled {
            let r = spec.resolution;
            let (t, f) = (k / r, k % r);
            archive += &format!(
                "{k},{t},{f},{},{},{},0.1,0.2\n",
                -3.0 + 6.0 * (f64::from(t) + 0.5) / f64::from(r),
                -0.75 + 1.5 * (f64::from(f) + 0.5) / f64::from(r),
                precision
            );
        }
        std::fs::write(dir.join(logs::ARCHIVE_FILE), archive).unwrap();
        let now = SystemTime::now();
        let robot = gaitmap::morphology::load(&spec.robot).expect("a built-in robot");
        logs::write_meta(&dir, spec, &settings, &robot.source, now, now).unwrap();
        let names = [logs::PROGRESS_FILE, logs::ARCHIVE_FILE, logs::META_FILE];
        let done = Done {
            schema_version: Some(gaitmap::schema::SCHEMA_VERSION),
            run: spec.clone(),
            settings: settings.clone(),
            evaluations: settings.map_elites.evaluations,
            stop_reason: StopReason::Budget,
            precision,
            coverage: f64::from(filled) / f64::from(cells),
            reliability: precision * f64::from(filled) / f64::from(cells),
            qd_score: precision * f64::from(filled),
            max_fitness: precision * 1.5,
            unstable_evaluations: 0,
            physics_steps: 0,
            wall_s: 1.0,
            file_bytes: names.map(|n| std::fs::metadata(dir.join(n)).unwrap().len()),
            file_blake3: Some(names.map(|n| logs::file_blake3(&dir.join(n)).unwrap())),
            emitters_blake3: None,
            marker_blake3: None,
        };
        done.write(&dir).unwrap();
    }
    eprintln!(
        "{}: {} run folders × {rows} progress rows in {:.0} s",
        out.display(),
        runs.len(),
        clock.elapsed().as_secs_f64()
    );
}
