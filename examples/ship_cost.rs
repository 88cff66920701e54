//! The cost of the ship-model work for one spec, for profiling: `parse` (the typed parse and
//! its checks), `hydro` (the in-process work of `keel hydro SPEC --draft T` at the design draft:
//! parse, ship, loading, even-keel hydrostatics), `float` (the floating condition on the mesh)
//! or `gz` (a GZ curve 0–90° by 2° after it), repeated `rounds` times, printing the time per
//! round (a benchmark's medians are in `cargo bench --bench ship_model`; this is for counting
//! instructions, which do not drift with the machine's load).
//!
//! `cargo run --release --example ship_cost -- specs/vesseljs/PX121.json 100 hydro`
//!
//! Instructions per round: run it under callgrind with `rounds` = N and 3N and divide the
//! difference of the totals by 2N (the file's reading and, for `float` and `gz`, the mesh's
//! build are done once, outside the rounds).

use std::hint::black_box;
use std::process::ExitCode;

use keel::ship_model::{ShipModel, ShipOptions};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: ship_cost SPEC [ROUNDS] [parse|hydro|float|gz]";
    let rounds = match args.get(1) {
        None => Some(100),
        Some(a) => a
            .parse::<usize>()
            .ok()
            .filter(|&n| (1..=10_000_000).contains(&n)),
    };
    let mode = args.get(2).map_or("hydro", String::as_str);
    let (Some(path), Some(rounds), true) = (
        args.first(),
        rounds,
        ["parse", "hydro", "float", "gz"].contains(&mode),
    ) else {
        eprintln!("{usage}\n(ROUNDS: a whole number from 1 to 1e7)");
        return ExitCode::from(2);
    };
    match run(path, rounds, mode) {
        Ok(us) => {
            println!("{path}: {mode} {us:.1} µs per round over {rounds} rounds");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// The time per round of `mode` on the spec at `path`, µs.
fn run(path: &str, rounds: usize, mode: &str) -> keel::error::Result<f64> {
    let text = keel::spec::read_text(std::path::Path::new(path))?;
    let opts = ShipOptions::default();
    let rho = 1025.0;
    if mode == "parse" || mode == "hydro" {
        let t = std::time::Instant::now();
        for _ in 0..rounds {
            let spec = keel::spec::parse(black_box(&text), path)?;
            if mode == "hydro" {
                let ship = opts.ship(&spec, path, "ship")?;
                opts.loading(&ship)?;
                let draft = ship.design.draft;
                black_box(keel::analysis::hydro_at_draft_even_keel(
                    &ship, rho, draft, None,
                )?);
            }
            black_box(spec);
        }
        return Ok(t.elapsed().as_secs_f64() * 1e6 / rounds as f64);
    }
    let spec = keel::spec::parse(&text, path)?;
    let model = ShipModel::new(
        opts.ship(&spec, path, "ship")?,
        keel::ship::DEFAULT_MESH_REFINEMENT,
    );
    let loading = opts.loading(&model.ship)?;
    let w = model.weigh(&loading);
    let t = std::time::Instant::now();
    for _ in 0..rounds {
        let fc = model.floating_condition(black_box(&w), rho)?;
        if mode == "gz" {
            black_box(keel::hydrostatics::gz_curve(
                &model.mesh,
                &w.cg,
                fc.submerged.volume,
                90f64.to_radians(),
                45,
            )?);
        }
    }
    Ok(t.elapsed().as_secs_f64() * 1e6 / rounds as f64)
}
