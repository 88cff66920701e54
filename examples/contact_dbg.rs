//! Scratch: contacts.
fn main() {
    let scene = keel::scene::load(std::path::Path::new("scenes/psv_barge_lift.json"), &[]).unwrap();
    let mut w = keel::runner::build_world(&scene).unwrap();
    for k in 0..9000 {
        w.step().unwrap();
        if (k > 3900 && k < 4700 && k % 20 == 0) || k % 1000 == 0 {
            let l = w.load_state(0);
            let b = w.vessel_state(1);
            println!(
                "t {:.1} pairs {} contacts {} load {:.2} {:.2} {:.2} barge cg {:.2} {:.2} {:.2}",
                w.time(),
                w.contact_pairs(),
                w.active_contacts(),
                l.position.x,
                l.position.y,
                l.position.z,
                b.position.x,
                b.position.y,
                b.position.z
            );
        }
    }
}
