//! Scratch check of the Froude–Krylov force on a fixed box.
use keel::forces::{BodyMesh, BodyState, froude_krylov};
use keel::hull::HullMesh;
use keel::waves::{RegularWave, Sea};
use nalgebra::{UnitQuaternion, Vector3};

fn main() {
    let text = std::fs::read_to_string("specs/vesseljs/barge.json").unwrap();
    let ship = keel::spec::validate::ship_from_str(&text, "b", "b").unwrap();
    for r in [1, 4, 8] {
        let mesh = HullMesh::from_grid(ship.grid(), r);
        let cg = Vector3::new(11.25, 0.0, 1.0);
        let body = BodyMesh {
            vertices: mesh.vertices.iter().map(|v| v - cg).collect(),
            triangles: mesh.triangles.clone(),
        };
        let s = BodyState {
            position: Vector3::new(0.0, 0.0, -1.0),
            rotation: UnitQuaternion::identity(),
            linvel: Vector3::zeros(),
            angvel: Vector3::zeros(),
        };
        let w = RegularWave::new(0.01, 8.0, std::f64::consts::PI, 0.0, None, 9.81);
        let sea = Sea::regular(w);
        let mut fmax: f64 = 0.0;
        let mut mmax: f64 = 0.0;
        let mut xmax: f64 = 0.0;
        for k in 0..80 {
            let t = k as f64 * 0.1;
            let f = froude_krylov(&body, &s, &sea, t, 1025.0, 9.81);
            fmax = fmax.max((f.force.z - 1025.0 * 9.81 * 450.0).abs());
            xmax = xmax.max(f.force.x.abs());
            mmax = mmax.max(f.torque.y.abs());
        }
        println!(
            "r={r} F3/A {:.0} (want 1832794) F1/A {:.0} (want 245612) M5/A about CG {:.0}",
            fmax / 0.01,
            xmax / 0.01,
            mmax / 0.01
        );
    }
}
