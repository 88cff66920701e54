//! Scratch: time the force models.
use keel::forces::{BodyMesh, BodyState, calm_hydrostatics, froude_krylov};
use keel::waves::{RegularWave, Sea};
use nalgebra::{UnitQuaternion, Vector3};
fn main() {
    let s = keel::spec::validate::load_ship(std::path::Path::new("specs/vesseljs/PX121.json"))
        .unwrap()
        .with_mesh_refinement(1);
    let m = s.mesh();
    let cg = Vector3::new(40.0, 0.0, 8.0);
    let body = BodyMesh {
        vertices: m.vertices.iter().map(|v| v - cg).collect(),
        triangles: m.triangles.clone(),
    };
    let st = BodyState {
        position: Vector3::new(0.0, 0.0, 0.5),
        rotation: UnitQuaternion::identity(),
        linvel: Vector3::zeros(),
        angvel: Vector3::zeros(),
    };
    let sea = Sea::regular(RegularWave::new(1.0, 9.0, 2.6, 0.0, None, 9.81));
    let n = 2000;
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        acc += froude_krylov(&body, &st, &sea, k as f64 * 0.01, 1025.0, 9.81)
            .force
            .z;
    }
    println!(
        "fk {:.1} µs {acc}",
        t0.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        acc += calm_hydrostatics(&body, &st, 1025.0, 9.81).force.z;
    }
    println!(
        "calm {:.1} µs {acc}",
        t0.elapsed().as_secs_f64() / n as f64 * 1e6
    );
}
