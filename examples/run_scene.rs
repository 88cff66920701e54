//! Runs a scene from a script, as `keel run` does: load, override a value, build the world, step
//! it, and write the time series, summary and plots.
//!
//! `cargo run --release --example run_scene -- scenes/aframe_lift.json results/example`

use std::path::PathBuf;

fn main() -> Result<(), keel::Error> {
    let mut args = std::env::args().skip(1);
    let scene_path = args.next().map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/aframe_lift.json")
    });
    let out = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("results/example"));
    // A script can change any scene value before the run, with the same paths as `--set`.
    let scene = keel::scene::load(&scene_path, &["simulation.duration_s=30".into()])?;
    let mut world = keel::runner::build_world(&scene)?;
    let (series, error) =
        keel::runner::simulate(&mut world, 30.0, scene.spec.output.sample_dt_s, |_| {});
    let status = error
        .as_ref()
        .map_or("ok".to_string(), |e| format!("error: {e}"));
    let summary = keel::runner::write_outputs(&out, &scene, &world, &series, &status)?;
    for (id, v) in &summary.vessels {
        println!(
            "{id}: equilibrium draft {:.3} m, GMt {:.3} m",
            v.equilibrium["draft_m"], v.equilibrium["gmt_m"]
        );
    }
    for (name, c) in summary
        .channels
        .iter()
        .filter(|(n, _)| n.ends_with("heave_m") || n.ends_with("tension_n"))
    {
        println!("{name}: min {:.3}, max {:.3}", c.min, c.max);
    }
    println!("wrote {}", out.display());
    match error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
