//! The viewer, headless: screenshots of a wave scene are not blank, show the sea and the hull
//! where the camera looks, change with time (issue 5), show the hull's topsides standing above
//! the sea and the dashboard's plots, and the lift's rope and load in the default view (issue
//! 14); and the offscreen frame rate, measured and reported (issue 14). Built with `--features viewer`.

use std::process::Command;

const W: u32 = 800;
const H: u32 = 500;

fn keel(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_keel"))
        .arg("view")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("keel runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A W × H screenshot of `scene` at time `at` (s) into `file`.
fn shot(scene: &str, at: &str, file: &std::path::Path) {
    let (w, h) = (W.to_string(), H.to_string());
    keel(&[
        scene,
        "--screenshot",
        file.to_str().unwrap(),
        "--at",
        at,
        "--width",
        &w,
        "--height",
        &h,
    ]);
}

fn near(p: &image::Rgb<u8>, c: [u8; 3], tol: i32) -> bool {
    (0..3).all(|k| (p[k] as i32 - c[k] as i32).abs() <= tol)
}

/// Sea: blue clearly dominant.
fn is_sea(p: &image::Rgb<u8>) -> bool {
    p[2] as i32 > p[0] as i32 + 30 && p[2] > 60
}

/// The hull's topsides: a dark, nearly neutral grey (the viewer's charcoal, lit), which neither
/// the sky, nor the sea, nor the white superstructure is.
fn is_topside(p: &image::Rgb<u8>) -> bool {
    let (r, g, b) = (p[0] as i32, p[1] as i32, p[2] as i32);
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    (25..=150).contains(&max) && max - min <= 22
}

#[test]
fn screenshots_show_sea_and_hull_and_move_with_the_waves() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
    shot("scenes/psv_regular_waves.json", "2", &a);
    shot("scenes/psv_regular_waves.json", "4.5", &b);
    let ia = image::open(&a).unwrap().to_rgb8();
    let ib = image::open(&b).unwrap().to_rgb8();
    assert_eq!(ia.dimensions(), (W, H));
    // Not blank: many distinct colours.
    let mut colours: Vec<[u8; 3]> = ia.pixels().map(|p| p.0).collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 50, "{} colours", colours.len());
    // The sea: bluish pixels (blue dominant) cover a good part of the picture.
    let sea = ia.pixels().filter(|p| is_sea(p)).count();
    assert!(sea > (W * H) as usize / 10, "sea pixels {sea}");
    // The hull where the camera looks (the image centre): neither sky nor sea.
    let sky = [199u8, 219, 237];
    let (cx, cy) = (W as i32 / 2, H as i32 / 2);
    let centre: Vec<&image::Rgb<u8>> = (-6i32..=6)
        .flat_map(|dy| (-6i32..=6).map(move |dx| (dx, dy)))
        .map(|(dx, dy)| ia.get_pixel((cx + dx) as u32, (cy + dy) as u32))
        .collect();
    let hull = centre
        .iter()
        .filter(|p| !near(p, sky, 12) && !is_sea(p))
        .count();
    assert!(
        hull > centre.len() / 3,
        "hull pixels at the centre: {hull} of {}",
        centre.len()
    );
    // The hull stands above the water: in many columns of the picture's left two thirds (the
    // plots are on the right) a run of topside pixels has sea right below it, within a few
    // pixels (the waterline's band between them).
    let columns = (0..W * 2 / 3)
        .filter(|&x| {
            (1..H - 8).any(|y| {
                is_topside(ia.get_pixel(x, y - 1))
                    && is_topside(ia.get_pixel(x, y))
                    && (y + 1..y + 8).any(|yy| is_sea(ia.get_pixel(x, yy)))
            })
        })
        .count();
    assert!(
        columns > (W / 10) as usize,
        "columns with the hull's topsides above the sea: {columns}"
    );
    // The dashboard's plot panel: its dark background in the lower right and the plotted
    // lines in their colour (plots::LINE, 255 196 0) within it.
    let panel = |x: u32, y: u32| x > W / 2 && y > H / 3;
    let dark = ia
        .enumerate_pixels()
        .filter(|(x, y, p)| panel(*x, *y) && near(p, [18, 18, 18], 6))
        .count();
    assert!(dark > 3000, "plot background pixels: {dark}");
    let lines = ia
        .enumerate_pixels()
        .filter(|(x, y, p)| panel(*x, *y) && near(p, [255, 196, 0], 40))
        .count();
    assert!(lines > 30, "plotted line pixels: {lines}");
    // Two times of a wave scene differ.
    let diff = ia
        .pixels()
        .zip(ib.pixels())
        .filter(|(p, q)| !near(p, q.0, 8))
        .count();
    assert!(diff > 500, "pixels that changed: {diff}");
}

/// Frames per second offscreen at 1024 × 640, after the first frame, as `keel view --record`
/// reports them: printed for the record; only a generous floor is asserted, since machines
/// differ (the software renderer of CI among them).
#[test]
fn offscreen_frame_rate_is_measured() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    for scene in ["psv_regular_waves", "multibody_regular_waves"] {
        let out = keel(&[
            &format!("scenes/{scene}.json"),
            "--record",
            frames.to_str().unwrap(),
            "--duration",
            "2",
            "--fps",
            "10",
            "--width",
            "1024",
            "--height",
            "640",
        ]);
        let rate: f64 = out
            .split("then ")
            .nth(1)
            .and_then(|s| s.split(" frames/s").next())
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or_else(|| panic!("no frame rate in {out:?}"));
        let first: f64 = out
            .split("first frame after ")
            .nth(1)
            .and_then(|s| s.split(" s").next())
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or_else(|| panic!("no first-frame time in {out:?}"));
        eprintln!(
            "{scene}: {rate:.1} frames/s offscreen at 1024 x 640, first frame after {first:.2} s"
        );
        let written = std::fs::read_dir(&frames).unwrap().count();
        assert_eq!(written, 21, "{scene}: frames written");
        assert!(rate >= 2.0, "{scene}: {rate} frames/s");
        std::fs::remove_dir_all(&frames).unwrap();
    }
}

/// The lift scene's default view shows the rope (the viewer's ROPE red, 0.9 0.15 0.1, drawn
/// unlit in display gamma) and the load hanging from the A-frame, not hidden behind its legs.
#[test]
fn the_default_view_shows_the_rope_and_the_load() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("lift.png");
    shot("scenes/aframe_lift.json", "2", &file);
    let img = image::open(&file).unwrap().to_rgb8();
    // Bright red, which nothing else in the picture is (the wetted hull is a dark red seen
    // through the sea); a 3-pixel line about 4 m long spans tens of pixels at this size.
    let rope = img
        .pixels()
        .filter(|p| p[0] > 170 && (p[1] as i32) < 110 && (p[2] as i32) < 110)
        .count();
    // The load: its yellow (0.95 0.85 0.1), lit; the A-frame's orange has much less green.
    let load = img
        .pixels()
        .filter(|p| {
            p[0] > 150 && p[1] > 130 && (p[2] as i32) < 100 && p[0] as i32 - p[1] as i32 <= 25
        })
        .count();
    // Measured: 29 rope and 20 load pixels; 10 and 6 with the earlier camera, from which the
    // A-frame's near leg hid both.
    assert!(rope > 20, "rope pixels: {rope}");
    assert!(load > 12, "load pixels: {load}");
}
