//! The cost of one engine step of a scene, for profiling: builds the scene's world, takes
//! `warm` steps, then times `steps` more and prints the time per step (a benchmark's medians
//! are in `cargo bench --bench engine`; this is for counting instructions, which do not drift
//! with the machine's load).
//!
//! `cargo run --release --example step_cost -- scenes/psv_irregular_seas.json 200 2000`
//!
//! Instructions per step, one thread: run it under callgrind with `steps` = N and 3N and
//! divide the difference of the totals by 2N, e.g.
//! `RAYON_NUM_THREADS=1 valgrind --tool=callgrind target/release/examples/step_cost
//! scenes/psv_regular_waves.json 100 100` and `… 100 300`. `--portable` takes the wave loads'
//! portable four-lane arithmetic instead of AVX (the same results). The stepping thread joins
//! the pool as the binary's does (`sim::join_thread_pool`), but not with one thread in all: the
//! one-thread counts are taken as before, a hand-over to the pool's one thread included.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let portable = args.iter().any(|a| a == "--portable");
    args.retain(|a| a != "--portable");
    let usage = "usage: step_cost SCENE [WARM_STEPS] [STEPS] [--portable]";
    let count = |i: usize, default: usize| match args.get(i) {
        None => Some(default),
        Some(a) => a.parse::<usize>().ok().filter(|&n| n <= 100_000_000),
    };
    let (Some(path), Some(warm), Some(steps)) = (
        args.first().map(PathBuf::from),
        count(1, 200),
        count(2, 2000),
    ) else {
        eprintln!("{usage}\n(step counts: whole numbers up to 1e8)");
        return ExitCode::from(2);
    };
    if steps == 0 {
        eprintln!("{usage}\n(STEPS must be at least 1)");
        return ExitCode::from(2);
    }
    keel::forces::froude_krylov::use_portable_lanes(portable);
    // As the binary does: this thread is one of the pool's.
    keel::sim::join_thread_pool();
    let world = keel::scene::load(&path, &[]).and_then(|sc| keel::runner::build_world(&sc));
    let mut world = match world {
        Ok(w) => w,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    for _ in 0..warm {
        if let Err(e) = world.step() {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    }
    let start = std::time::Instant::now();
    for _ in 0..steps {
        if let Err(e) = world.step() {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    }
    let per_step = start.elapsed().as_secs_f64() / steps as f64;
    println!(
        "{}: {:.2} µs per step over {steps} steps after {warm}",
        path.display(),
        per_step * 1e6
    );
    ExitCode::SUCCESS
}
