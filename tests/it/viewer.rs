//! The viewer, headless: screenshots of a wave scene are not blank, show the sea and the hull
//! where the camera looks, and change with time (issue 5). Built with `--features viewer`.

use std::process::Command;

fn shot(at: &str, file: &std::path::Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_keel"))
        .args([
            "view",
            "scenes/psv_regular_waves.json",
            "--screenshot",
            file.to_str().unwrap(),
            "--at",
            at,
            "--width",
            "480",
            "--height",
            "320",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("keel runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn near(p: &image::Rgb<u8>, c: [u8; 3], tol: i32) -> bool {
    (0..3).all(|k| (p[k] as i32 - c[k] as i32).abs() <= tol)
}

#[test]
fn screenshots_show_sea_and_hull_and_move_with_the_waves() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
    shot("2", &a);
    shot("4.5", &b);
    let ia = image::open(&a).unwrap().to_rgb8();
    let ib = image::open(&b).unwrap().to_rgb8();
    assert_eq!(ia.dimensions(), (480, 320));
    // Not blank: many distinct colours.
    let mut colours: Vec<[u8; 3]> = ia.pixels().map(|p| p.0).collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 50, "{} colours", colours.len());
    // The sea: bluish pixels (blue dominant) cover a good part of the picture.
    let sea = ia
        .pixels()
        .filter(|p| p[2] as i32 > p[0] as i32 + 30 && p[2] > 60)
        .count();
    assert!(sea > (480 * 320) / 10, "sea pixels {sea}");
    // The hull where the camera looks (the image centre): neither sky nor sea.
    let sky = [199u8, 219, 237];
    let centre: Vec<&image::Rgb<u8>> = (-6i32..=6)
        .flat_map(|dy| (-6i32..=6).map(move |dx| (dx, dy)))
        .map(|(dx, dy)| ia.get_pixel((240 + dx) as u32, (160 + dy) as u32))
        .collect();
    let hull = centre
        .iter()
        .filter(|p| !near(p, sky, 12) && (p[2] as i32) <= p[0] as i32 + 30)
        .count();
    assert!(
        hull > centre.len() / 3,
        "hull pixels at the centre: {hull} of {}",
        centre.len()
    );
    // Two times of a wave scene differ.
    let diff = ia
        .pixels()
        .zip(ib.pixels())
        .filter(|(p, q)| !near(p, q.0, 8))
        .count();
    assert!(diff > 500, "pixels that changed: {diff}");
}
