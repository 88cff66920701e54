//! Scratch: triangle counts.
fn main() {
    for n in ["PX121", "barge", "gunnerus"] {
        let s = keel::spec::validate::load_ship(std::path::Path::new(&format!(
            "specs/vesseljs/{n}.json"
        )))
        .unwrap();
        for r in [1, 2] {
            let m = keel::hull::HullMesh::from_grid(s.grid(), r);
            println!(
                "{n} r={r}: {} triangles, {} vertices",
                m.triangles.len(),
                m.vertices.len()
            );
        }
    }
}
