//! A scene built in code (no scene file), run, and one channel read: the barge released with
//! 0.2 m of heave.
//!
//! `cargo run --release --example in_memory_scene`

use std::path::Path;

fn main() -> Result<(), keel::Error> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = keel::scene::Scene::from_value(
        serde_json::json!({
            "name": "in_memory",
            "vessels": [ { "id": "barge", "spec": "specs/vesseljs/barge.json",
                           "initial": { "heave_m": 0.2 } } ],
            "simulation": { "dt_s": 0.01, "duration_s": 30 }
        }),
        "<in memory>",
        repo,
        &[],
    )?;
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
