//! The kiss3d viewer (`keel view`, feature `viewer`): the same scene files and the same engine as
//! `keel run`, drawn live with the paper's dashboard controls, or rendered offscreen to PNG
//! (`--screenshot`, `--record`). This is the only module that touches kiss3d; it reads the
//! engine's state and draws it, and changes the scene only through its public controls.

mod geometry;
mod material;
mod plots;
mod render;

use std::path::{Path, PathBuf};

use kiss3d::egui;
use kiss3d::prelude::*;
use nalgebra::Vector3;

use crate::convert::{pose, vec_to_glam};
use crate::error::{Error, Result};
use crate::runner::{build_world, scene_ship};
use crate::scene::{EquipmentSpec, ScaleSpec, Scene, WavesSpec};
use crate::sim::SimWorld;
use geometry::{HULL_DRY, HULL_WET, Part, sea_grid, vessel_meshes};
use material::{Frame, MaterialRef, Mode, Pipeline, Shaded, SharedFrame};
use plots::{History, swing_deg};
use render::{Lines, Renderer};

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

const SKY: Color = Color::new(0.78, 0.86, 0.93, 1.0);
/// The sea's colour where it shows no reflection; its alpha lets the wetted hull show through.
const SEA: Color = Color::new(0.03, 0.19, 0.33, 0.6);
const AFRAME: Color = Color::new(0.95, 0.6, 0.1, 1.0);
const LOAD: Color = Color::new(0.95, 0.85, 0.1, 1.0);
/// Colour of the deep water seen through the surface (the picture's background below the
/// horizon), and the depth from which the sky's backdrop rises, m.
const DEEP: Color = Color::new(0.02, 0.11, 0.2, 1.0);
const DEEP_PLANE_M: f32 = 30.0;
/// The rope, bright red so that it shows against sky, sea and hull alike.
const ROPE: Color = Color::new(0.9, 0.15, 0.1, 1.0);
const OUTLINE: Color = Color::new(0.1, 0.11, 0.13, 1.0);
/// Shell alpha when the compartments show through it.
const SHELL_SEE_THROUGH: f32 = 0.38;
/// Specs with more objects than this start with their compartments hidden.
const MANY_OBJECTS: usize = 20;
/// Vertical field of view of the camera, rad.
const FOV: f32 = std::f32::consts::FRAC_PI_4;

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
    /// Show decks and the compartments within the hulls (the shells then see-through).
    compartments: bool,
    /// Frame every vessel again (key `f`).
    frame_all: bool,
}

/// The viewer's materials, built once (their shaders compile on first use).
struct Materials {
    frame: SharedFrame,
    lit: MaterialRef,
    shell: MaterialRef,
    sea: MaterialRef,
    unlit: MaterialRef,
}

impl Materials {
    fn new() -> Materials {
        let frame: SharedFrame = Rc::new(RefCell::new(Frame::default()));
        let solid = Pipeline {
            blend: false,
            depth_write: true,
            cull: false,
        };
        Materials {
            lit: Shaded::material(Mode::Lit, solid, [0.0; 3], frame.clone()),
            unlit: Shaded::material(
                Mode::Unlit,
                Pipeline {
                    cull: true,
                    ..solid
                },
                [0.0; 3],
                frame.clone(),
            ),
            shell: Shaded::material(
                Mode::Hull,
                Pipeline {
                    blend: true,
                    depth_write: true,
                    cull: true,
                },
                HULL_WET,
                frame.clone(),
            ),
            sea: Shaded::material(
                Mode::Sea,
                Pipeline {
                    blend: true,
                    depth_write: false,
                    cull: false,
                },
                [0.0; 3],
                frame.clone(),
            ),
            frame,
        }
    }
}

/// The scene graph of a world. Drawing order is the graph's: opaque parts (superstructure,
/// compartments, A-frames, loads), then the hull shells (blended, so that the compartments
/// show through when asked), then the sea (blended, so that the wetted hulls show through).
struct Visuals {
    groups: Vec<SceneNode3d>,
    vessels: Vec<SceneNode3d>,
    compartments: Vec<SceneNode3d>,
    shells: Vec<SceneNode3d>,
    loads: Vec<SceneNode3d>,
    /// Hull outline edges per vessel, body frame.
    edges: Vec<Vec<(Vec3, Vec3)>>,
    /// Radius of each vessel's hull about its CG, m.
    radii: Vec<f32>,
    /// Objects each vessel's spec places.
    objects: Vec<usize>,
}

struct App {
    scene: Scene,
    world: SimWorld,
    visuals: Visuals,
    materials: Materials,
    controls: Controls,
    history: History,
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

fn mesh_node(parent: &mut SceneNode3d, part: Part, material: &MaterialRef) -> Option<SceneNode3d> {
    let (verts, faces, color) = part;
    if faces.is_empty() {
        return None;
    }
    let mesh = Rc::new(RefCell::new(GpuMesh3d::new(
        verts, faces, None, None, false,
    )));
    let mut node = parent.add_mesh(mesh, Vec3::ONE);
    node.set_material(material.clone())
        .set_color(color)
        .set_alpha_mode(AlphaMode::Opaque)
        .set_casts_shadows(false);
    Some(node)
}

/// The sea grid's extent about the vessels, m (fog hides its edge).
const SEA_RADIUS: f64 = 2000.0;
/// Cells of the sea grid from its centre to an edge.
const SEA_CELLS: usize = 48;

fn build_visuals(
    root: &mut SceneNode3d,
    scene: &Scene,
    world: &SimWorld,
    materials: &Materials,
    stl_dirs: &[PathBuf],
) -> Result<Visuals> {
    let mut opaque = root.add_group();
    let mut shell_group = root.add_group();
    let mut sea_group = root.add_group();
    let mut vessels = Vec::new();
    let mut compartments = Vec::new();
    let mut shells = Vec::new();
    let mut edges = Vec::new();
    let mut radii = Vec::new();
    let mut objects = Vec::new();
    for (i, m) in world.vessel_models().enumerate() {
        let loaded = scene_ship(scene, i)?;
        let parts = vessel_meshes(
            m,
            loaded.ship(),
            &loaded.weights,
            &stl_search(scene, i, stl_dirs),
        );
        if std::env::var_os("KEEL_VIEW_PROFILE").is_some() {
            eprintln!(
                "{}: hull {} triangles, superstructure {}, compartments {}, {} edges",
                m.id,
                parts.hull.1.len(),
                parts.superstructure.1.len(),
                parts.compartments.1.len(),
                parts.edges.len()
            );
        }
        let mut node = opaque.add_group();
        mesh_node(&mut node, parts.superstructure, &materials.lit);
        let mut inner = node.add_group();
        mesh_node(&mut inner, parts.compartments, &materials.lit);
        let mut shell = shell_group.add_group();
        mesh_node(&mut shell, parts.hull, &materials.shell);
        radii.push(m.mesh.vertices.iter().map(|v| v.norm()).fold(1.0, f64::max) as f32);
        vessels.push(node);
        compartments.push(inner);
        shells.push(shell);
        edges.push(parts.edges);
        objects.push(parts.objects);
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
                .set_material(materials.lit.clone())
                .set_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2))
                .set_position(vec_to_glam(&tip) + Vec3::new(0.0, s * span, 1.0 - h / 2.0))
                .set_color(AFRAME);
        }
        node.add_cylinder(0.3, span)
            .set_material(materials.lit.clone())
            .set_position(vec_to_glam(&tip) + Vec3::new(0.0, 0.0, 1.0))
            .set_color(AFRAME);
    }
    let mut loads = Vec::new();
    for q in &scene.spec.equipment {
        let EquipmentSpec::AFrame { load, .. } = q;
        let mut node = match load.size_m {
            Some(s) => opaque.add_cube(s[0] as f32, s[1] as f32, s[2] as f32),
            None => opaque.add_sphere(load.radius_m as f32),
        };
        node.set_material(materials.lit.clone())
            .set_color(LOAD)
            .set_casts_shadows(false);
        loads.push(node);
    }
    // The sea about the vessels' mean position.
    let n = world.vessel_models().count().max(1) as f64;
    let (cx, cy) = world.vessel_models().fold((0.0, 0.0), |(x, y), m| {
        (x + m.position.x / n, y + m.position.y / n)
    });
    let (verts, faces) = sea_grid(cx, cy, SEA_RADIUS, SEA_CELLS);
    // The sky beyond the sea's edge: an unlit box about the sea, open at the bottom and seen
    // from inside only (its faces culled from outside, so that it never hides the scene).
    // Below the horizon the picture is cleared to deep water, over which the translucent
    // surface blends (and over the wetted hulls), rather than over the sky.
    let r = SEA_RADIUS as f32;
    let centre = Vec3::new(cx as f32, cy as f32, 0.0);
    let corner = |i: usize, top: bool| {
        let (sx, sy) = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)][i % 4];
        centre + Vec3::new(sx * r, sy * r, if top { r } else { -DEEP_PLANE_M })
    };
    let mut sky = Vec::new();
    for i in 0..4 {
        let (a, b) = (corner(i, false), corner(i + 1, false));
        let (c, d) = (corner(i + 1, true), corner(i, true));
        sky.extend([a, c, b, a, d, c]);
    }
    let (a, b, c, d) = (
        corner(0, true),
        corner(1, true),
        corner(2, true),
        corner(3, true),
    );
    sky.extend([a, c, b, a, d, c]);
    // Every face wound counter-clockwise as seen from the sea's centre.
    for t in sky.chunks_exact_mut(3) {
        let n = (t[1] - t[0]).cross(t[2] - t[0]);
        if n.dot(centre + Vec3::Z * (0.5 * r) - t[0]) < 0.0 {
            t.swap(1, 2);
        }
    }
    let sky_faces = (0..sky.len() as u32 / 3)
        .map(|k| [3 * k, 3 * k + 1, 3 * k + 2])
        .collect();
    let sky_normals = vec![Vec3::Z; sky.len()];
    let backdrop = Rc::new(RefCell::new(GpuMesh3d::new(
        sky,
        sky_faces,
        Some(sky_normals),
        None,
        false,
    )));
    opaque
        .add_mesh(backdrop, Vec3::ONE)
        .set_material(materials.unlit.clone())
        .set_color(SKY)
        .set_alpha_mode(AlphaMode::Opaque)
        .set_casts_shadows(false);
    let normals = vec![Vec3::Z; verts.len()];
    let mesh = Rc::new(RefCell::new(GpuMesh3d::new(
        verts,
        faces,
        Some(normals),
        None,
        false,
    )));
    sea_group
        .add_mesh(mesh, Vec3::ONE)
        .set_material(materials.sea.clone())
        .set_color(SEA)
        .set_alpha_mode(AlphaMode::Opaque)
        .set_casts_shadows(false);
    Ok(Visuals {
        groups: vec![opaque, shell_group, sea_group],
        vessels,
        compartments,
        shells,
        loads,
        edges,
        radii,
        objects,
    })
}

impl Visuals {
    fn remove(&mut self) {
        for g in &mut self.groups {
            g.remove();
        }
    }

    /// Poses every node at the world's state and sets what the controls show.
    fn update(&mut self, world: &SimWorld, compartments: bool) {
        for i in 0..self.vessels.len() {
            let s = world.vessel_state(i);
            let p = pose(&s.position, &s.rotation);
            self.vessels[i].set_pose(p);
            self.shells[i].set_pose(p);
            self.compartments[i].set_visible(compartments);
            let mut c = HULL_DRY;
            c.a = if compartments { SHELL_SEE_THROUGH } else { 1.0 };
            self.shells[i].set_color_recursive(c);
        }
        for i in 0..self.loads.len() {
            let s = world.load_state(i);
            self.loads[i].set_pose(pose(&s.position, &s.rotation));
        }
    }

    /// Queues this frame's lines: each rope from its tip to its load, and the hull outlines.
    /// Lines are drawn before the sea and depth tested against the hulls they lie on, so they
    /// are pulled towards the eye by 0.3 % of their distance to stay in front.
    fn queue_lines(&self, world: &SimWorld, lines: &mut Lines, eye: Vec3) {
        let lift = |p: Vec3| p + (eye - p) * 0.003;
        if std::env::var_os("KEEL_DEBUG_LINE").is_some() {
            lines.push(
                Vec3::ZERO,
                Vec3::new(0.0, 0.0, 60.0),
                Color::new(1.0, 0.0, 0.0, 1.0),
                6.0,
            );
        }
        for i in 0..self.loads.len() {
            let a = vec_to_glam(&world.load_tip(i));
            let b = vec_to_glam(&world.load_state(i).position);
            lines.push(lift(a), lift(b), ROPE, 3.0);
        }
        for (i, edges) in self.edges.iter().enumerate() {
            let s = world.vessel_state(i);
            let p = pose(&s.position, &s.rotation);
            for (a, b) in edges {
                lines.push(lift(p * *a), lift(p * *b), OUTLINE, 1.2);
            }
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
        let materials = Materials::new();
        let visuals = build_visuals(root, &scene, &world, &materials, &stl_dirs)?;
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
        let compartments = visuals.objects.iter().all(|&n| n <= MANY_OBJECTS);
        let mut history = History::default();
        history.record(&world);
        Ok(App {
            scene,
            world,
            visuals,
            materials,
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
                compartments,
                frame_all: false,
            },
            history,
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
        self.visuals = build_visuals(root, &self.scene, &world, &self.materials, &self.stl_dirs)?;
        self.world = world;
        self.history.clear();
        self.history.record(&self.world);
        c.follow = c.follow.min(self.scene.spec.vessels.len() - 1);
        c.ropes = self.world.load_models().map(|l| l.initial_length).collect();
        c.frame_all = true;
        Ok(())
    }

    /// One step of the world, sampling the plots' history.
    fn step(&mut self) -> Result<()> {
        self.world.step()?;
        self.history.record(&self.world);
        Ok(())
    }

    fn advance_to(&mut self, t: f64) -> Result<()> {
        while self.world.time() + 0.5 * self.world.dt() < t {
            self.step()?;
        }
        Ok(())
    }

    /// Poses the scene graph and sets the shader's frame state (waves at the world's time,
    /// the wave fade about the camera's target).
    fn update_visuals(&mut self, camera: &OrbitCamera3d) {
        self.visuals.update(&self.world, self.controls.compartments);
        let mut f = self.materials.frame.borrow_mut();
        f.set_sea(&self.world.sea, self.world.time());
        // Far cells of the sea grid are coarse: the waves fade out from a few of the shortest
        // wavelengths around where the camera looks.
        let k_max = self
            .world
            .sea
            .components
            .iter()
            .map(|w| w.k)
            .fold(0.0, f64::max);
        let fade = if k_max > 0.0 {
            (4.0 * std::f64::consts::TAU / k_max).clamp(80.0, 700.0) as f32
        } else {
            700.0
        };
        let at = camera.at();
        f.fade = [at.x, at.y, fade, 2.5 * fade];
    }

    /// The dashboard: HUD and controls, and the plots.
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
                for (i, m) in w.vessel_models().enumerate() {
                    let mo = m.motions(&w.vessel_state(i));
                    ui.label(format!(
                        "{}: heave {:+.2} m  roll {:+.2}°  pitch {:+.2}°",
                        m.id,
                        mo[0],
                        mo[1].to_degrees(),
                        mo[2].to_degrees()
                    ));
                }
                for (i, l) in w.load_models().enumerate() {
                    ui.label(format!(
                        "{}: swing {:.2}°, rope {:.2} m, tension {:.1} kN",
                        l.id,
                        swing_deg(w, i),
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
                    if ui.button("frame all (f)").clicked() {
                        c.frame_all = true;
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
                ui.checkbox(&mut c.compartments, "decks and compartments (c)");
                let n = c.scales.len();
                ui.add(
                    egui::Slider::new(&mut c.follow, 0..=n.saturating_sub(1))
                        .text("plotted vessel (v)"),
                );
                if let Some(s) = c.scales.get_mut(c.follow) {
                    ui.label("scale of the plotted vessel (re-floated on release)");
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
        let follow = c.follow.min(w.vessel_models().count().saturating_sub(1));
        let vessel = w
            .vessel_models()
            .nth(follow)
            .map_or(String::new(), |m| m.id.clone());
        let loads: Vec<String> = w.load_models().map(|l| l.id.clone()).collect();
        let history = &self.history;
        // The plots take at most about a third of the width and half of the height.
        let screen = ctx.content_rect();
        let width = (0.3 * screen.width()).clamp(150.0, 300.0);
        let plots = 3 + 2 * loads.len();
        let height = ((0.5 * screen.height() - 30.0) / plots as f32 - 18.0).clamp(14.0, 46.0);
        egui::Window::new("plots, last 60 s")
            .anchor(egui::Align2::RIGHT_BOTTOM, [-8.0, -8.0])
            .resizable(false)
            .show(ctx, |ui| {
                ui.set_width(width);
                history.ui(ui, follow, &vessel, &loads, height);
            });
        for (i, r) in rope_changes {
            self.world.set_rope_length(i, r);
        }
    }

    /// The mean position of the vessels (world, m), which the camera follows.
    fn camera_target(&self) -> Vec3 {
        let n = self.world.vessel_models().count().max(1) as f32;
        (0..self.world.vessel_models().count())
            .map(|i| vec_to_glam(&self.world.vessel_state(i).position))
            .fold(Vec3::ZERO, |a, p| a + p / n)
    }

    /// A camera that frames every vessel: it looks at the middle of their hulls' bounding
    /// box from the port quarter, far enough for the box's enclosing sphere to fit the
    /// narrower field of view of a `aspect` (width / height) picture.
    fn framing_camera(&self, aspect: f32) -> OrbitCamera3d {
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for (i, r) in self.visuals.radii.iter().enumerate() {
            let p = vec_to_glam(&self.world.vessel_state(i).position);
            lo = lo.min(p - Vec3::splat(*r));
            hi = hi.max(p + Vec3::splat(*r));
        }
        let mut at = 0.5 * (lo + hi);
        at.z = 0.0;
        let radius = (0.5 * (hi - lo).truncate().length()).max(10.0);
        let half = (0.5 * FOV).min((aspect * (0.5 * FOV).tan()).atan());
        let dist = 0.8 * radius / half.sin()
            * std::env::var("KEEL_DEBUG_ZOOM")
                .ok()
                .and_then(|z| z.parse::<f32>().ok())
                .unwrap_or(1.0);
        let eye = at + Vec3::new(-0.9, -0.8, 0.75).normalize() * dist;
        let mut cam = OrbitCamera3d::new_with_frustum(FOV, 0.5, 8000.0, eye, at);
        cam.set_up_axis(Vec3::Z);
        cam
    }
}

/// Opens the viewer (or renders offscreen) for a scene.
pub fn view(scene_path: &Path, opts: &ViewOptions) -> Result<String> {
    kiss3d::pollster::block_on(run(scene_path, opts))
}

/// Whether the device renders on the CPU (Mesa's llvmpipe, lavapipe): then no multisampling.
fn software_device() -> bool {
    Context::get().adapter.get_info().device_type == wgpu::DeviceType::Cpu
}

/// Writes PNGs on a thread of their own, so that encoding overlaps rendering.
struct PngWriter {
    tx: Option<std::sync::mpsc::SyncSender<(image25::RgbImage, PathBuf)>>,
    handle: Option<std::thread::JoinHandle<Result<()>>>,
}

impl PngWriter {
    fn new() -> PngWriter {
        let (tx, rx) = std::sync::mpsc::sync_channel::<(image25::RgbImage, PathBuf)>(2);
        let handle = std::thread::spawn(move || {
            for (img, file) in rx {
                img.save(&file).map_err(|e| Error::Output {
                    what: file.display().to_string(),
                    reason: e.to_string(),
                })?;
            }
            Ok(())
        });
        PngWriter {
            tx: Some(tx),
            handle: Some(handle),
        }
    }

    fn send(&mut self, img: image25::RgbImage, file: PathBuf) -> Result<()> {
        let sent = self
            .tx
            .as_ref()
            .is_some_and(|tx| tx.send((img, file)).is_ok());
        if sent { Ok(()) } else { self.finish() }
    }

    /// Waits for every queued PNG and returns the first error.
    fn finish(&mut self) -> Result<()> {
        self.tx = None;
        match self.handle.take() {
            Some(h) => h.join().unwrap_or_else(|_| {
                Err(Error::Output {
                    what: "PNG writer".into(),
                    reason: "the writer thread panicked".into(),
                })
            }),
            None => Ok(()),
        }
    }
}

async fn run(scene_path: &Path, opts: &ViewOptions) -> Result<String> {
    let started = std::time::Instant::now();
    let scene = crate::scene::load(scene_path, &opts.sets)?;
    let (w, h) = opts.size;
    let aspect = w as f32 / h.max(1) as f32;
    let profile = std::env::var_os("KEEL_VIEW_PROFILE").is_some();
    if opts.screenshot.is_some() || opts.record.is_some() {
        // The surface provides the device and kiss3d's scene graph; the frames are drawn by
        // `Renderer` into its own picture.
        let surface = OffscreenSurface::new(w, h).await;
        let mut renderer = Renderer::new(1);
        let mut root = SceneNode3d::empty();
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
        let mut writer = PngWriter::new();
        let mut first: Option<(f64, std::time::Instant)> = None;
        let scale = surface.window().scale_factor() as f32;
        // Each frame's simulation runs while the previous frame is drawn and read back.
        let mut ahead = false;
        let mut sim_ms = 0.0;
        let mut frames = frames.into_iter().peekable();
        while let Some((t, file)) = frames.next() {
            let t0 = std::time::Instant::now();
            if !ahead {
                app.advance_to(t)?;
                sim_ms = t0.elapsed().as_secs_f64() * 1e3;
            }
            let mut camera = app.framing_camera(aspect);
            app.update_visuals(&camera);
            app.visuals
                .queue_lines(&app.world, &mut renderer.lines, camera.eye());
            let view = renderer.offscreen_view((w, h));
            let mut layers = app.visuals.groups.clone();
            // egui lays a window out on its first pass and shows it from the second.
            let passes = if first.is_none() { 2 } else { 1 };
            renderer.draw(
                &view,
                (w, h),
                scale,
                surface.window().canvas(),
                &mut camera,
                &mut root,
                &mut layers,
                material::display(DEEP),
                passes,
                |ctx| app.dashboard(ctx, false),
            );
            renderer.begin_read_back();
            let t1 = std::time::Instant::now();
            ahead = match frames.peek() {
                Some((next, _)) => {
                    app.advance_to(*next)?;
                    true
                }
                None => false,
            };
            let next_sim_ms = t1.elapsed().as_secs_f64() * 1e3;
            writer.send(renderer.finish_read_back(), file)?;
            if profile {
                eprintln!(
                    "frame at t = {t:.2} s: simulation {sim_ms:.1} ms, {}; {:.1} ms in all",
                    renderer.timings,
                    t0.elapsed().as_secs_f64() * 1e3,
                );
            }
            sim_ms = next_sim_ms;
            if first.is_none() {
                first = Some((started.elapsed().as_secs_f64(), std::time::Instant::now()));
            }
        }
        writer.finish()?;
        let (first_s, after_first) = first.expect("at least one frame");
        let rest = after_first.elapsed().as_secs_f64();
        let rate = if count > 1 {
            format!(", then {:.1} frames/s", (count - 1) as f64 / rest.max(1e-9))
        } else {
            String::new()
        };
        return Ok(format!(
            "{count} frame(s) written (first frame after {first_s:.2} s{rate}; {:.2} s in all)",
            started.elapsed().as_secs_f64()
        ));
    }
    let setup = CanvasSetup {
        samples: NumSamples::One,
        ..Default::default()
    };
    let mut window =
        Window::new_with_setup(&format!("keel: {}", scene.spec.name), w, h, setup).await;
    let mut renderer = Renderer::new(if software_device() { 1 } else { 4 });
    let mut root = SceneNode3d::empty();
    let mut app = App::new(scene, &mut root, opts.stl_dirs.clone())?;
    let mut camera = app.framing_camera(aspect);
    let mut last = std::time::Instant::now();
    let mut acc = 0.0;
    let mut followed = app.camera_target();
    let mut frames = 0usize;
    let mut first: Option<(f64, std::time::Instant, f64)> = None;
    let mut close = false;
    while !close {
        window.canvas_mut().poll_events();
        let scale = window.scale_factor() as f32;
        for ev in window.events().iter() {
            let event = ev.value;
            if event.is_mouse_event() {
                renderer.ui_event(&event, scale, window.cursor_pos());
                if renderer.ui_wants_pointer() {
                    continue;
                }
            }
            match event {
                WindowEvent::Close | WindowEvent::Key(Key::Escape, Action::Release, _) => {
                    close = true;
                }
                WindowEvent::Key(key, Action::Press, _) => {
                    let c = &mut app.controls;
                    match key {
                        Key::Space => c.paused = !c.paused,
                        Key::N => c.step_once = true,
                        Key::R => c.reset = true,
                        Key::Equals | Key::Add => c.speed *= 2.0,
                        Key::Minus | Key::Subtract => c.speed /= 2.0,
                        Key::F => c.frame_all = true,
                        Key::V => c.follow = (c.follow + 1) % c.scales.len().max(1),
                        Key::C => c.compartments = !c.compartments,
                        _ => camera.handle_event(window.canvas(), &event),
                    }
                }
                _ => camera.handle_event(window.canvas(), &event),
            }
        }
        if close || window.should_close() || opts.duration.is_some_and(|d| app.world.time() >= d) {
            break;
        }
        app.apply(&mut root)?;
        let now = std::time::Instant::now();
        let frame = now.duration_since(last).as_secs_f64();
        last = now;
        if frames > 0 {
            app.fps_estimate = if app.fps_estimate == 0.0 {
                1.0 / frame.max(1e-3)
            } else {
                0.9 * app.fps_estimate + 0.1 / frame.max(1e-3)
            };
        }
        let t0 = std::time::Instant::now();
        let dt = app.world.dt();
        if app.controls.step_once {
            app.step()?;
            app.controls.step_once = false;
        } else if !app.controls.paused && frames > 0 {
            // Real time down to 2 frames/s; below that the simulation slows down rather than
            // jumping ahead by more than half a second a frame.
            acc += frame.min(0.5) * app.controls.speed;
            while acc >= dt {
                app.step()?;
                acc -= dt;
            }
        }
        let t1 = std::time::Instant::now();
        let target = app.camera_target();
        if app.controls.frame_all {
            camera = app.framing_camera(aspect);
            app.controls.frame_all = false;
        } else {
            camera.set_at(camera.at() + (target - followed));
        }
        followed = target;
        app.update_visuals(&camera);
        app.visuals
            .queue_lines(&app.world, &mut renderer.lines, camera.eye());
        // A just-opened window may not be presentable yet: then this frame is skipped.
        let Some(picture) = window.canvas().get_current_texture() else {
            continue;
        };
        let view = picture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let size = window.canvas().size();
        let mut layers = app.visuals.groups.clone();
        renderer.draw(
            &view,
            size,
            scale,
            window.canvas(),
            &mut camera,
            &mut root,
            &mut layers,
            SKY,
            if frames == 0 { 2 } else { 1 },
            |ctx| app.dashboard(ctx, true),
        );
        let t2 = std::time::Instant::now();
        window.canvas().present(picture);
        if profile {
            eprintln!(
                "frame {frames} at t = {:.2} s: simulation {:.1} ms, {}, present {:.1} ms",
                app.world.time(),
                (t1 - t0).as_secs_f64() * 1e3,
                renderer.timings,
                t2.elapsed().as_secs_f64() * 1e3,
            );
        }
        frames += 1;
        if first.is_none() {
            first = Some((
                started.elapsed().as_secs_f64(),
                std::time::Instant::now(),
                app.world.time(),
            ));
            last = std::time::Instant::now();
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let (first_s, after_first, t_first) = first.unwrap_or((wall, std::time::Instant::now(), 0.0));
    let since = after_first.elapsed().as_secs_f64().max(1e-9);
    Ok(format!(
        "{}: closed at t = {:.2} s after {frames} frames in {wall:.2} s (first frame after {first_s:.2} s, then {:.1} frames/s, simulated {:.2} s per second)",
        app.scene.spec.name,
        app.world.time(),
        frames.saturating_sub(1) as f64 / since,
        (app.world.time() - t_first) / since
    ))
}
