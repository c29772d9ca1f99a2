//! What verifying `done.json`'s hashes costs at paper scale: writes (once) a synthetic
//! sweep folder of RUNS run folders, each with a progress.csv of ROWS rows like a real
//! run's (same columns, full-precision floats), then times hashing every file the way
//! `Done::read_valid` does (`logs::file_blake3`), on one thread and on all cores.
//!
//!     cargo run --release --example hash_cost -- DIR [RUNS] [ROWS]
//!
//! Defaults: 2880 runs × 20000 rows (the paper's sweep).

use std::io::Write;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = Path::new(args.get(1).map_or("target/hash-cost", String::as_str)).to_path_buf();
    let runs: usize = args.get(2).map_or(2880, |s| s.parse().unwrap());
    let rows: usize = args.get(3).map_or(20_000, |s| s.parse().unwrap());
    let clock = Instant::now();
    let mut bytes = 0u64;
    for run in 0..runs {
        let path = dir.join(format!("run-{run:04}/progress.csv"));
        if path.exists() {
            bytes += std::fs::metadata(&path).unwrap().len();
            continue;
        }
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        writeln!(w, "evaluation,coverage,precision,reliability,qd_score,fitness,turn_rate,forward_speed,cell,inserted,tilted,unstable").unwrap();
        let mut x = run as f64 + 0.123_456_789;
        for e in 1..=rows {
            x = (x * 1.618_033_988_749_895).fract() + 0.1;
            writeln!(
                w,
                "{e},{},{},{},{},{},{},{},{},1,0,0",
                x * 0.3,
                x * 7.0,
                x * 2.1,
                x * 17.0,
                x * 6.5,
                x - 0.5,
                x * 0.2,
                e % 25
            )
            .unwrap();
        }
        w.flush().unwrap();
        bytes += std::fs::metadata(&path).unwrap().len();
    }
    eprintln!(
        "folder: {runs} runs, {:.2} GB of progress.csv ({:.1} s to write or stat)",
        bytes as f64 / 1e9,
        clock.elapsed().as_secs_f64()
    );
    let files: Vec<_> = (0..runs)
        .map(|r| dir.join(format!("run-{r:04}/progress.csv")))
        .collect();
    for (label, threads) in [("1 thread", 1), ("all cores", 0)] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let clock = Instant::now();
        pool.install(|| {
            files.par_iter().for_each(|f| {
                gaitmap::logs::file_blake3(f).unwrap();
            });
        });
        let s = clock.elapsed().as_secs_f64();
        println!(
            "hash {label}: {s:.2} s for {:.2} GB ({:.2} GB/s), {:.2} ms per run",
            bytes as f64 / 1e9,
            bytes as f64 / 1e9 / s,
            s * 1e3 / runs as f64
        );
    }
    println!(
        "peak RSS {} KiB",
        gaitmap::provenance::peak_rss_kib().unwrap_or(0)
    );
}
