//! The kiss3d viewer (`keel view`, feature `viewer`): the same scene files and the same engine as
//! `keel run`, drawn live with the paper's dashboard controls, or rendered offscreen to PNG
//! (`--screenshot`, `--record`). This is the only module that touches kiss3d; it reads the
//! engine's state and draws it, and changes the scene only through its public controls.

mod geometry;

use std::path::{Path, PathBuf};

use kiss3d::egui;
use kiss3d::prelude::*;
use nalgebra::{UnitQuaternion, Vector3};

use crate::convert::{pose, vec_to_glam};
use crate::error::{Error, Result};
use crate::runner::{build_world, scene_ship};
use crate::scene::{EquipmentSpec, ScaleSpec, Scene, WavesSpec};
use crate::sim::SimWorld;
use geometry::{sea_grid, vessel_meshes};

/// How to show a scene.
#[derive(Debug, Clone)]
pub struct ViewOptions {
    /// Render one frame at `at` seconds to this PNG and exit.
    pub screenshot: Option<PathBuf>,
    /// Simulated time of the screenshot, s.
    pub at: f64,
    /// Write one PNG per frame into this folder and exit.
    pub record: Option<PathBuf>,
    /// Duration of the recording (default 10 s), or of a windowed session, s.
    pub duration: Option<f64>,
    /// Frames per second of simulated time when recording.
    pub fps: f64,
    /// Folders searched for the STL files that specs name (besides the spec's folder and
    /// `assets/stl/vesseljs`).
    pub stl_dirs: Vec<PathBuf>,
    /// Picture size, pixels.
    pub size: (u32, u32),
    /// Scene overrides, as `keel run --set`.
    pub sets: Vec<String>,
}

const SEA: Color = Color::new(0.08, 0.32, 0.55, 1.0);
const SKY: Color = Color::new(0.78, 0.86, 0.93, 1.0);

/// What the dashboard can change.
struct Controls {
    paused: bool,
    step_once: bool,
    speed: f64,
    follow: usize,
    wave: Option<[f64; 3]>,
    scales: Vec<[f64; 3]>,
    ropes: Vec<f64>,
    rebuild: bool,
    reset: bool,
    add_hull: bool,
    remove_hull: bool,
}

struct Visuals {
    sea: SceneNode3d,
    sea_xy: Vec<(f32, f32)>,
    vessels: Vec<SceneNode3d>,
    loads: Vec<SceneNode3d>,
    ropes: Vec<SceneNode3d>,
}

struct App {
    scene: Scene,
    world: SimWorld,
    visuals: Visuals,
    controls: Controls,
    stl_dirs: Vec<PathBuf>,
    fps_estimate: f64,
}

fn stl_search(scene: &Scene, i: usize, extra: &[PathBuf]) -> Vec<PathBuf> {
    let mut dirs = extra.to_vec();
    if let Some(p) = scene.dir.join(&scene.spec.vessels[i].spec).parent() {
        dirs.push(p.to_path_buf());
        dirs.push(p.join("stl"));
    }
    dirs.push(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/stl/vesseljs"));
    dirs
}

fn build_visuals(
    root: &mut SceneNode3d,
    scene: &Scene,
    world: &SimWorld,
    stl_dirs: &[PathBuf],
) -> Result<Visuals> {
    // Sea: a grid over the vessels' area with a margin.
    let mut xs: Vec<f64> = Vec::new();
    let mut ys: Vec<f64> = Vec::new();
    for m in world.vessel_models() {
        xs.push(m.position.x);
        ys.push(m.position.y);
    }
    let (x0, x1) = (
        xs.iter().cloned().fold(f64::INFINITY, f64::min),
        xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    );
    let (y0, y1) = (
        ys.iter().cloned().fold(f64::INFINITY, f64::min),
        ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    );
    let (verts, faces, sea_xy) = sea_grid(x0 - 150.0, x1 + 150.0, y0 - 150.0, y1 + 150.0, 72);
    let mesh = std::rc::Rc::new(std::cell::RefCell::new(GpuMesh3d::new(
        verts, faces, None, None, true,
    )));
    let mut sea = root.add_mesh(mesh, Vec3::ONE);
    sea.set_color(SEA);
    sea.enable_backface_culling(false);
    let mut vessels = Vec::new();
    for (i, m) in world.vessel_models().enumerate() {
        let loaded = scene_ship(scene, i)?;
        let mut node = root.add_group();
        let parts = vessel_meshes(
            m,
            loaded.ship(),
            &loaded.weights,
            &stl_search(scene, i, stl_dirs),
        );
        for (verts, faces, color) in parts {
            if faces.is_empty() {
                continue;
            }
            let mesh = std::rc::Rc::new(std::cell::RefCell::new(GpuMesh3d::new(
                verts, faces, None, None, false,
            )));
            node.add_mesh(mesh, Vec3::ONE)
                .set_color(color)
                .enable_backface_culling(false);
        }
        vessels.push(node);
    }
    // A-frames on their vessels.
    for q in &scene.spec.equipment {
        let EquipmentSpec::AFrame {
            vessel,
            tip_m,
            span_m,
            ..
        } = q;
        let vi = scene
            .spec
            .vessels
            .iter()
            .position(|v| &v.id == vessel)
            .expect("checked scene");
        let m = world.vessel_models().nth(vi).expect("vessel exists");
        let tip = Vector3::new(tip_m[0], tip_m[1], tip_m[2]) - m.cg_ship;
        let span = span_m.unwrap_or(6.0) as f32;
        let h = 8.0f32;
        let node = &mut vessels[vi];
        for s in [-0.5f32, 0.5] {
            node.add_cylinder(0.35, h)
                .set_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2))
                .set_position(vec_to_glam(&tip) + Vec3::new(0.0, s * span, 1.0 - h / 2.0))
                .set_color(Color::new(0.95, 0.6, 0.1, 1.0));
        }
        node.add_cylinder(0.3, span)
            .set_position(vec_to_glam(&tip) + Vec3::new(0.0, 0.0, 1.0))
            .set_color(Color::new(0.95, 0.6, 0.1, 1.0));
    }
    let mut loads = Vec::new();
    let mut ropes = Vec::new();
    for q in &scene.spec.equipment {
        let EquipmentSpec::AFrame { load, .. } = q;
        let node = match load.size_m {
            Some(s) => root.add_cube(s[0] as f32, s[1] as f32, s[2] as f32),
            None => root.add_sphere(load.radius_m as f32),
        };
        let mut node = node;
        node.set_color(Color::new(0.95, 0.85, 0.1, 1.0));
        loads.push(node);
        let mut rope = root.add_cylinder(0.06, 1.0);
        rope.set_color(Color::new(0.1, 0.1, 0.1, 1.0));
        ropes.push(rope);
    }
    Ok(Visuals {
        sea,
        sea_xy,
        vessels,
        loads,
        ropes,
    })
}

impl Visuals {
    fn remove(&mut self) {
        self.sea.remove();
        for n in self
            .vessels
            .iter_mut()
            .chain(self.loads.iter_mut())
            .chain(self.ropes.iter_mut())
        {
            n.remove();
        }
    }

    fn update(&mut self, world: &SimWorld) {
        let t = world.time();
        let sea = &world.sea;
        let xy = &self.sea_xy;
        self.sea.modify_vertices(&mut |v: &mut Vec<Vec3>| {
            for (p, (x, y)) in v.iter_mut().zip(xy) {
                p.z = sea.elevation(*x as f64, *y as f64, t) as f32;
            }
        });
        self.sea.recompute_normals();
        for (i, node) in self.vessels.iter_mut().enumerate() {
            let s = world.vessel_state(i);
            node.set_pose(pose(&s.position, &s.rotation));
        }
        for i in 0..self.loads.len() {
            let s = world.load_state(i);
            self.loads[i].set_pose(pose(&s.position, &s.rotation));
            let tip = world.load_tip(i);
            let d = tip - s.position;
            let len = d.norm().max(1e-3);
            let rot = UnitQuaternion::rotation_between(&Vector3::y(), &(d / len))
                .unwrap_or_else(UnitQuaternion::identity);
            self.ropes[i].set_pose(pose(&((tip + s.position) / 2.0), &rot));
            self.ropes[i].set_local_scale(1.0, len as f32, 1.0);
        }
    }
}

/// The length, beam and draft scale of every vessel, as the dashboard shows them.
fn dashboard_scales(scene: &Scene) -> Vec<[f64; 3]> {
    scene
        .spec
        .vessels
        .iter()
        .map(|v| v.scale.map_or([1.0; 3], |s| [s.length, s.beam, s.draft]))
        .collect()
}

impl App {
    fn new(scene: Scene, root: &mut SceneNode3d, stl_dirs: Vec<PathBuf>) -> Result<App> {
        let world = build_world(&scene)?;
        let visuals = build_visuals(root, &scene, &world, &stl_dirs)?;
        let wave = match &scene.spec.environment.waves {
            Some(WavesSpec::Regular {
                amplitude_m,
                period_s,
                heading_deg,
                ..
            }) => Some([*amplitude_m, *period_s, *heading_deg]),
            _ => None,
        };
        let scales = dashboard_scales(&scene);
        let ropes = world.load_models().map(|l| l.initial_length).collect();
        Ok(App {
            scene,
            world,
            visuals,
            controls: Controls {
                paused: false,
                step_once: false,
                speed: 1.0,
                follow: 0,
                wave,
                scales,
                ropes,
                rebuild: false,
                reset: false,
                add_hull: false,
                remove_hull: false,
            },
            stl_dirs,
            fps_estimate: 0.0,
        })
    }

    /// Applies dashboard changes that need a new world (waves, scales, hulls), rebuilding it.
    fn apply(&mut self, root: &mut SceneNode3d) -> Result<()> {
        let previous = self.scene.clone();
        let c = &mut self.controls;
        let mut rebuild = c.rebuild || c.reset;
        if c.add_hull {
            let mut v = self.scene.spec.vessels[0].clone();
            let n = self.scene.spec.vessels.len();
            v.id = format!("{}_{n}", v.id);
            v.position_m[1] += 60.0 * n as f64;
            self.scene.spec.vessels.push(v);
            c.scales.push([1.0; 3]);
            rebuild = true;
        }
        if c.remove_hull && self.scene.spec.vessels.len() > 1 {
            let last = self.scene.spec.vessels.pop().expect("more than one");
            self.scene.spec.equipment.retain(|q| {
                let EquipmentSpec::AFrame { vessel, .. } = q;
                *vessel != last.id
            });
            c.scales.pop();
            rebuild = true;
        }
        (c.rebuild, c.reset, c.add_hull, c.remove_hull) = (false, false, false, false);
        if !rebuild {
            return Ok(());
        }
        if let Some([a, p, h]) = c.wave {
            self.scene.spec.environment.waves = Some(WavesSpec::Regular {
                amplitude_m: a,
                period_s: p,
                heading_deg: h,
                phase_deg: 0.0,
            });
        }
        for (v, s) in self.scene.spec.vessels.iter_mut().zip(&c.scales) {
            v.scale = (*s != [1.0; 3]).then_some(ScaleSpec {
                length: s[0],
                beam: s[1],
                draft: s[2],
            });
        }
        // An edit the checks refuse (a breaking wave, a too large step for a scaled hull)
        // keeps the running world and says why.
        let world = match build_world(&self.scene) {
            Ok(w) => w,
            Err(e) => {
                eprintln!("keel view: change refused: {e}");
                self.scene = previous;
                // The dashboard goes back to what runs.
                let c = &mut self.controls;
                c.scales = dashboard_scales(&self.scene);
                if let Some(WavesSpec::Regular {
                    amplitude_m,
                    period_s,
                    heading_deg,
                    ..
                }) = &self.scene.spec.environment.waves
                {
                    c.wave = Some([*amplitude_m, *period_s, *heading_deg]);
                }
                return Ok(());
            }
        };
        self.visuals.remove();
        self.visuals = build_visuals(root, &self.scene, &world, &self.stl_dirs)?;
        self.world = world;
        c.follow = c.follow.min(self.scene.spec.vessels.len() - 1);
        c.ropes = self.world.load_models().map(|l| l.initial_length).collect();
        Ok(())
    }

    fn advance_to(&mut self, t: f64) -> Result<()> {
        while self.world.time() + 0.5 * self.world.dt() < t {
            self.world.step()?;
        }
        Ok(())
    }

    /// The dashboard: HUD and controls.
    fn dashboard(&mut self, ctx: &egui::Context, interactive: bool) {
        let w = &self.world;
        let c = &mut self.controls;
        let mut rope_changes: Vec<(usize, f64)> = Vec::new();
        let fps = self.fps_estimate;
        egui::Window::new("keel")
            .default_pos([8.0, 8.0])
            .default_width(280.0)
            .show(ctx, |ui| {
                ui.label(format!(
                    "{}   t = {:.2} s   ×{:.2}",
                    self.scene.spec.name,
                    w.time(),
                    c.speed
                ));
                match c.wave.as_mut() {
                    Some(wave) => {
                        ui.label(format!(
                            "wave: {:.2} m, {:.1} s, heading {:.0}°",
                            wave[0], wave[1], wave[2]
                        ));
                        if interactive {
                            let mut changed = false;
                            changed |= ui
                                .add(egui::Slider::new(&mut wave[0], 0.0..=5.0).text("amplitude m"))
                                .drag_stopped();
                            changed |= ui
                                .add(egui::Slider::new(&mut wave[1], 3.0..=25.0).text("period s"))
                                .drag_stopped();
                            changed |= ui
                                .add(egui::Slider::new(&mut wave[2], 0.0..=359.0).text("heading °"))
                                .drag_stopped();
                            c.rebuild |= changed;
                        }
                    }
                    None => {
                        ui.label(if w.sea.components.is_empty() {
                            "still water".to_string()
                        } else {
                            format!("irregular sea, {} components", w.sea.components.len())
                        });
                    }
                }
                ui.separator();
                let sample = {
                    let mut v = Vec::new();
                    for (i, m) in w.vessel_models().enumerate() {
                        let mo = m.motions(&w.vessel_state(i));
                        v.push(format!(
                            "{}: heave {:+.2} m  roll {:+.2}°  pitch {:+.2}°",
                            m.id,
                            mo[0],
                            mo[1].to_degrees(),
                            mo[2].to_degrees()
                        ));
                    }
                    v
                };
                for s in &sample {
                    ui.label(s);
                }
                for (i, l) in w.load_models().enumerate() {
                    let s = w.load_state(i);
                    let d = s.position - w.load_tip(i);
                    let swing = (-d.z / d.norm().max(1e-9))
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees();
                    ui.label(format!(
                        "{}: swing {:.2}°, rope {:.2} m, tension {:.1} kN",
                        l.id,
                        swing,
                        w.load_rope_length(i),
                        w.load_tension(i) / 1e3
                    ));
                }
                if !interactive {
                    return;
                }
                ui.separator();
                ui.horizontal(|ui| {
                    if ui
                        .button(if c.paused {
                            "run (space)"
                        } else {
                            "pause (space)"
                        })
                        .clicked()
                    {
                        c.paused = !c.paused;
                    }
                    if ui.button("step (n)").clicked() {
                        c.step_once = true;
                    }
                    if ui.button("reset (r)").clicked() {
                        c.reset = true;
                    }
                });
                ui.horizontal(|ui| {
                    if ui.button("slower (-)").clicked() {
                        c.speed /= 2.0;
                    }
                    if ui.button("faster (+)").clicked() {
                        c.speed *= 2.0;
                    }
                    if ui.button("add hull").clicked() {
                        c.add_hull = true;
                    }
                    if ui.button("remove hull").clicked() {
                        c.remove_hull = true;
                    }
                });
                let n = c.scales.len();
                ui.add(
                    egui::Slider::new(&mut c.follow, 0..=n.saturating_sub(1))
                        .text("follow vessel (f)"),
                );
                if let Some(s) = c.scales.get_mut(c.follow) {
                    ui.label("scale of the followed vessel (re-floated on release)");
                    let mut changed = false;
                    changed |= ui
                        .add(egui::Slider::new(&mut s[0], 0.5..=2.0).text("length"))
                        .drag_stopped();
                    changed |= ui
                        .add(egui::Slider::new(&mut s[1], 0.5..=2.0).text("beam"))
                        .drag_stopped();
                    changed |= ui
                        .add(egui::Slider::new(&mut s[2], 0.5..=2.0).text("draft"))
                        .drag_stopped();
                    c.rebuild |= changed;
                }
                for (i, r) in c.ropes.iter_mut().enumerate() {
                    if ui
                        .add(egui::Slider::new(r, 0.5..=40.0).text(format!("winch {i}: rope m")))
                        .changed()
                    {
                        rope_changes.push((i, *r));
                    }
                }
                ui.label(format!("{:.1} frames/s", fps));
            });
        for (i, r) in rope_changes {
            self.world.set_rope_length(i, r);
        }
    }

    fn camera_target(&self) -> Vec3 {
        let i = self.controls.follow.min(self.scene.spec.vessels.len() - 1);
        vec_to_glam(&self.world.vessel_state(i).position)
    }
}

fn camera_for(app: &App) -> OrbitCamera3d {
    let at = app.camera_target();
    let loa = app
        .world
        .vessel_models()
        .map(|m| m.floating.even_keel.lwl)
        .fold(20.0, f64::max) as f32;
    let eye = at + Vec3::new(-0.8 * loa, -loa, 0.55 * loa);
    let mut cam = OrbitCamera3d::new(eye, at);
    cam.set_up_axis(Vec3::Z);
    cam
}

/// Opens the viewer (or renders offscreen) for a scene.
pub fn view(scene_path: &Path, opts: &ViewOptions) -> Result<String> {
    kiss3d::pollster::block_on(run(scene_path, opts))
}

async fn run(scene_path: &Path, opts: &ViewOptions) -> Result<String> {
    let scene = crate::scene::load(scene_path, &opts.sets)?;
    let (w, h) = opts.size;
    if opts.screenshot.is_some() || opts.record.is_some() {
        let mut surface = OffscreenSurface::new(w, h).await;
        surface.set_background_color(SKY);
        surface.set_ambient(0.45);
        let mut root = SceneNode3d::empty();
        root.add_light(Light::directional(Vec3::new(-0.3, 0.4, -1.0)).with_intensity(2.5));
        let mut app = App::new(scene, &mut root, opts.stl_dirs.clone())?;
        let mut frames = Vec::new();
        match (&opts.screenshot, &opts.record) {
            (Some(file), _) => frames.push((opts.at, file.clone())),
            (None, Some(dir)) => {
                crate::report::create_dir(dir)?;
                let n = (opts.duration.unwrap_or(10.0) * opts.fps).round() as usize;
                for k in 0..=n {
                    frames.push((k as f64 / opts.fps, dir.join(format!("frame_{k:05}.png"))));
                }
            }
            (None, None) => unreachable!("checked above"),
        }
        let count = frames.len();
        let start = std::time::Instant::now();
        let mut first = true;
        for (t, file) in frames {
            app.advance_to(t)?;
            app.visuals.update(&app.world);
            let mut camera = camera_for(&app);
            // egui lays a window out on its first frame and shows it from the second.
            let passes = if first { 2 } else { 1 };
            first = false;
            for _ in 0..passes {
                surface.draw_ui(|ctx| app.dashboard(ctx, false));
                surface.render_3d(&mut root, &mut camera).await;
            }
            surface
                .snap_image()
                .save(&file)
                .map_err(|e| Error::Output {
                    what: file.display().to_string(),
                    reason: e.to_string(),
                })?;
        }
        let secs = start.elapsed().as_secs_f64();
        return Ok(format!(
            "{} frame(s) written ({:.2} s, {:.2} frames/s)",
            count,
            secs,
            count as f64 / secs.max(1e-9)
        ));
    }
    let mut window = Window::new_with_size(&format!("keel: {}", scene.spec.name), w, h).await;
    window.set_background_color(SKY);
    window.set_ambient(0.45);
    let mut root = SceneNode3d::empty();
    root.add_light(Light::directional(Vec3::new(-0.3, 0.4, -1.0)).with_intensity(2.5));
    let mut app = App::new(scene, &mut root, opts.stl_dirs.clone())?;
    let mut camera = camera_for(&app);
    let mut last = std::time::Instant::now();
    let mut acc = 0.0;
    let mut followed = app.camera_target();
    let opened = std::time::Instant::now();
    let mut frames = 0usize;
    let mut first_frame = None;
    while window.render_3d(&mut root, &mut camera).await {
        frames += 1;
        first_frame.get_or_insert_with(|| opened.elapsed().as_secs_f64());
        if opts.duration.is_some_and(|d| app.world.time() >= d) {
            break;
        }
        for mut ev in window.events().iter() {
            if let WindowEvent::Key(key, Action::Press, _) = ev.value {
                let c = &mut app.controls;
                match key {
                    Key::Space => c.paused = !c.paused,
                    Key::N => c.step_once = true,
                    Key::R => c.reset = true,
                    Key::Equals | Key::Add => c.speed *= 2.0,
                    Key::Minus | Key::Subtract => c.speed /= 2.0,
                    Key::F => c.follow = (c.follow + 1) % c.scales.len().max(1),
                    _ => continue,
                }
                ev.inhibited = true;
            }
        }
        app.apply(&mut root)?;
        let now = std::time::Instant::now();
        let frame = now.duration_since(last).as_secs_f64().min(0.5);
        last = now;
        app.fps_estimate = 0.9 * app.fps_estimate + 0.1 / frame.max(1e-3);
        let dt = app.world.dt();
        if app.controls.step_once {
            app.world.step()?;
            app.controls.step_once = false;
        } else if !app.controls.paused {
            acc += frame * app.controls.speed;
            while acc >= dt {
                app.world.step()?;
                acc -= dt;
            }
        }
        app.visuals.update(&app.world);
        let target = app.camera_target();
        camera.set_at(camera.at() + (target - followed));
        followed = target;
        window.draw_ui(|ctx| app.dashboard(ctx, true));
    }
    let wall = opened.elapsed().as_secs_f64();
    Ok(format!(
        "{}: closed at t = {:.2} s after {frames} frames in {wall:.2} s ({:.1} frames/s, first frame after {:.2} s)",
        app.scene.spec.name,
        app.world.time(),
        frames as f64 / wall.max(1e-9),
        first_frame.unwrap_or(0.0)
    ))
}
