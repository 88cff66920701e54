//! A run scripted in Rust, with no scene file: the barge released with 0.2 m of heave, run for
//! 30 s, and its heave channel read.
//!
//! `cargo run --release --example in_memory_scene`

use keel::scene::{InitialSpec, Scene, SceneSpec, VesselSpec};

fn main() -> Result<(), keel::Error> {
    let mut spec = SceneSpec::new("in_memory", 0.01, 30.0);
    spec.vessels.push(VesselSpec {
        initial: InitialSpec {
            heave_m: 0.2,
            ..Default::default()
        },
        ..VesselSpec::new("barge", "specs/vesseljs/barge.json")
    });
    let scene = Scene::from_spec(spec, "<in code>", env!("CARGO_MANIFEST_DIR").as_ref())?;
    let mut world = keel::runner::build_world(&scene)?;
    let (series, error) = keel::runner::simulate(&mut world, 30.0, 0.05, |_| {});
    let heave = series.column("barge.heave_m").unwrap_or_default();
    println!(
        "{} samples, heave from {:.3} m to {:.3} m",
        heave.len(),
        heave[0],
        heave[heave.len() - 1]
    );
    error.map_or(Ok(()), Err)
}
