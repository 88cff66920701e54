//! Scratch: time engine steps.
fn main() {
    let scene =
        keel::scene::load(std::path::Path::new("scenes/psv_regular_waves.json"), &[]).unwrap();
    let mut w = keel::runner::build_world(&scene).unwrap();
    let n = 2000;
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        w.step().unwrap();
    }
    println!("step {:.1} µs", t0.elapsed().as_secs_f64() / n as f64 * 1e6);
    let t0 = std::time::Instant::now();
    let mut a = 0.0;
    for _ in 0..n {
        a += w.vessel_wrench(0).force.z;
    }
    println!(
        "wrench {:.1} µs {a}",
        t0.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    println!(
        "tris {}",
        w.vessel_models().next().unwrap().mesh.triangles.len()
    );
}
