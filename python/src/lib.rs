//! `keel._keel`: the Python binding's native module (PyO3). Thin over the library: values go
//! in as Python numbers, strings and lists, and come out as JSON text (the same keys as the
//! command line's `--json`), lists of floats, or native classes; the pure-Python package
//! `keel` (python/keel/) turns them into dicts, NumPy arrays and exceptions. Python lives only
//! in this crate.

use std::path::{Path, PathBuf};

use keel::analysis::{self, Pose, Rao, RaoSettings};
use keel::error::Error;
use keel::scaling::ScaleFactors;
use keel::ship_model::{LoadedShip, ShipOptions};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    _keel,
    KeelError,
    PyException,
    "An error of keel (translated by keel/__init__.py)."
);

/// The error as (kind, message, file, path, time_s, body) for the Python side.
fn py_err(e: Error) -> PyErr {
    let msg = e.to_string();
    let (kind, file, path) = match &e {
        Error::Spec { file, path, .. } => ("input", Some(file.clone()), Some(path.clone())),
        Error::Json { file, .. } => ("input", Some(file.clone()), None),
        Error::Input { what, .. } => ("input", None, Some(what.clone())),
        Error::Io { path, .. } => ("input", Some(path.display().to_string()), None),
        Error::Physics(_) => ("physics", None, None),
        Error::Simulation(_) | Error::Interrupted(_) | Error::BatchInterrupted(_) => {
            ("simulation", None, None)
        }
        Error::Output { what, .. } => ("output", Some(what.clone()), None),
    };
    // A simulation error names the time ("at t = 3.140 s") and the body ("vessel psv", "load
    // hook") in its message.
    let time_s = msg.split("at t = ").nth(1).and_then(|r| {
        r.split_whitespace()
            .next()
            .and_then(|x| x.trim_end_matches(',').parse::<f64>().ok())
    });
    let body = ["vessel ", "load "].iter().find_map(|k| {
        msg.find(k).map(|i| {
            msg[i..]
                .split_whitespace()
                .take(2)
                .collect::<Vec<_>>()
                .join(" ")
        })
    });
    KeelError::new_err((kind, msg, file, path, time_s, body))
}

/// A GZ curve for Python: (report JSON, heel deg, GZ m, trim deg).
type GzArrays = (String, Vec<f64>, Vec<f64>, Vec<f64>);
/// A run for Python: (column names, units, rows flattened row-major, summary JSON).
type RunArrays = (Vec<String>, Vec<String>, Vec<f64>, String);

fn rao_settings(speed_kn: f64, amplitude_m: f64, roll_damping_pct: f64) -> RaoSettings {
    RaoSettings {
        speed_kn,
        amplitude_m,
        roll_damping_pct,
        ..RaoSettings::default()
    }
}

fn json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v).expect("reports serialise")
}

/// A ship in its loading condition.
#[pyclass(module = "keel._keel", frozen)]
struct Ship {
    loaded: LoadedShip,
}

#[pymethods]
impl Ship {
    /// Floating condition and hydrostatics (JSON, the keys of `keel hydro --json`).
    fn floating_condition(&self) -> PyResult<String> {
        analysis::hydro_floating(&self.loaded)
            .map(|r| json(&r))
            .map_err(py_err)
    }

    /// Hydrostatics at a draft (m) and pose (JSON, the keys of `keel hydro --draft --json`).
    #[pyo3(signature = (draft, heel_deg=0.0, trim_deg=0.0, kg=None))]
    fn hydrostatics(
        &self,
        draft: f64,
        heel_deg: f64,
        trim_deg: f64,
        kg: Option<f64>,
    ) -> PyResult<String> {
        let t = analysis::check_draft(self.loaded.ship(), draft, "draft").map_err(py_err)?;
        let pose = (heel_deg != 0.0 || trim_deg != 0.0).then_some(Pose { heel_deg, trim_deg });
        analysis::hydro_at_draft(&self.loaded, t, pose, kg)
            .map(|r| json(&r))
            .map_err(py_err)
    }

    /// The GZ curve: (report JSON, heel deg, GZ m, trim deg).
    #[pyo3(signature = (max_heel_deg=60.0, step_deg=1.0))]
    fn gz(&self, py: Python<'_>, max_heel_deg: f64, step_deg: f64) -> PyResult<GzArrays> {
        let l = &self.loaded;
        let (rep, curve) = py
            .detach(|| analysis::gz(l, max_heel_deg, step_deg))
            .map_err(py_err)?;
        let heel = curve.points.iter().map(|p| p.heel.to_degrees()).collect();
        let gz = curve.points.iter().map(|p| p.gz).collect();
        let trim = curve.points.iter().map(|p| p.trim.to_degrees()).collect();
        Ok((json(&rep), heel, gz, trim))
    }

    /// The weights (JSON): total mass, CG, inertia, lightship, deadweight and the components.
    fn weights(&self) -> String {
        let w = &self.loaded.weights;
        let v = serde_json::json!({
            "mass_kg": w.mass,
            "cg_m": [w.cg.x, w.cg.y, w.cg.z],
            "inertia_kg_m2": (0..3).map(|i| (0..3).map(|j| w.inertia[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
            "lightship_kg": w.lightship,
            "deadweight_kg": w.deadweight,
            "components": w.components.iter().map(|c| serde_json::json!({
                "name": c.name, "mass_kg": c.mass, "cg_m": [c.cg.x, c.cg.y, c.cg.z],
            })).collect::<Vec<_>>(),
        });
        v.to_string()
    }

    /// The ship's name.
    #[getter]
    fn name(&self) -> String {
        self.loaded.ship().name.clone()
    }
}

/// Loads a Vessel.js ship spec with optional fills (name → fraction) and scale factors.
#[pyfunction]
#[pyo3(signature = (path, fill=None, scale=None))]
fn load_ship(
    py: Python<'_>,
    path: PathBuf,
    fill: Option<Vec<(String, f64)>>,
    scale: Option<(f64, f64, f64)>,
) -> PyResult<Ship> {
    let mut opts = ShipOptions {
        fills: fill.unwrap_or_default(),
        ..ShipOptions::default()
    };
    if let Some((length, beam, draft)) = scale {
        opts.scale = ScaleFactors {
            length,
            beam,
            draft,
        };
    }
    let loaded = py
        .detach(|| LoadedShip::load(&path, &opts))
        .map_err(py_err)?;
    Ok(Ship { loaded })
}

/// Jensen closed-form responses in a regular wave (JSON, the keys of `keel rao --json`).
#[pyfunction]
#[pyo3(signature = (ship, period_s, heading_deg, speed_kn=0.0, amplitude_m=1.0, roll_damping_pct=20.0))]
fn rao(
    ship: &Ship,
    period_s: f64,
    heading_deg: f64,
    speed_kn: f64,
    amplitude_m: f64,
    roll_damping_pct: f64,
) -> PyResult<String> {
    let settings = rao_settings(speed_kn, amplitude_m, roll_damping_pct);
    let h = analysis::check_heading("heading_deg", heading_deg).map_err(py_err)?;
    let p = analysis::check_period(period_s).map_err(py_err)?;
    let r = Rao::new(&ship.loaded, settings).map_err(py_err)?;
    r.point(p, h).map(|x| json(&x)).map_err(py_err)
}

/// Response curves over headings and periods (shortest, longest, step): JSON of the points.
#[pyfunction]
#[pyo3(signature = (ship, headings_deg, periods_s, speed_kn=0.0, amplitude_m=1.0, roll_damping_pct=20.0))]
fn rao_sweep(
    ship: &Ship,
    headings_deg: Vec<f64>,
    periods_s: Vec<f64>,
    speed_kn: f64,
    amplitude_m: f64,
    roll_damping_pct: f64,
) -> PyResult<String> {
    let settings = rao_settings(speed_kn, amplitude_m, roll_damping_pct);
    let r = Rao::new(&ship.loaded, settings).map_err(py_err)?;
    let s = r.sweep(&headings_deg, &periods_s).map_err(py_err)?;
    Ok(serde_json::json!({
        "headings_deg": s.headings_deg,
        "periods_s": s.periods_s,
        "points": s.points,
    })
    .to_string())
}

fn scene_of(
    text: &str,
    file: &str,
    dir: &str,
    sets: &[String],
) -> Result<keel::scene::Scene, Error> {
    keel::scene::Scene::from_json_str(text, file, Path::new(dir), sets)
}

/// Checks a scene (JSON text, its file name for errors, the folder its paths are relative to,
/// `--set` overrides); returns its name.
#[pyfunction]
fn check_scene(text: &str, file: &str, dir: &str, sets: Vec<String>) -> PyResult<String> {
    scene_of(text, file, dir, &sets)
        .map(|s| s.spec.name.clone())
        .map_err(py_err)
}

/// Runs a scene: (column names, units, rows flattened row-major, summary JSON). The GIL is
/// released while it runs.
#[pyfunction]
#[pyo3(signature = (text, file, dir, sets, duration_s=None))]
fn run_scene(
    py: Python<'_>,
    text: &str,
    file: &str,
    dir: &str,
    mut sets: Vec<String>,
    duration_s: Option<f64>,
) -> PyResult<RunArrays> {
    if let Some(d) = duration_s {
        sets.push(format!("simulation.duration_s={d}"));
    }
    let scene = scene_of(text, file, dir, &sets).map_err(py_err)?;
    py.detach(|| -> Result<_, Error> {
        let mut world = keel::runner::build_world(&scene)?;
        let sim = scene.spec.simulation;
        let (ts, err) = keel::runner::simulate(
            &mut world,
            sim.duration_s,
            scene.spec.output.sample_dt_s,
            |_| {},
        );
        if let Some(e) = err {
            return Err(e);
        }
        let t_end = ts.rows.last().map_or(0.0, |r| r[0]);
        let mut st = keel::runner::record_stats(&world, ts.header.clone(), t_end);
        for r in &ts.rows {
            keel::channel::Sink::row(&mut st, r)?;
        }
        let summary = keel::runner::summarise_stats(&scene, &world, &st, "ok");
        let channels = keel::channel::Channels::of_world(&world);
        let units = channels.list.iter().map(|c| c.unit.to_string()).collect();
        let flat = ts.rows.concat();
        Ok((ts.header, units, flat, json(&summary)))
    })
    .map_err(py_err)
}

/// A simulation stepped from Python.
#[pyclass(module = "keel._keel", unsendable)]
struct Simulation {
    world: keel::sim::SimWorld,
    channels: keel::channel::Channels,
    depth: Option<f64>,
}

#[pymethods]
impl Simulation {
    #[new]
    fn new(text: &str, file: &str, dir: &str, sets: Vec<String>) -> PyResult<Simulation> {
        let scene = scene_of(text, file, dir, &sets).map_err(py_err)?;
        let world = keel::runner::build_world(&scene).map_err(py_err)?;
        let channels = keel::channel::Channels::of_world(&world);
        Ok(Simulation {
            world,
            channels,
            depth: scene.spec.environment.depth_m,
        })
    }

    /// Advances n steps.
    #[pyo3(signature = (n=1))]
    fn step(&mut self, py: Python<'_>, n: usize) -> PyResult<()> {
        let world = &mut self.world;
        // Many steps at once run without the GIL.
        py.detach(|| -> Result<(), Error> {
            for _ in 0..n {
                world.step()?;
            }
            Ok(())
        })
        .map_err(py_err)
    }

    /// Simulated time, s.
    #[getter]
    fn t(&self) -> f64 {
        self.world.time()
    }

    /// Time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.world.dt()
    }

    /// The channel names (the columns of `timeseries.csv`).
    fn channel_names(&self) -> Vec<String> {
        self.channels.names()
    }

    /// The current sample, one value per channel.
    fn sample(&mut self) -> Vec<f64> {
        self.channels.row(&self.world.sample())
    }

    /// Sends a load's winch to a length (m), reached within its limits.
    fn set_rope_length(&mut self, load_id: &str, length_m: f64) -> PyResult<()> {
        let i = self
            .world
            .load_models()
            .position(|l| l.id == load_id)
            .ok_or_else(|| py_err(Error::input("load_id", format!("no load \"{load_id}\""))))?;
        if !(length_m.is_finite() && length_m > 0.0) {
            return Err(py_err(Error::input(
                "length_m",
                format!("expected a positive length, found {length_m}"),
            )));
        }
        self.world.set_rope_length(i, length_m);
        Ok(())
    }

    /// Replaces the sea with a regular wave (amplitude m, period s, heading deg, phase deg), or
    /// still water when `amplitude_m` is 0.
    #[pyo3(signature = (amplitude_m, period_s, heading_deg, phase_deg=0.0))]
    fn set_waves(
        &mut self,
        amplitude_m: f64,
        period_s: f64,
        heading_deg: f64,
        phase_deg: f64,
    ) -> PyResult<()> {
        let ok = |x: f64| x.is_finite();
        if !(ok(amplitude_m) && (0.0..=100.0).contains(&amplitude_m)) {
            return Err(py_err(Error::input(
                "amplitude_m",
                format!("expected 0 to 100 m, found {amplitude_m}"),
            )));
        }
        if !(ok(period_s) && period_s >= 20.0 * self.world.dt() && period_s <= 1000.0) {
            return Err(py_err(Error::input(
                "period_s",
                format!(
                    "expected {} to 1000 s (20 time steps), found {period_s}",
                    20.0 * self.world.dt()
                ),
            )));
        }
        if !(ok(heading_deg)
            && ok(phase_deg)
            && heading_deg.abs() <= 3600.0
            && phase_deg.abs() <= 3600.0)
        {
            return Err(py_err(Error::input(
                "heading_deg",
                "expected finite angles within ±3600°",
            )));
        }
        let sea = if amplitude_m == 0.0 {
            keel::waves::Sea::calm()
        } else {
            let w = keel::waves::RegularWave::new(
                amplitude_m,
                period_s,
                heading_deg.to_radians(),
                phase_deg.to_radians(),
                self.depth,
                self.world.gravity(),
            );
            keel::waves::Sea::regular(w)
        };
        self.world.set_sea(sea).map_err(py_err)
    }

    /// Vessel and load ids, and the wire tension of each load now (JSON).
    fn loads(&self) -> String {
        let v: Vec<serde_json::Value> = self
            .world
            .load_models()
            .enumerate()
            .map(|(i, l)| {
                serde_json::json!({
                    "id": l.id,
                    "tension_n": self.world.load_tension(i),
                    "rope_length_m": self.world.load_rope_length(i),
                    "winch_speed_m_s": self.world.load_winch_speed(i),
                })
            })
            .collect();
        serde_json::Value::Array(v).to_string()
    }
}

fn load_sweep(path: &str) -> Result<keel::sweep::Sweep, Error> {
    keel::sweep::Sweep::load(Path::new(path))
}

/// Runs a sweep locally on `jobs` threads (0: all cores) into `out` (a temporary folder,
/// removed after, when None); returns `cases.csv`. The GIL is released.
#[pyfunction]
#[pyo3(signature = (path, out=None, jobs=0))]
fn sweep_run(py: Python<'_>, path: &str, out: Option<PathBuf>, jobs: usize) -> PyResult<String> {
    let sweep = load_sweep(path).map_err(py_err)?;
    let (dir, temporary) = match out {
        Some(d) => (d, false),
        None => (
            std::env::temp_dir().join(format!(
                "keel-sweep-{}-{}",
                std::process::id(),
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map_or(0, |d| d.as_nanos())
            )),
            true,
        ),
    };
    let opts = keel::sweep::run::SweepOptions {
        jobs,
        ..Default::default()
    };
    let result = py.detach(|| {
        keel::sweep::run::run_sweep(&sweep, &dir, &opts, &|_, _| {}, None).and_then(|_| {
            std::fs::read_to_string(dir.join("cases.csv")).map_err(|e| Error::Output {
                what: dir.join("cases.csv").display().to_string(),
                reason: e.to_string(),
            })
        })
    });
    if temporary {
        let _ = std::fs::remove_dir_all(&dir);
    }
    result.map_err(py_err)
}

/// The number of cases of a sweep.
#[pyfunction]
fn sweep_cases(path: &str) -> PyResult<usize> {
    load_sweep(path).map(|s| s.cases.len()).map_err(py_err)
}

/// Runs case `index` of a sweep (e.g. on a Dask worker); its result as JSON.
#[pyfunction]
fn sweep_case(py: Python<'_>, path: &str, index: usize) -> PyResult<String> {
    let sweep = load_sweep(path).map_err(py_err)?;
    let case = sweep
        .cases
        .get(index)
        .ok_or_else(|| {
            py_err(Error::input(
                "index",
                format!("no case {index} (the sweep has {})", sweep.cases.len()),
            ))
        })?
        .clone();
    let r = py
        .detach(|| keel::sweep::run::run_case(&sweep, &case, None, None))
        .ok_or_else(|| py_err(Error::BatchInterrupted(format!("case {index}"))))?;
    Ok(json(&r))
}

/// `cases.csv` of a sweep from its cases' results (JSON, any order).
#[pyfunction]
fn sweep_table(path: &str, results: Vec<String>) -> PyResult<String> {
    let sweep = load_sweep(path).map_err(py_err)?;
    let mut rs = Vec::new();
    for (k, r) in results.iter().enumerate() {
        let c: keel::sweep::run::CaseResult = serde_json::from_str(r)
            .map_err(|e| py_err(Error::input(format!("results[{k}]"), e.to_string())))?;
        rs.push(c);
    }
    rs.sort_by_key(|r| r.case);
    let record = keel::sweep::run::SweepRecord::of(&sweep);
    let (cases, _) = keel::sweep::run::case_tables(&record, &rs).map_err(py_err)?;
    Ok(String::from_utf8_lossy(&cases).to_string())
}

/// The native module.
#[pymodule]
fn _keel(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("KeelError", m.py().get_type::<KeelError>())?;
    m.add_class::<Ship>()?;
    m.add_class::<Simulation>()?;
    m.add_function(wrap_pyfunction!(load_ship, m)?)?;
    m.add_function(wrap_pyfunction!(rao, m)?)?;
    m.add_function(wrap_pyfunction!(rao_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(check_scene, m)?)?;
    m.add_function(wrap_pyfunction!(run_scene, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_cases, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_case, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_table, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
