//! The library's seams, used from outside the crate as a Rust program would: a scene in code,
//! a custom force model, a custom sink, the ship model's inertia, the engine parameters, and
//! the layering of the source tree.

use std::path::Path;

use approx::assert_relative_eq;
use keel::channel::{Channels, Sink};
use keel::force_model::{ForceContext, ForceModel};
use keel::forces::Wrench;
use keel::runner::{TimeSeries, build_world, simulate, simulate_into};
use keel::scene::{InitialSpec, Scene, SceneSpec, VesselSpec, WavesSpec};
use keel::ship_model::{LoadedShip, ShipOptions};
use keel::vessel::{Damping, MotionMode};
use nalgebra::Vector3;
use serde_json::json;

use crate::common::repo;

fn barge() -> String {
    repo("specs/vesseljs/barge.json").display().to_string()
}

#[test]
fn a_scene_built_in_code_equals_the_same_scene_read_from_json() {
    let mut spec = SceneSpec::new("decay", 0.01, 20.0);
    spec.environment.waves = Some(WavesSpec::Regular {
        amplitude_m: 0.5,
        period_s: 7.0,
        heading_deg: 90.0,
        phase_deg: 0.0,
    });
    spec.vessels.push(VesselSpec {
        initial: InitialSpec {
            heave_m: 0.2,
            ..InitialSpec::default()
        },
        damping: Damping {
            roll_ratio: Some(0.1),
            ..Damping::default()
        },
        motion: MotionMode::Free,
        ..VesselSpec::new("barge", &barge())
    });
    let in_code = Scene::from_spec(spec, "<code>", Path::new(".")).unwrap();
    let text = json!({
        "name": "decay",
        "environment": { "waves": { "type": "regular", "amplitude_m": 0.5, "period_s": 7.0, "heading_deg": 90 } },
        "vessels": [{ "id": "barge", "spec": barge(), "initial": { "heave_m": 0.2 }, "damping": { "roll_ratio": 0.1 }, "motion": "free" }],
        "simulation": { "dt_s": 0.01, "duration_s": 20 }
    })
    .to_string();
    let from_json = Scene::from_json_str(&text, "<code>", Path::new("."), &[]).unwrap();
    assert_eq!(in_code, from_json);
    // And the same checks: a bad value in code is refused with its JSON path.
    let mut bad = in_code.spec.clone();
    bad.vessels[0].damping.roll_ratio = Some(-1.0);
    let e = Scene::from_spec(bad, "<code>", Path::new(".")).unwrap_err();
    assert!(
        e.to_string().contains("vessels[0].damping.roll_ratio"),
        "{e}"
    );
    assert_eq!(e.exit_code(), 2);
}

/// A constant world-frame force that counts its evaluations and steps.
struct Push {
    force: Vector3<f64>,
    evaluations: usize,
    steps: std::sync::Arc<std::sync::atomic::AtomicUsize>,
}

impl ForceModel for Push {
    fn name(&self) -> &str {
        "push"
    }

    fn wrench(&mut self, _cx: &ForceContext) -> Wrench {
        self.evaluations += 1;
        Wrench {
            force: self.force,
            torque: Vector3::zeros(),
        }
    }

    fn after_step(&mut self, _cx: &ForceContext) {
        self.steps
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
}

#[test]
fn a_force_model_from_outside_the_crate_moves_a_vessel_as_f_equals_ma() {
    // The barge in still water, with no surge damping: a constant surge force F accelerates
    // it at F/(m + A11) (the calm-water pressure on the hull is vertical, so nothing else acts
    // along x).
    let mut spec = SceneSpec::new("push", 0.01, 10.0);
    spec.vessels.push(VesselSpec {
        damping: Damping {
            surge_n_s_m: Some(0.0),
            ..Damping::default()
        },
        ..VesselSpec::new("barge", &barge())
    });
    let scene = Scene::from_spec(spec, "<code>", Path::new(".")).unwrap();
    let mut world = build_world(&scene).unwrap();
    let m = world.vessel_models().next().unwrap();
    let inertia = m.mass + m.added_mass[0];
    let f = 0.05 * m.mass; // 0.05 m/s² on the dry mass
    let steps = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    world
        .add_force_model(
            0,
            Box::new(Push {
                force: Vector3::new(f, 0.0, 0.0),
                evaluations: 0,
                steps: steps.clone(),
            }),
        )
        .unwrap();
    assert_eq!(world.force_model_names(0).last().unwrap(), "push");
    assert!(
        world
            .add_force_model(1, Box::new(keel::force_model::Gyroscopic))
            .is_err()
    );
    let x0 = world.vessel_xy(0).x;
    let (ts, err) = simulate(&mut world, 10.0, 0.1, |_| {});
    assert!(err.is_none(), "{err:?}");
    // Every step told the model of the new state.
    assert_eq!(steps.load(std::sync::atomic::Ordering::Relaxed), 1000);
    let t = ts.column("t_s").unwrap();
    let x = ts.column("barge.x_m").unwrap();
    let a = f / inertia;
    let expected = 0.5 * a * t.last().unwrap().powi(2);
    // f32 positions of a 10 m drift (1e-6 relative) and the explicit surge correction's
    // one-step lag (dt/T = 1e-3 of the distance): within 0.5 %.
    assert_relative_eq!(x.last().unwrap() - x0, expected, max_relative = 5e-3);
    // Without the push the barge stays put (the force is the model's, not the engine's).
    let mut still = build_world(&scene).unwrap();
    let (ts, _) = simulate(&mut still, 10.0, 0.1, |_| {});
    let x = ts.column("barge.x_m").unwrap();
    assert!((x.last().unwrap() - x0).abs() < 1e-3 * expected);
}

/// A sink that keeps what it is handed.
#[derive(Default)]
struct Keep {
    channels: Option<Channels>,
    rows: Vec<Vec<f64>>,
    finished: bool,
}

impl Sink for Keep {
    fn begin(&mut self, channels: &Channels) -> keel::Result<()> {
        self.channels = Some(channels.clone());
        Ok(())
    }

    fn row(&mut self, row: &[f64]) -> keel::Result<()> {
        self.rows.push(row.to_vec());
        Ok(())
    }

    fn finish(&mut self) -> keel::Result<()> {
        self.finished = true;
        Ok(())
    }
}

#[test]
fn a_custom_sink_receives_every_channel_of_every_sample() {
    // A ship with a load: vessel and load channels.
    let scene = keel::scene::load(&repo("scenes/aframe_lift.json"), &[]).unwrap();
    let mut world = build_world(&scene).unwrap();
    let mut keep = Keep::default();
    let mut series = TimeSeries::default();
    let (rows, err) = simulate_into(
        &mut world,
        2.0,
        0.1,
        |_| {},
        &mut [&mut keep, &mut series],
        None,
    );
    assert!(err.is_none(), "{err:?}");
    assert_eq!(rows, 21);
    assert!(keep.finished);
    let channels = keep.channels.unwrap();
    let names = channels.names();
    assert_eq!(names, keel::runner::header(&world));
    assert_eq!(names, series.header);
    // Every vessel and load quantity is a channel, with its unit.
    let n_v = world.vessel_models().count();
    let n_l = world.load_models().count();
    assert!(n_l >= 1);
    assert_eq!(names.len(), 1 + 6 * n_v + 11 * n_l);
    for c in &channels.list {
        assert!(
            c.name == "t_s"
                || c.name
                    .ends_with(&format!("_{}", c.unit.to_lowercase().replace('/', "_"))),
            "{}: unit {}",
            c.name,
            c.unit
        );
    }
    assert_eq!(keep.rows.len(), rows);
    assert_eq!(keep.rows, series.rows);
    assert!(keep.rows.iter().all(|r| r.len() == names.len()));
}

#[test]
fn the_inertia_of_a_ship_does_not_depend_on_the_mesh_refinement() {
    let path = repo("specs/vesseljs/PX121.json");
    let load = |refinement| {
        LoadedShip::load(
            &path,
            &ShipOptions {
                refinement,
                ..ShipOptions::default()
            },
        )
        .unwrap()
    };
    let (a, b, c) = (load(1), load(2), load(4));
    assert_eq!(a.weights, b.weights);
    assert_eq!(b.weights, c.weights);
    // The meshes differ (that is what refinement is for).
    assert!(c.model.mesh.triangles.len() > a.model.mesh.triangles.len());
    // And from the command line: hydro at refinement 1 and 3 reports the same radii.
    let radii = |r: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_keel"))
            .args(["hydro", path.to_str().unwrap(), "--json", "--refinement", r])
            .output()
            .unwrap();
        assert!(out.status.success());
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["radii_of_gyration_m"].clone()
    };
    assert_eq!(radii("1"), radii("3"));
}

#[test]
fn engine_parameters_come_from_the_scene_and_are_checked() {
    let base = json!({
        "name": "p",
        "vessels": [{ "id": "barge", "spec": barge(), "initial": { "heave_m": 0.3 } }],
        "simulation": { "dt_s": 0.01, "duration_s": 5 }
    });
    // A divergence speed below the decay's heave velocity stops the run, naming it.
    let mut v = base.clone();
    v["simulation"]["engine"] = json!({ "max_speed_m_s": 0.01 });
    let scene = Scene::from_value(v, "<test>", Path::new("."), &[]).unwrap();
    assert_relative_eq!(scene.spec.simulation.engine.max_speed_m_s, 0.01);
    let mut w = build_world(&scene).unwrap();
    let (_, err) = simulate(&mut w, 5.0, 0.1, |_| {});
    let e = err.expect("a 0.3 m heave decay moves faster than 1 cm/s");
    assert!(e.to_string().contains("diverged"), "{e}");
    // Out of range and unknown keys are refused with their path.
    for (engine, path) in [
        (
            json!({ "rope_slack_m": -1 }),
            "simulation.engine.rope_slack_m",
        ),
        (
            json!({ "added_mass_bound": 2 }),
            "simulation.engine.added_mass_bound",
        ),
        (json!({ "speed": 1 }), "simulation.engine"),
        (json!([1]), "simulation.engine"),
    ] {
        let mut v = base.clone();
        v["simulation"]["engine"] = engine;
        let e = Scene::from_value(v, "<test>", Path::new("."), &[]).unwrap_err();
        assert!(e.to_string().contains(path), "{e}");
        assert_eq!(e.exit_code(), 2);
    }
}

/// Modules of the library from the bottom up: a module may use only modules before it
/// (ARCHITECTURE.md, "Layering"). Files are named by their path under `src/`.
const LAYERS: [&str; 31] = [
    "units",
    "error",
    "polygon",
    "lanes",
    "engine",
    "convert",
    "hull",
    "waves",
    "hydrostatics/offsets",
    "ship",
    "spec",
    "scaling",
    "bem",
    "loading",
    "weights",
    "hydrostatics",
    "ship_model",
    "motion",
    "forces",
    "vessel",
    "force_model",
    "hook_load",
    "sim",
    "channel",
    "record",
    "report",
    "analysis",
    "scene",
    "runner",
    "sweep",
    "viewer",
];

/// The layer of a module path (`hydrostatics::offsets` → its own layer, else the top module).
fn layer_of(path: &str) -> Option<usize> {
    let parts: Vec<&str> = path.split("::").collect();
    if parts.len() > 1 {
        let sub = format!("{}/{}", parts[0], parts[1]);
        if let Some(k) = LAYERS.iter().position(|l| *l == sub) {
            return Some(k);
        }
    }
    LAYERS.iter().position(|l| *l == parts[0])
}

/// The layering and engine-placement violations of one source file (`rel` is its path under
/// `src/`).
fn violations(rel: &str, text: &str) -> Vec<String> {
    let module = rel
        .trim_end_matches(".rs")
        .trim_end_matches("/mod")
        .to_string();
    let own =
        layer_of(&module.replace('/', "::")).unwrap_or_else(|| panic!("{rel}: not in LAYERS"));
    let top = module.split('/').next().unwrap().to_string();
    let mut bad = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.trim_start();
        if code.starts_with("//") {
            continue;
        }
        for (k, _) in code.match_indices("crate::") {
            let rest: String = code[k + 7..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let target = rest.trim_end_matches(':');
            if target.split("::").next() == Some(top.as_str()) {
                continue;
            }
            // Items of lib.rs itself (Error, Result) have no layer.
            if let Some(t) = layer_of(target)
                && t >= own
            {
                bad.push(format!("{rel}:{}: uses crate::{target}", n + 1));
            }
        }
        let engine_ok = if code.contains("rapier3d") || code.contains("parry3d") {
            top == "sim"
        } else if code.contains("kiss3d") {
            top == "viewer"
        } else if code.contains("glamx") {
            matches!(top.as_str(), "sim" | "viewer" | "convert")
        } else {
            true
        };
        if !engine_ok {
            bad.push(format!("{rel}:{}: {code}", n + 1));
        }
    }
    bad
}

#[test]
fn the_layering_check_finds_an_upward_use_and_an_engine_out_of_place() {
    let text = "//! docs may name crate::runner\nuse crate::waves::Sea;\nuse crate::runner::build_world;\nuse rapier3d::prelude::*;\n";
    let bad = violations("forces/mod.rs", text);
    assert_eq!(bad.len(), 2, "{bad:?}");
    assert!(bad[0].contains("crate::runner::build_world"));
    assert!(bad[1].contains("rapier3d"));
    assert!(
        violations(
            "sim/mod.rs",
            "use rapier3d::prelude::*;\nuse crate::forces::Wrench;"
        )
        .is_empty()
    );
}

#[test]
fn no_module_uses_one_above_it_and_engines_stay_in_their_layer() {
    let src = repo("src");
    let mut files = Vec::new();
    let mut stack = vec![src.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    let mut bad = Vec::new();
    for f in files {
        let rel = f
            .strip_prefix(&src)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        // The binary sits above the whole library; lib.rs only declares the modules.
        if rel.starts_with("bin/") || rel == "lib.rs" {
            continue;
        }
        bad.extend(violations(&rel, &std::fs::read_to_string(&f).unwrap()));
    }
    assert!(bad.is_empty(), "layering broken:\n{}", bad.join("\n"));
}

#[test]
fn a_scenes_vessels_are_checked_before_a_world_is_built() {
    // `runner::check_vessels` reads each ship and BEM database as `build_world` does, so a
    // scene can be refused before a run (the Python package's Scene does this when made).
    let scenes = crate::common::repo("scenes");
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(scenes.join(name)).unwrap()).unwrap()
    };
    let check = |v: serde_json::Value| {
        let scene = Scene::from_value(v, "scene.json", &scenes, &[]).unwrap();
        keel::runner::check_vessels(&scene)
    };
    // As shipped: accepted (a fleet, and a hull with a database).
    check(read("multibody_regular_waves.json")).unwrap();
    check(read("bem_box_free_decay.json")).unwrap();
    let mut bem = read("bem_box_free_decay.json");
    bem["vessels"][0]["hydrodynamics"]["database"] = "no_such.nc".into();
    let e = check(bem).unwrap_err().to_string();
    assert!(e.contains("vessels[0].hydrodynamics.database"), "{e}");
    // The second of two vessels of one design, with a fill of its own that does not exist:
    // read on its own, and named by its own index.
    let mut fleet = read("multibody_regular_waves.json");
    let mut second = fleet["vessels"][0].clone();
    second["id"] = "other".into();
    second["position_m"] = serde_json::json!([0.0, 300.0]);
    second["fill"] = serde_json::json!({ "nope": 0.5 });
    fleet["vessels"].as_array_mut().unwrap().push(second);
    let n = fleet["vessels"].as_array().unwrap().len() - 1;
    let e = check(fleet).unwrap_err().to_string();
    assert!(e.contains(&format!("vessels[{n}].fill.nope")), "{e}");
}
