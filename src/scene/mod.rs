//! Scene files (`scenes/*.json`): ships, waves, equipment and settings, with `--set PATH=VALUE`
//! overrides, checked into a [`Scene`] with SI values. The format is documented in
//! `scenes/README.md`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::Value;

use crate::engine::EngineParams;
use crate::error::{Error, Result};
use crate::ship::MAX_MESH_REFINEMENT;
use crate::vessel::{AddedMass, Damping, Excitation, Hydrostatics, MotionMode, QuadraticDamping};

/// The scene file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Scene name (the default output folder is `results/<name>`).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Water, gravity and waves.
    #[serde(default)]
    pub environment: EnvironmentSpec,
    /// The vessels.
    pub vessels: Vec<VesselSpec>,
    /// A-frames and loads.
    #[serde(default)]
    pub equipment: Vec<EquipmentSpec>,
    /// Time step and duration.
    pub simulation: SimulationSpec,
    /// Output settings.
    #[serde(default)]
    pub output: OutputSpec,
}

/// `environment`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// Water density, kg/m³.
    #[serde(default = "default_rho")]
    pub water_density_kg_m3: f64,
    /// Gravity, m/s².
    #[serde(default = "default_g")]
    pub gravity_m_s2: f64,
    /// Water depth, m (null = deep water).
    #[serde(default)]
    pub depth_m: Option<f64>,
    /// Waves (null = still water).
    #[serde(default)]
    pub waves: Option<WavesSpec>,
}

impl Default for EnvironmentSpec {
    fn default() -> Self {
        EnvironmentSpec {
            water_density_kg_m3: default_rho(),
            gravity_m_s2: default_g(),
            depth_m: None,
            waves: None,
        }
    }
}

fn default_rho() -> f64 {
    crate::units::RHO_SEA
}
fn default_g() -> f64 {
    crate::units::G
}

/// `environment.waves`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum WavesSpec {
    /// Still water. (A variant with no fields, not a unit variant: serde lets extra keys
    /// through a unit variant of an internally tagged enum, `deny_unknown_fields` or not.)
    Calm {},
    /// One regular wave.
    Regular {
        /// Amplitude, m.
        amplitude_m: f64,
        /// Period, s.
        period_s: f64,
        /// Direction of propagation, degrees counter-clockwise from +x (180 = towards −x).
        #[serde(default)]
        heading_deg: f64,
        /// Phase, degrees.
        #[serde(default)]
        phase_deg: f64,
    },
    /// JONSWAP spectrum.
    Jonswap {
        /// Significant height, m.
        hs_m: f64,
        /// Peak period, s.
        tp_s: f64,
        /// Peak enhancement (default 3.3).
        #[serde(default = "default_gamma")]
        gamma: f64,
        /// Mean direction, degrees.
        #[serde(default)]
        heading_deg: f64,
        /// cos-2s spreading exponent (null = long-crested).
        #[serde(default)]
        spreading_s: Option<f64>,
        /// Number of components (default 200).
        #[serde(default = "default_components")]
        components: usize,
        /// Random seed (default 1).
        #[serde(default = "default_seed")]
        seed: u64,
    },
    /// Pierson–Moskowitz spectrum.
    PiersonMoskowitz {
        /// Significant height, m.
        hs_m: f64,
        /// Peak period, s.
        tp_s: f64,
        /// Mean direction, degrees.
        #[serde(default)]
        heading_deg: f64,
        /// cos-2s spreading exponent.
        #[serde(default)]
        spreading_s: Option<f64>,
        /// Number of components.
        #[serde(default = "default_components")]
        components: usize,
        /// Random seed.
        #[serde(default = "default_seed")]
        seed: u64,
    },
}

fn default_gamma() -> f64 {
    3.3
}

/// The parameters shared by the two spectra.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrregularSpec {
    /// Significant height, m.
    pub hs_m: f64,
    /// Peak period, s.
    pub tp_s: f64,
    /// Peak enhancement (JONSWAP) or `None` (Pierson–Moskowitz).
    pub gamma: Option<f64>,
    /// Mean direction, degrees.
    pub heading_deg: f64,
    /// cos-2s spreading exponent.
    pub spreading_s: Option<f64>,
    /// Number of components.
    pub components: usize,
    /// Random seed.
    pub seed: u64,
}

impl WavesSpec {
    /// The spectrum parameters of an irregular sea (`None` for calm and regular waves).
    pub fn irregular(&self) -> Option<IrregularSpec> {
        match *self {
            WavesSpec::Jonswap {
                hs_m,
                tp_s,
                gamma,
                heading_deg,
                spreading_s,
                components,
                seed,
            } => Some(IrregularSpec {
                hs_m,
                tp_s,
                gamma: Some(gamma),
                heading_deg,
                spreading_s,
                components,
                seed,
            }),
            WavesSpec::PiersonMoskowitz {
                hs_m,
                tp_s,
                heading_deg,
                spreading_s,
                components,
                seed,
            } => Some(IrregularSpec {
                hs_m,
                tp_s,
                gamma: None,
                heading_deg,
                spreading_s,
                components,
                seed,
            }),
            _ => None,
        }
    }
}
fn default_components() -> usize {
    200
}
fn default_seed() -> u64 {
    1
}

/// `vessels[i]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselSpec {
    /// Identifier (CSV column prefix).
    pub id: String,
    /// Ship specification, relative to the scene file.
    pub spec: String,
    /// World position of the CG (x, y), m.
    #[serde(default)]
    pub position_m: [f64; 2],
    /// Heading, degrees counter-clockwise from +x.
    #[serde(default)]
    pub heading_deg: f64,
    /// Fullness by derived object id or group.
    #[serde(default)]
    pub fill: BTreeMap<String, f64>,
    /// Scale factors of the design.
    #[serde(default)]
    pub scale: Option<ScaleSpec>,
    /// Mass override, kg (with `cg_m`, for a loading the spec does not describe).
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// CG override in the ship frame, m.
    #[serde(default)]
    pub cg_m: Option<[f64; 3]>,
    /// Radii of gyration about G (roll, pitch, yaw), m, overriding the weight model's.
    #[serde(default)]
    pub gyration_radii_m: Option<[f64; 3]>,
    /// Initial offsets from equilibrium.
    #[serde(default)]
    pub initial: InitialSpec,
    /// Added mass per DOF, overriding the box-barge defaults.
    #[serde(default)]
    pub added_mass: AddedMass,
    /// Linear damping per DOF or as ratios of critical.
    #[serde(default)]
    pub damping: Damping,
    /// Quadratic damping per DOF (`heave_n_s2_m2`, `roll_n_m_s2_rad2`, …).
    #[serde(default)]
    pub quadratic_damping: QuadraticDamping,
    /// `"mesh"` (default) or `"linear"` restoring.
    #[serde(default)]
    pub hydrostatics: Hydrostatics,
    /// `"froude_krylov"` (the default in waves), `"closed_form"` or `"none"` (the default in
    /// still water).
    #[serde(default)]
    pub excitation: Option<Excitation>,
    /// `"free"` (default), `"fixed"` (held still) or `"prescribed"` (kinematic, following the
    /// closed-form motion in the scene's regular wave).
    #[serde(default)]
    pub motion: MotionMode,
    /// Frequency-dependent hydrodynamics from a BEM database.
    #[serde(default)]
    pub hydrodynamics: Option<HydrodynamicsSpec>,
    /// Mesh refinement of the collision mesh and the least of the hydrodynamic mesh (default
    /// [`ENGINE_MESH_REFINEMENT`](crate::runner::ENGINE_MESH_REFINEMENT) = 1; the
    /// hydrodynamic mesh is refined for the waves), 1 to
    /// [`MAX_MESH_REFINEMENT`].
    #[serde(default)]
    pub mesh_refinement: Option<usize>,
}

/// `vessels[i].hydrodynamics`: a BEM database and how it is used.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydrodynamicsSpec {
    /// The database: a Capytaine NetCDF file (either flavour) or a WAMIT set (its `.1` file
    /// or stem), relative to the scene's folder.
    pub database: String,
    /// Radiation model (default convolution).
    #[serde(default)]
    pub radiation: RadiationMode,
    /// Length of the radiation memory, s (default 60).
    #[serde(default = "default_memory")]
    pub memory_s: f64,
    /// Frequency of the constant model, rad/s (default: the heave natural frequency).
    #[serde(default)]
    pub omega_rad_s: Option<f64>,
    /// Where the database's origin is in the ship frame, m (default: the middle of the
    /// waterline length at the equilibrium draft, on the centreline, at the waterline).
    #[serde(default)]
    pub origin_m: Option<[f64; 3]>,
    /// WAMIT only: the reference point of its coefficients in the database frame, m (default
    /// the origin).
    #[serde(default)]
    pub reference_point_m: Option<[f64; 3]>,
    /// WAMIT only: its length scale ULEN, m (default 1).
    #[serde(default)]
    pub ulen_m: Option<f64>,
}

fn default_memory() -> f64 {
    60.0
}

/// `vessels[i].hydrodynamics.radiation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RadiationMode {
    /// The Cummins convolution with the impulse responses.
    #[default]
    Convolution,
    /// A fitted state-space system per DOF pair.
    StateSpace,
    /// A(ω) and B(ω) at one frequency.
    Constant,
}

/// `vessels[i].scale`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScaleSpec {
    /// Length factor.
    #[serde(default = "one")]
    pub length: f64,
    /// Beam factor.
    #[serde(default = "one")]
    pub beam: f64,
    /// Draft factor.
    #[serde(default = "one")]
    pub draft: f64,
}

fn one() -> f64 {
    1.0
}

/// `vessels[i].initial`: offsets from equilibrium.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Heave, m.
    #[serde(default)]
    pub heave_m: f64,
    /// Roll, degrees.
    #[serde(default)]
    pub roll_deg: f64,
    /// Pitch, degrees.
    #[serde(default)]
    pub pitch_deg: f64,
    /// Yaw, degrees.
    #[serde(default)]
    pub yaw_deg: f64,
}

/// `equipment[i]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum EquipmentSpec {
    /// An A-frame with a load on a rope.
    AFrame {
        /// Vessel id.
        vessel: String,
        /// Rope hanging point (the A-frame tip) in the ship frame, m.
        tip_m: [f64; 3],
        /// A-frame leg spacing, m (visual).
        #[serde(default)]
        span_m: Option<f64>,
        /// The load.
        load: LoadSpec,
        /// Rope length schedule: (t_s, rope_length_m) points, linearly interpolated, followed
        /// within the winch's speed and acceleration limits.
        #[serde(default)]
        winch: Vec<WinchPoint>,
        /// The lift wire (defaults: a steel wire rope sized for the load).
        #[serde(default)]
        wire: Option<WireSpec>,
        /// The winch's limits, speed program, brake and heave compensation.
        #[serde(default)]
        winch_control: Option<WinchControlSpec>,
    },
}

/// A number for every axis, or one per world axis [x, y, z].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PerAxis {
    /// The same on every axis.
    One(f64),
    /// Per world axis.
    Three([f64; 3]),
}

impl<'de> Deserialize<'de> for PerAxis {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        let bad =
            || serde::de::Error::custom("expected a number or an array of 3 numbers [x, y, z]");
        match &v {
            Value::Number(n) => n.as_f64().map(PerAxis::One).ok_or_else(bad),
            Value::Array(a) if a.len() == 3 => {
                let mut out = [0.0; 3];
                for (k, x) in a.iter().enumerate() {
                    out[k] = x.as_f64().ok_or_else(bad)?;
                }
                Ok(PerAxis::Three(out))
            }
            _ => Err(bad()),
        }
    }
}

impl PerAxis {
    /// The three values.
    pub fn axes(self) -> [f64; 3] {
        match self {
            PerAxis::One(v) => [v; 3],
            PerAxis::Three(v) => v,
        }
    }
}

/// `equipment[i].wire`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WireSpec {
    /// Axial stiffness EA, N (default: a steel wire rope of 5 times the load's weight as
    /// breaking load, EA ≈ 353 m g).
    #[serde(default)]
    pub ea_n: Option<f64>,
    /// Damping ratio of the axial mode (default 0.02).
    #[serde(default)]
    pub damping_ratio: Option<f64>,
    /// Axial damping coefficient, N·s/m, added to the ratio's (default 0).
    #[serde(default)]
    pub damping_n_s_m: Option<f64>,
    /// Mass per metre, kg/m (lumped into the load; default 0).
    #[serde(default)]
    pub mass_kg_m: Option<f64>,
    /// Minimum breaking load, N (default: 5 times the load's weight for the default wire; none
    /// for a wire given by its `ea_n` alone). A tension above it is warned about.
    #[serde(default)]
    pub breaking_load_n: Option<f64>,
}

/// `equipment[i].winch_control`.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WinchControlSpec {
    /// Largest line speed, m/s (default 1.5).
    #[serde(default)]
    pub max_speed_m_s: Option<f64>,
    /// Largest line acceleration, m/s² (default 0.3).
    #[serde(default)]
    pub max_accel_m_s2: Option<f64>,
    /// Commanded line speeds (payout positive), each held from its time to the next.
    #[serde(default)]
    pub schedule: Vec<WinchSpeedPoint>,
    /// Active heave compensation.
    #[serde(default)]
    pub heave_compensation: Option<HeaveCompensationSpec>,
    /// Shortest wire length (the drum's inboard stop), m (default: the shortest of the program,
    /// 80 % of it with heave compensation).
    #[serde(default)]
    pub min_length_m: Option<f64>,
    /// Longest wire length, m (default 5000).
    #[serde(default)]
    pub max_length_m: Option<f64>,
    /// Time the emergency brake sets, s.
    #[serde(default)]
    pub brake_t_s: Option<f64>,
    /// Deceleration of the emergency brake, m/s² (default 5).
    #[serde(default)]
    pub brake_decel_m_s2: Option<f64>,
}

/// `equipment[i].winch_control.schedule[k]`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WinchSpeedPoint {
    /// Time, s.
    pub t_s: f64,
    /// Line speed from then on, m/s (payout positive).
    pub speed_m_s: f64,
}

/// `equipment[i].winch_control.heave_compensation`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeaveCompensationSpec {
    /// Fraction of the tip's vertical velocity cancelled, 0–1.
    pub gain: f64,
    /// Largest compensation speed, m/s (default: the winch's).
    #[serde(default)]
    pub max_speed_m_s: Option<f64>,
}

/// A hanging load.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// Identifier.
    pub id: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Sphere radius, m (the load's shape unless `size_m` is given; not needed with it).
    #[serde(default)]
    pub radius_m: f64,
    /// Box size (length, breadth, height), m: a box-shaped load (a container) instead of a sphere.
    #[serde(default)]
    pub size_m: Option<[f64; 3]>,
    /// Initial rope length, m.
    pub rope_length_m: f64,
    /// Initial swing (about world x, about world y), degrees.
    #[serde(default)]
    pub initial_swing_deg: [f64; 2],
    /// Displaced volume when fully submerged, m³ (default: the shape's).
    #[serde(default)]
    pub volume_m3: Option<f64>,
    /// Drag coefficient C_d on the projected area, one or per world axis (default 1.0 for a
    /// box, 0.5 for a sphere).
    #[serde(default)]
    pub drag_coefficient: Option<PerAxis>,
    /// Added-mass coefficient C_a on the volume, one or per world axis (default from the
    /// shape: [`crate::forces::wave_zone`]).
    #[serde(default)]
    pub added_mass_coefficient: Option<PerAxis>,
    /// Added mass when fully submerged, kg, one or per world axis (instead of
    /// `added_mass_coefficient`).
    #[serde(default)]
    pub added_mass_kg: Option<PerAxis>,
}

/// One winch schedule point.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WinchPoint {
    /// Time, s.
    pub t_s: f64,
    /// Rope length, m.
    pub rope_length_m: f64,
}

/// `simulation`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Time step, s.
    pub dt_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Lift the work limits ([`limits`]) on purpose (`keel run --allow-large`).
    #[serde(default)]
    pub allow_large: bool,
    /// Start-up ramp of the waves, s: every wave quantity (elevation, kinematics, pressure,
    /// excitation) grows as ½ (1 − cos(π t / ramp_s)) over it (default 0: none).
    #[serde(default)]
    pub ramp_s: f64,
    /// Engine thresholds and constants (defaults in [`EngineParams`]).
    #[serde(default)]
    pub engine: EngineParams,
}

/// The range of `simulation.dt_s` a scene may ask for, s.
pub const DT_RANGE_S: (f64, f64) = (1e-5, 1.0);

/// Default largest winch line speed, m/s (a typical offshore lifting winch).
pub const DEFAULT_WINCH_SPEED_M_S: f64 = 1.5;
/// Default largest winch line acceleration, m/s² (an offshore lifting winch: 0.3–0.5; a
/// faster start jerks the load, its DAF about 1 + 2a/g).
pub const DEFAULT_WINCH_ACCEL_M_S2: f64 = 0.3;
/// Default damping ratio of the wire's axial mode (steel wire rope: 1–5 %).
pub const DEFAULT_WIRE_DAMPING_RATIO: f64 = 0.02;
/// Default deceleration of the winch's emergency brake, m/s².
pub const DEFAULT_BRAKE_DECEL_M_S2: f64 = 5.0;

/// Limits on the work a scene may ask for (raised by `simulation.allow_large` or
/// `--allow-large`), and the ranges of physical inputs, checked before anything runs.
pub mod limits {
    /// Time steps in one run.
    pub const MAX_STEPS: f64 = 1e7;
    /// Samples of the time series.
    pub const MAX_SAMPLES: f64 = 1e6;
    /// Components of an irregular sea.
    pub const MAX_COMPONENTS: usize = 500;
    /// Largest |x|, |y| of a vessel, m.
    pub const MAX_POSITION_M: f64 = 1e7;
    /// Largest rope length, m.
    pub const MAX_ROPE_M: f64 = 5000.0;
    /// Largest load dimension (radius or box side), m.
    pub const MAX_LOAD_SIZE_M: f64 = 100.0;
    /// Largest JONSWAP peak enhancement γ accepted (1–7 is the validated range: a warning
    /// outside it).
    pub const MAX_GAMMA: f64 = 20.0;
    /// Steepest wave accepted, H/λ (the breaking limit).
    pub const MAX_STEEPNESS: f64 = crate::waves::BREAKING_STEEPNESS;
    /// Smallest wave period in time steps.
    pub const MIN_WAVE_STEPS: f64 = 20.0;
    /// Triangles of one vessel's engine mesh (checked by the runner, which builds it).
    pub const MAX_TRIANGLES: usize = 100_000;
    /// Work per step: hull triangles × wave components, summed over the vessels (about 2 s of
    /// computing per simulated second at the limit; checked by the runner).
    pub const MAX_STEP_WORK: usize = 2_000_000;
    /// Longest id or scene name, characters.
    pub const MAX_ID_LEN: usize = 64;
}

/// Checks an id or a scene name: 1 to 64 characters from A–Z, a–z, 0–9, `_`, `-` and `.`,
/// not starting with `.` (so that it is a safe file-name stem: no separators, no `..`).
pub fn check_id(s: &str) -> std::result::Result<(), String> {
    if s.is_empty() || s.len() > limits::MAX_ID_LEN {
        return Err(format!(
            "expected 1 to {} characters, found {}",
            limits::MAX_ID_LEN,
            s.len()
        ));
    }
    if s.starts_with('.') {
        return Err(format!("\"{s}\" must not start with '.'"));
    }
    if let Some(c) = s
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.')))
    {
        return Err(format!(
            "\"{s}\" has the character {c:?}: use letters, digits, '_', '-' and '.'"
        ));
    }
    Ok(())
}

/// `output`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Sampling interval of the time series, s.
    #[serde(default = "default_sample")]
    pub sample_dt_s: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            sample_dt_s: default_sample(),
        }
    }
}

fn default_sample() -> f64 {
    0.05
}

impl SceneSpec {
    /// A scene with no vessels yet, in still deep sea water (`environment`'s defaults), with
    /// time step `dt_s` and duration `duration_s` (s), sampled every 0.05 s.
    pub fn new(name: &str, dt_s: f64, duration_s: f64) -> SceneSpec {
        SceneSpec {
            name: name.to_string(),
            description: None,
            environment: EnvironmentSpec::default(),
            vessels: Vec::new(),
            equipment: Vec::new(),
            simulation: SimulationSpec {
                dt_s,
                duration_s,
                allow_large: false,
                ramp_s: 0.0,
                engine: EngineParams::default(),
            },
            output: OutputSpec::default(),
        }
    }
}

impl VesselSpec {
    /// A vessel `id` from the ship specification `spec` (a path relative to the scene's
    /// folder), at the origin, heading +x, with every other field at its default.
    pub fn new(id: &str, spec: &str) -> VesselSpec {
        VesselSpec {
            id: id.to_string(),
            spec: spec.to_string(),
            position_m: [0.0, 0.0],
            heading_deg: 0.0,
            fill: BTreeMap::new(),
            scale: None,
            mass_kg: None,
            cg_m: None,
            gyration_radii_m: None,
            initial: InitialSpec::default(),
            added_mass: AddedMass::default(),
            damping: Damping::default(),
            quadratic_damping: QuadraticDamping::default(),
            hydrostatics: Hydrostatics::default(),
            excitation: None,
            motion: MotionMode::default(),
            hydrodynamics: None,
            mesh_refinement: None,
        }
    }
}

/// A loaded scene: the checked spec and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The scene.
    pub spec: SceneSpec,
    /// The file (for errors).
    pub file: String,
    /// Folder of the scene file (spec paths are relative to it).
    pub dir: PathBuf,
}

/// Applies `PATH=VALUE` to a JSON document. PATH is dotted (`simulation.dt_s`,
/// `vessels.0.initial.heave_m`); a first key that is not at the top level is looked up under
/// `environment`, `simulation` and `output` (so `waves.period_s` means
/// `environment.waves.period_s`). VALUE is JSON, or a plain string.
pub fn apply_set(doc: &mut Value, assignment: &str) -> Result<()> {
    let bad = |r: &str| Error::input(format!("--set {assignment}"), r.to_string());
    let (path, raw) = assignment
        .split_once('=')
        .ok_or_else(|| bad("expected PATH=VALUE"))?;
    let value: Value =
        serde_json::from_str(raw.trim()).unwrap_or_else(|_| Value::String(raw.trim().to_string()));
    let mut keys: Vec<&str> = path.trim().split('.').collect();
    if keys.is_empty() || keys[0].is_empty() {
        return Err(bad("empty path"));
    }
    if doc.get(keys[0]).is_none() {
        for parent in ["environment", "simulation", "output"] {
            if doc.get(parent).and_then(|p| p.get(keys[0])).is_some() {
                keys.insert(0, parent);
                break;
            }
        }
    }
    let mut cur = doc;
    for (i, k) in keys.iter().enumerate() {
        let last = i + 1 == keys.len();
        cur = match cur {
            Value::Array(a) => {
                let idx: usize = k
                    .parse()
                    .map_err(|_| bad(&format!("\"{k}\" is not an index of an array")))?;
                let n = a.len();
                a.get_mut(idx)
                    .ok_or_else(|| bad(&format!("index {idx} out of range (length {n})")))?
            }
            Value::Object(o) => {
                if last {
                    o.insert(k.to_string(), value);
                    return Ok(());
                }
                o.entry(k.to_string())
                    .or_insert_with(|| Value::Object(Default::default()))
            }
            _ => {
                return Err(bad(&format!(
                    "\"{k}\" is inside a value that is not an object"
                )));
            }
        };
        if last {
            *cur = value;
            return Ok(());
        }
    }
    Ok(())
}

/// The value a `--set` path names in a scene document (resolved as [`apply_set`] does, with
/// `environment`, `simulation` or `output` understood in front), if there is one.
pub fn lookup<'a>(doc: &'a Value, path: &str) -> Option<&'a Value> {
    let mut keys: Vec<&str> = path.trim().split('.').collect();
    if doc.get(keys[0]).is_none() {
        for parent in ["environment", "simulation", "output"] {
            if doc.get(parent).and_then(|p| p.get(keys[0])).is_some() {
                keys.insert(0, parent);
                break;
            }
        }
    }
    let mut cur = doc;
    for k in keys {
        cur = match cur {
            Value::Array(a) => a.get(k.parse::<usize>().ok()?)?,
            Value::Object(o) => o.get(k)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// serde cannot say which field of an internally tagged enum (`environment.waves`,
/// `equipment[i]`) has the wrong type; this re-reads that object as the variant its `type`
/// names, with path tracking, and returns the error with the field's path.
fn diagnose_tagged(doc: &Value, e: Error) -> Error {
    let Error::Spec { file, path, reason } = e else {
        return e;
    };
    let sub = if path == "environment.waves" {
        doc.get("environment").and_then(|x| x.get("waves"))
    } else if let Some(i) = path
        .strip_prefix("equipment[")
        .and_then(|r| r.strip_suffix(']'))
        .and_then(|i| i.parse::<usize>().ok())
    {
        doc.get("equipment").and_then(|x| x.get(i))
    } else {
        None
    };
    let Some(Value::Object(obj)) = sub else {
        return Error::Spec { file, path, reason };
    };
    let mut body = obj.clone();
    let kind = body.remove("type");
    let text = Value::Object(body).to_string();
    fn try_as<T: serde::de::DeserializeOwned>(text: &str) -> Option<(String, String)> {
        let de = &mut serde_json::Deserializer::from_str(text);
        match serde_path_to_error::deserialize::<_, T>(de) {
            Ok(_) => None,
            Err(e) => Some((e.path().to_string(), e.into_inner().to_string())),
        }
    }
    #[derive(Deserialize)]
    #[allow(dead_code)]
    #[serde(deny_unknown_fields)]
    struct Regular {
        amplitude_m: f64,
        period_s: f64,
        // As in `WavesSpec`: a field with a default may be left out, not given as null.
        #[serde(default)]
        heading_deg: f64,
        #[serde(default)]
        phase_deg: f64,
    }
    #[derive(Deserialize)]
    #[allow(dead_code)]
    #[serde(deny_unknown_fields)]
    struct Spectral {
        hs_m: f64,
        tp_s: f64,
        #[serde(default)]
        gamma: f64,
        #[serde(default)]
        heading_deg: f64,
        spreading_s: Option<f64>,
        #[serde(default)]
        components: usize,
        #[serde(default)]
        seed: u64,
    }
    #[derive(Deserialize)]
    #[allow(dead_code)]
    #[serde(deny_unknown_fields)]
    struct AFrame {
        vessel: String,
        tip_m: [f64; 3],
        span_m: Option<f64>,
        load: LoadSpec,
        #[serde(default)]
        winch: Vec<WinchPoint>,
        wire: Option<WireSpec>,
        winch_control: Option<WinchControlSpec>,
    }
    let found = match kind.as_ref().and_then(Value::as_str) {
        Some("regular") => try_as::<Regular>(&text),
        Some("jonswap") | Some("pierson_moskowitz") => try_as::<Spectral>(&text),
        Some("a_frame") => try_as::<AFrame>(&text),
        _ => None,
    };
    match found {
        Some((field, why)) if field != "." => Error::Spec {
            file,
            reason: crate::spec::fit_reason(
                serde_json::from_str::<Value>(&text).ok().as_ref(),
                &field,
                &why,
                &crate::spec::strip_position_text(&why),
            ),
            path: format!("{path}.{field}"),
        },
        _ => Error::Spec { file, path, reason },
    }
}

/// Adds the `--set` that introduced a field to an error about it.
fn name_the_set(e: Error, sets: &[String]) -> Error {
    let Error::Spec { file, path, reason } = e else {
        return e;
    };
    let head = path.split(['.', '[']).next().unwrap_or("");
    let culprit = sets.iter().find(|s| {
        let p = s.split('=').next().unwrap_or("");
        let first = p.split('.').next().unwrap_or("");
        !first.is_empty() && (first == head || path.contains(first))
    });
    match culprit {
        Some(s) => Error::Spec {
            file,
            path: path.clone(),
            reason: format!("{reason} (from --set {s})"),
        },
        None => Error::Spec { file, path, reason },
    }
}

/// Paths of a scene that must be objects (see [`crate::spec::require_objects`]).
pub const SCENE_OBJECTS: [&str; 19] = [
    "environment",
    "environment.waves",
    "simulation",
    "output",
    "vessels[*]",
    "vessels[*].initial",
    "vessels[*].scale",
    "vessels[*].added_mass",
    "vessels[*].damping",
    "vessels[*].quadratic_damping",
    "vessels[*].hydrodynamics",
    "simulation.engine",
    "equipment[*]",
    "equipment[*].load",
    "equipment[*].winch[*]",
    "equipment[*].wire",
    "equipment[*].winch_control",
    "equipment[*].winch_control.schedule[*]",
    "equipment[*].winch_control.heave_compensation",
];

/// Reads a scene file, applies the overrides and parses it.
pub fn load(path: &Path, sets: &[String]) -> Result<Scene> {
    let file = path.display().to_string();
    let text = crate::spec::read_text(path)?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    Scene::from_json_str(&text, &file, &dir, sets)
}

impl Scene {
    /// A scene from JSON text, with `--set` overrides, checked exactly as from a file. `file`
    /// names it in errors (e.g. `"<memory>"`); spec paths are relative to `dir`.
    pub fn from_json_str(text: &str, file: &str, dir: &Path, sets: &[String]) -> Result<Scene> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let doc: Value = crate::spec::parse_json(text, file)?;
        Scene::from_value(doc, file, dir, sets)
    }

    /// A scene from a JSON value (e.g. built with `serde_json::json!`), with `--set`
    /// overrides, checked exactly as from a file.
    pub fn from_value(mut doc: Value, file: &str, dir: &Path, sets: &[String]) -> Result<Scene> {
        for s in sets {
            apply_set(&mut doc, s)?;
        }
        crate::spec::require_objects(&doc, &SCENE_OBJECTS, file)?;
        let spec: SceneSpec = crate::spec::parse_json(&doc.to_string(), file)
            .map_err(|e| diagnose_tagged(&doc, e))
            .map_err(|e| name_the_set(e, sets))?;
        Scene::from_spec(spec, file, dir)
    }

    /// A scene built in code, checked as one from a file would be.
    pub fn from_spec(spec: SceneSpec, file: &str, dir: &Path) -> Result<Scene> {
        let scene = Scene {
            spec,
            file: file.to_string(),
            dir: dir.to_path_buf(),
        };
        scene.check()?;
        Ok(scene)
    }

    /// Checks every value (ranges, ids, limits), naming the JSON path of the first bad one.
    pub fn check(&self) -> Result<()> {
        check(self)
    }
}

fn check(s: &Scene) -> Result<()> {
    let e = |path: String, r: String| Error::spec(&s.file, path, r);
    let pos = |path: &str, v: f64| -> Result<()> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(e(
                path.to_string(),
                format!(
                    "expected a positive number, found {}",
                    crate::error::shown(v)
                ),
            ))
        }
    };
    let fin = |path: String, v: f64| -> Result<()> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(e(
                path,
                format!("expected a finite number, found {}", crate::error::shown(v)),
            ))
        }
    };
    let sp = &s.spec;
    let large = sp.simulation.allow_large;
    let nonneg = |path: String, v: f64| -> Result<()> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(e(
                path,
                format!(
                    "expected a finite number ≥ 0, found {}",
                    crate::error::shown(v)
                ),
            ))
        }
    };
    let within = |path: String, v: f64, lo: f64, hi: f64| -> Result<()> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(())
        } else {
            Err(e(
                path,
                format!(
                    "expected {} to {}, found {}",
                    crate::error::shown(lo),
                    crate::error::shown(hi),
                    crate::error::shown(v)
                ),
            ))
        }
    };
    check_id(&sp.name).map_err(|r| e("name".into(), r))?;
    pos("simulation.dt_s", sp.simulation.dt_s)?;
    pos("simulation.duration_s", sp.simulation.duration_s)?;
    within(
        "simulation.ramp_s".into(),
        sp.simulation.ramp_s,
        0.0,
        sp.simulation.duration_s,
    )?;
    pos("output.sample_dt_s", sp.output.sample_dt_s)?;
    let dt = sp.simulation.dt_s;
    within("simulation.dt_s".into(), dt, DT_RANGE_S.0, DT_RANGE_S.1)?;
    sp.simulation
        .engine
        .check()
        .map_err(|(k, r)| e(format!("simulation.engine.{k}"), r))?;
    within(
        "environment.gravity_m_s2".into(),
        sp.environment.gravity_m_s2,
        0.1,
        100.0,
    )?;
    within(
        "environment.water_density_kg_m3".into(),
        sp.environment.water_density_kg_m3,
        1.0,
        1e5,
    )?;
    if sp.output.sample_dt_s > sp.simulation.duration_s {
        return Err(e(
            "output.sample_dt_s".into(),
            format!(
                "{} s is longer than the run (simulation.duration_s = {} s)",
                sp.output.sample_dt_s, sp.simulation.duration_s
            ),
        ));
    }
    pos(
        "environment.water_density_kg_m3",
        sp.environment.water_density_kg_m3,
    )?;
    pos("environment.gravity_m_s2", sp.environment.gravity_m_s2)?;
    if let Some(d) = sp.environment.depth_m {
        pos("environment.depth_m", d)?;
    }
    match &sp.environment.waves {
        None | Some(WavesSpec::Calm {}) => {}
        Some(WavesSpec::Regular {
            amplitude_m,
            period_s,
            heading_deg,
            phase_deg,
        }) => {
            if !(amplitude_m.is_finite() && *amplitude_m >= 0.0) {
                return Err(e(
                    "environment.waves.amplitude_m".into(),
                    format!("expected ≥ 0, found {amplitude_m}"),
                ));
            }
            within("environment.waves.period_s".into(), *period_s, 1e-3, 1000.0)?;
            within(
                "environment.waves.heading_deg".into(),
                *heading_deg,
                -3600.0,
                3600.0,
            )?;
            within(
                "environment.waves.phase_deg".into(),
                *phase_deg,
                -3600.0,
                3600.0,
            )?;
            if let Some(d) = sp.environment.depth_m
                && let Some(why) = crate::waves::breaks_in_depth(*amplitude_m, d)
            {
                return Err(e("environment.waves.amplitude_m".into(), why));
            }
            if *period_s < limits::MIN_WAVE_STEPS * dt {
                return Err(e(
                    "environment.waves.period_s".into(),
                    format!(
                        "{period_s} s is shorter than {} time steps ({} s): use a smaller simulation.dt_s",
                        limits::MIN_WAVE_STEPS,
                        limits::MIN_WAVE_STEPS * dt
                    ),
                ));
            }
            if let Some(why) = crate::waves::too_steep(
                *amplitude_m,
                *period_s,
                sp.environment.depth_m,
                sp.environment.gravity_m_s2,
            ) {
                return Err(e("environment.waves.amplitude_m".into(), why));
            }
        }
        Some(w) => {
            let ir = w.irregular().expect("calm and regular are matched above");
            // Hs = 0 is still water (a sweep's calm row), as a regular wave's zero amplitude.
            if !(ir.hs_m.is_finite() && ir.hs_m >= 0.0) {
                return Err(e(
                    "environment.waves.hs_m".into(),
                    format!("expected ≥ 0, found {}", ir.hs_m),
                ));
            }
            within("environment.waves.tp_s".into(), ir.tp_s, 1e-3, 1000.0)?;
            within(
                "environment.waves.heading_deg".into(),
                ir.heading_deg,
                -3600.0,
                3600.0,
            )?;
            if let Some(d) = sp.environment.depth_m
                && ir.hs_m > crate::waves::BREAKING_DEPTH_RATIO * d
            {
                return Err(e(
                    "environment.waves.hs_m".into(),
                    format!(
                        "Hs = {} m breaks in {d} m of water (Hs/d above 0.78)",
                        ir.hs_m
                    ),
                ));
            }
            if let Some(g) = ir.gamma
                && !(g.is_finite() && g > 0.0 && g <= limits::MAX_GAMMA)
            {
                return Err(e(
                    "environment.waves.gamma".into(),
                    format!(
                        "expected a peak enhancement above 0 and at most {} (1 to 7 is the validated range), found {g}",
                        limits::MAX_GAMMA
                    ),
                ));
            }
            let max_c = if large {
                100_000
            } else {
                limits::MAX_COMPONENTS
            };
            if ir.components == 0 || ir.components > max_c {
                return Err(e(
                    "environment.waves.components".into(),
                    format!(
                        "expected 1 to {max_c}, found {}{}",
                        ir.components,
                        if large {
                            ""
                        } else {
                            " (`keel run --allow-large`, or `simulation.allow_large: true` in a scene or a sweep's `set`, raises the limit)"
                        }
                    ),
                ));
            }
            if ir.tp_s < limits::MIN_WAVE_STEPS * dt {
                return Err(e(
                    "environment.waves.tp_s".into(),
                    format!(
                        "{} s is shorter than {} time steps: use a smaller simulation.dt_s",
                        ir.tp_s,
                        limits::MIN_WAVE_STEPS
                    ),
                ));
            }
            let omega = 2.0 * std::f64::consts::PI / ir.tp_s;
            let k = crate::waves::wave_number(
                omega,
                sp.environment.depth_m,
                sp.environment.gravity_m_s2,
            );
            let steep = ir.hs_m * k / (2.0 * std::f64::consts::PI);
            if steep > limits::MAX_STEEPNESS {
                return Err(e(
                    "environment.waves.hs_m".into(),
                    format!(
                        "Hs/λp = {steep:.3} is beyond the breaking limit 1/7 (λp = {:.1} m)",
                        2.0 * std::f64::consts::PI / k
                    ),
                ));
            }
            if let Some(s) = ir.spreading_s {
                pos("environment.waves.spreading_s", s)?;
            }
        }
    }
    if sp.vessels.is_empty() {
        return Err(e(
            "vessels".into(),
            "a scene needs at least one vessel".into(),
        ));
    }
    for (i, v) in sp.vessels.iter().enumerate() {
        let p = format!("vessels[{i}]");
        check_id(&v.id).map_err(|r| e(format!("{p}.id"), r))?;
        if sp.vessels[..i].iter().any(|w| w.id == v.id) {
            return Err(e(
                format!("{p}.id"),
                format!("duplicate vessel id \"{}\"", v.id),
            ));
        }
        for k in 0..2 {
            within(
                format!("{p}.position_m[{k}]"),
                v.position_m[k],
                -limits::MAX_POSITION_M,
                limits::MAX_POSITION_M,
            )?;
        }
        within(format!("{p}.heading_deg"), v.heading_deg, -3600.0, 3600.0)?;
        if let Some(c) = v.cg_m {
            for (k, x) in c.iter().enumerate() {
                fin(format!("{p}.cg_m[{k}]"), *x)?;
            }
        }
        if let Some(kr) = v.gyration_radii_m {
            for (k, x) in kr.iter().enumerate() {
                within(format!("{p}.gyration_radii_m[{k}]"), *x, 1e-3, 1e3)?;
            }
        }
        let ini = v.initial;
        within(format!("{p}.initial.heave_m"), ini.heave_m, -100.0, 100.0)?;
        within(format!("{p}.initial.roll_deg"), ini.roll_deg, -89.0, 89.0)?;
        within(format!("{p}.initial.pitch_deg"), ini.pitch_deg, -89.0, 89.0)?;
        within(format!("{p}.initial.yaw_deg"), ini.yaw_deg, -360.0, 360.0)?;
        for (k, f) in &v.fill {
            if !(0.0..=1.0).contains(f) {
                return Err(e(
                    format!("{p}.fill.{k}"),
                    format!(
                        "fullness must lie in [0, 1], found {}",
                        crate::error::shown(*f)
                    ),
                ));
            }
        }
        if let Some(m) = v.mass_kg {
            within(format!("{p}.mass_kg"), m, 1.0, 1e10)?;
        }
        if let Some(sc) = v.scale {
            for (k, f) in [
                ("length", sc.length),
                ("beam", sc.beam),
                ("draft", sc.draft),
            ] {
                let (lo, hi) = crate::scaling::ScaleFactors::RANGE;
                if !(f.is_finite() && (lo..=hi).contains(&f)) {
                    return Err(e(
                        format!("{p}.scale.{k}"),
                        format!(
                            "expected a factor from {lo} to {hi}, found {}",
                            crate::error::shown(f)
                        ),
                    ));
                }
            }
        }
        for (group, entries) in [
            ("added_mass", v.added_mass.entries()),
            ("damping", v.damping.entries()),
            ("quadratic_damping", v.quadratic_damping.entries()),
        ] {
            for (k, val) in entries {
                // Negative added mass or damping feeds energy in: refused.
                nonneg(format!("{p}.{group}.{k}"), val)?;
                let top = if k.ends_with("_ratio") { 10.0 } else { 1e15 };
                within(format!("{p}.{group}.{k}"), val, 0.0, top)?;
            }
        }
        // One DOF's damping in two forms (a coefficient, a ratio of critical, the paper's
        // roll or pitch coefficient) would leave one unused: refused (`c_d_m_s`, a drag
        // velocity for surge, sway and heave together, stays the base the others override).
        let d = &v.damping;
        for (dof, forms) in [
            (
                "heave",
                [
                    ("heave_n_s_m", d.heave_n_s_m),
                    ("heave_ratio", d.heave_ratio),
                    ("", None),
                ],
            ),
            (
                "roll",
                [
                    ("roll_n_m_s_rad", d.roll_n_m_s_rad),
                    ("roll_ratio", d.roll_ratio),
                    ("b44_n_m_s", d.b44_n_m_s),
                ],
            ),
            (
                "pitch",
                [
                    ("pitch_n_m_s_rad", d.pitch_n_m_s_rad),
                    ("pitch_ratio", d.pitch_ratio),
                    ("b55_n_m_s", d.b55_n_m_s),
                ],
            ),
        ] {
            let given: Vec<&str> = forms
                .iter()
                .filter(|(_, v)| v.is_some())
                .map(|(k, _)| *k)
                .collect();
            if given.len() > 1 {
                return Err(e(
                    format!("{p}.damping.{}", given[1]),
                    format!(
                        "{dof} damping is given twice ({}): give one of them",
                        given.join(" and ")
                    ),
                ));
            }
        }
        match &v.hydrodynamics {
            Some(h) => {
                let q = format!("{p}.hydrodynamics");
                if h.database.trim().is_empty() {
                    return Err(e(format!("{q}.database"), "expected a file name".into()));
                }
                within(format!("{q}.memory_s"), h.memory_s, 1.0, 600.0)?;
                if h.memory_s / dt > 1e5 && !large {
                    return Err(e(
                        format!("{q}.memory_s"),
                        format!(
                            "{} s of memory at dt = {dt} s is more than 100,000 samples (`keel run --allow-large`, or `simulation.allow_large: true` in a scene or a sweep's `set`, raises it)",
                            h.memory_s
                        ),
                    ));
                }
                if let Some(w) = h.omega_rad_s {
                    within(format!("{q}.omega_rad_s"), w, 1e-3, 100.0)?;
                }
                for (k, p3) in [
                    ("origin_m", h.origin_m),
                    ("reference_point_m", h.reference_point_m),
                ] {
                    if let Some(x) = p3 {
                        for (c, v) in x.iter().enumerate() {
                            within(format!("{q}.{k}[{c}]"), *v, -1e4, 1e4)?;
                        }
                    }
                }
                if let Some(l) = h.ulen_m {
                    within(format!("{q}.ulen_m"), l, 1e-3, 1e4)?;
                }
                if let Some((k, _)) = v.added_mass.entries().first() {
                    return Err(e(
                        format!("{p}.added_mass.{k}"),
                        "with a database the added mass is the database's (A(∞), or A(ω) of the constant model): remove vessels[].added_mass".into(),
                    ));
                }
            }
            None => {
                if v.hydrostatics == Hydrostatics::Bem {
                    return Err(e(
                        format!("{p}.hydrostatics"),
                        "\"bem\" needs a database: add vessels[].hydrodynamics".into(),
                    ));
                }
                if v.excitation == Some(Excitation::Bem) {
                    return Err(e(
                        format!("{p}.excitation"),
                        "\"bem\" needs a database: add vessels[].hydrodynamics".into(),
                    ));
                }
            }
        }
        if let Some(r) = v.mesh_refinement
            && !(1..=MAX_MESH_REFINEMENT).contains(&r)
        {
            return Err(e(
                format!("{p}.mesh_refinement"),
                format!("expected 1 to {MAX_MESH_REFINEMENT}, found {r}"),
            ));
        }
    }
    for (i, q) in sp.equipment.iter().enumerate() {
        let EquipmentSpec::AFrame {
            vessel,
            load,
            winch,
            tip_m,
            wire,
            winch_control,
            ..
        } = q;
        let p = format!("equipment[{i}]");
        check_id(&load.id).map_err(|r| e(format!("{p}.load.id"), r))?;
        if sp.vessels.iter().any(|v| v.id == load.id) {
            return Err(e(
                format!("{p}.load.id"),
                format!(
                    "\"{}\" is also a vessel's id: ids name CSV columns and must be unique",
                    load.id
                ),
            ));
        }
        if sp.equipment[..i].iter().any(|q| {
            let EquipmentSpec::AFrame { load: l, .. } = q;
            l.id == load.id
        }) {
            return Err(e(
                format!("{p}.load.id"),
                format!("duplicate load id \"{}\"", load.id),
            ));
        }
        if !sp.vessels.iter().any(|v| &v.id == vessel) {
            return Err(e(
                format!("{p}.vessel"),
                format!("no vessel has the id \"{vessel}\""),
            ));
        }
        // The tip is in the ship frame; bounds near any hull (the runner checks it against
        // its own hull).
        for (k, t) in tip_m.iter().enumerate() {
            within(format!("{p}.tip_m[{k}]"), *t, -1e4, 1e4)?;
        }
        within(format!("{p}.load.mass_kg"), load.mass_kg, 1e-3, 1e8)?;
        // Beside `size_m`, a radius is not used (the runner says so); it is still checked.
        if load.size_m.is_none() || load.radius_m != 0.0 {
            within(
                format!("{p}.load.radius_m"),
                load.radius_m,
                1e-3,
                limits::MAX_LOAD_SIZE_M,
            )?;
        }
        within(
            format!("{p}.load.rope_length_m"),
            load.rope_length_m,
            0.1,
            limits::MAX_ROPE_M,
        )?;
        for k in 0..2 {
            within(
                format!("{p}.load.initial_swing_deg[{k}]"),
                load.initial_swing_deg[k],
                -89.0,
                89.0,
            )?;
        }
        if let Some(sz) = load.size_m {
            for (k, v) in sz.iter().enumerate() {
                within(
                    format!("{p}.load.size_m[{k}]"),
                    *v,
                    1e-3,
                    limits::MAX_LOAD_SIZE_M,
                )?;
            }
        }
        if let Some(w0) = winch.first()
            && w0.t_s <= 0.0
            && (w0.rope_length_m - load.rope_length_m).abs() > 1e-9
        {
            return Err(e(
                format!("{p}.load.rope_length_m"),
                format!(
                    "{} m, but the winch schedule starts at t = {} s with {} m: make them agree (or start the schedule later)",
                    load.rope_length_m, w0.t_s, w0.rope_length_m
                ),
            ));
        }
        for (k, w) in winch.iter().enumerate() {
            within(
                format!("{p}.winch[{k}].rope_length_m"),
                w.rope_length_m,
                0.1,
                limits::MAX_ROPE_M,
            )?;
            within(format!("{p}.winch[{k}].t_s"), w.t_s, 0.0, 1e9)?;
            if k > 0 && w.t_s <= winch[k - 1].t_s {
                return Err(e(
                    format!("{p}.winch[{k}].t_s"),
                    "winch times must increase".into(),
                ));
            }
        }
        let per_axis = |name: &str, v: Option<PerAxis>, hi: f64| -> Result<()> {
            match v {
                Some(PerAxis::One(x)) => within(format!("{p}.load.{name}"), x, 0.0, hi),
                Some(PerAxis::Three(xs)) => xs
                    .iter()
                    .enumerate()
                    .try_for_each(|(k, x)| within(format!("{p}.load.{name}[{k}]"), *x, 0.0, hi)),
                None => Ok(()),
            }
        };
        if let Some(v) = load.volume_m3 {
            within(format!("{p}.load.volume_m3"), v, 0.0, 1e6)?;
        }
        // Drag and added-mass coefficients of bluff bodies stay below a few units.
        per_axis("drag_coefficient", load.drag_coefficient, 10.0)?;
        per_axis("added_mass_coefficient", load.added_mass_coefficient, 10.0)?;
        per_axis("added_mass_kg", load.added_mass_kg, 1e9)?;
        if load.added_mass_coefficient.is_some() && load.added_mass_kg.is_some() {
            return Err(e(
                format!("{p}.load.added_mass_kg"),
                "give added_mass_coefficient or added_mass_kg, not both".into(),
            ));
        }
        if let Some(w) = wire {
            if let Some(v) = w.ea_n {
                within(format!("{p}.wire.ea_n"), v, 1e2, 1e13)?;
            }
            if let Some(v) = w.damping_ratio {
                within(format!("{p}.wire.damping_ratio"), v, 0.0, 2.0)?;
            }
            if let Some(v) = w.damping_n_s_m {
                within(format!("{p}.wire.damping_n_s_m"), v, 0.0, 1e10)?;
            }
            if let Some(v) = w.mass_kg_m {
                within(format!("{p}.wire.mass_kg_m"), v, 0.0, 1e4)?;
            }
            if let Some(v) = w.breaking_load_n {
                within(format!("{p}.wire.breaking_load_n"), v, 1.0, 1e10)?;
            }
        }
        if let Some(c) = winch_control {
            let q = format!("{p}.winch_control");
            let vmax = c.max_speed_m_s.unwrap_or(DEFAULT_WINCH_SPEED_M_S);
            if let Some(v) = c.max_speed_m_s {
                within(format!("{q}.max_speed_m_s"), v, 1e-3, 20.0)?;
            }
            if let Some(v) = c.max_accel_m_s2 {
                within(format!("{q}.max_accel_m_s2"), v, 1e-3, 50.0)?;
            }
            if !c.schedule.is_empty() && !winch.is_empty() {
                return Err(e(
                    format!("{q}.schedule"),
                    "give a length schedule (winch) or a speed schedule (winch_control.schedule), not both".into(),
                ));
            }
            for (k, w) in c.schedule.iter().enumerate() {
                within(format!("{q}.schedule[{k}].t_s"), w.t_s, 0.0, 1e9)?;
                within(
                    format!("{q}.schedule[{k}].speed_m_s"),
                    w.speed_m_s,
                    -vmax,
                    vmax,
                )?;
                if k > 0 && w.t_s <= c.schedule[k - 1].t_s {
                    return Err(e(
                        format!("{q}.schedule[{k}].t_s"),
                        "schedule times must increase".into(),
                    ));
                }
            }
            if let Some(h) = c.heave_compensation {
                within(format!("{q}.heave_compensation.gain"), h.gain, 0.0, 1.0)?;
                if let Some(v) = h.max_speed_m_s {
                    within(
                        format!("{q}.heave_compensation.max_speed_m_s"),
                        v,
                        1e-3,
                        vmax,
                    )?;
                }
            }
            let lo = c.min_length_m.unwrap_or(0.1);
            let hi = c.max_length_m.unwrap_or(limits::MAX_ROPE_M);
            if let Some(v) = c.min_length_m {
                within(format!("{q}.min_length_m"), v, 0.1, limits::MAX_ROPE_M)?;
            }
            if let Some(v) = c.max_length_m {
                within(format!("{q}.max_length_m"), v, lo, limits::MAX_ROPE_M)?;
            }
            if load.rope_length_m < lo || load.rope_length_m > hi {
                return Err(e(
                    format!("{p}.load.rope_length_m"),
                    format!(
                        "{} m lies outside the winch's lengths {lo} to {hi} m",
                        load.rope_length_m
                    ),
                ));
            }
            if let Some(v) = c.brake_t_s {
                within(format!("{q}.brake_t_s"), v, 0.0, 1e9)?;
            }
            if let Some(v) = c.brake_decel_m_s2 {
                within(format!("{q}.brake_decel_m_s2"), v, 1e-3, 100.0)?;
            }
        }
    }
    if sp.output.sample_dt_s < sp.simulation.dt_s {
        return Err(e(
            "output.sample_dt_s".into(),
            "must not be smaller than simulation.dt_s".into(),
        ));
    }
    let steps = sp.simulation.duration_s / dt;
    let samples = sp.simulation.duration_s / sp.output.sample_dt_s;
    if !large && steps > limits::MAX_STEPS {
        return Err(e(
            "simulation.duration_s".into(),
            format!(
                "{steps:.3e} time steps is more than the limit {:.0e} (duration_s / dt_s); `keel run --allow-large`, or `simulation.allow_large: true` in a scene or a sweep's `set`, raises it",
                limits::MAX_STEPS
            ),
        ));
    }
    if !large && samples > limits::MAX_SAMPLES {
        return Err(e(
            "output.sample_dt_s".into(),
            format!(
                "{samples:.3e} samples is more than the limit {:.0e} (duration_s / sample_dt_s); --allow-large raises it",
                limits::MAX_SAMPLES
            ),
        ));
    }
    if steps > 1e12 {
        return Err(e(
            "simulation.duration_s".into(),
            format!("{steps:.3e} time steps cannot be run"),
        ));
    }
    Ok(())
}
