//! The physics engine: the only module that touches rapier. Every hull is a rapier dynamic
//! body with a parry trimesh collider from its hull mesh; mass, CG and inertia come from the
//! weight model, not from collider density. Force models from [`crate::forces`] are evaluated
//! every step on the body state, rapier's persistent user forces are reset, and the new wrench
//! is added before `step()`.
//!
//! Added mass: rapier holds one scalar mass and a principal inertia per body. keel puts the
//! heave added mass A33 into the body's scalar mass (with `gravity_scale = m/(m + A33)`, so the
//! weight stays m g) and the roll, pitch and yaw added inertia into its principal inertia; both
//! are then implicit and unconditionally stable. The surge and sway differences A11 − A33 and
//! A22 − A33 are applied as explicit forces −(A_jj − A33) a_j from the previous step's
//! acceleration in body axes; that feedback is stable while |A_jj − A33| < (m + A33), which is
//! checked (box barges: about 0.45).
//!
//! A load hangs from an A-frame tip on an elastic wire ([`crate::forces::wire`]): an explicit
//! spring-dashpot between the tip and the load, evaluated every step at the same leading state
//! as the hull forces, applied to the load and, equal and opposite, to the carrier at the tip
//! (the load pulls on the ship). Its unstretched length comes from the winch
//! ([`crate::forces::winch`]), stepped first. A rapier rope joint stays behind the wire as a
//! safety limit at the stretch of 20 times the load's weight (it never acts on a sound wire;
//! when it does, the wire would have parted and the run says so). The wave-zone forces
//! ([`crate::forces::wave_zone`]) act on the load; the heave added mass of its wet part and the
//! wire's mass are in the load's rapier mass (gravity scaled so the weight stays that of the
//! load and the wire), the horizontal added mass beyond heave's is explicit. The wire's mass
//! is lumped into the load (no wire dynamics, no wire drag).

use nalgebra::{Matrix3, SymmetricEigen, UnitQuaternion, Vector2, Vector3};
use rapier3d::prelude::*;

use crate::convert::{pose, rot_from_glam, rot_to_glam, vec_from_glam, vec_to_glam};
use crate::engine::EngineParams;
use crate::error::{Error, Result};
use crate::force_model::{ForceContext, ForceModel, standard_models};
use crate::forces::wave_zone::{LoadHydro, wave_zone_force};
use crate::forces::winch::{Winch, WinchProgram, WinchState};
use crate::forces::wire::ElasticWire;
use crate::forces::{BodyMesh, BodyState, Wrench};
use crate::hook_load::{HookLoad, HookSample};
use crate::vessel::{MotionMode, VesselModel};
use crate::waves::Sea;

/// Collision group of hulls.
const HULLS: Group = Group::GROUP_1;
/// Collision group of loads.
const LOADS: Group = Group::GROUP_2;
/// Marks a load collider's user data; the low bits hold its carrier's index (a hull's user data
/// is its vessel index).
const LOAD_TAG: u128 = 1 << 64;

/// Contact filter: a load does not collide with the hull of the vessel that carries it (its
/// rope passes the deck edge; it lands on other hulls), for any number of vessels.
struct CarrierFilter;

impl PhysicsHooks for CarrierFilter {
    fn filter_contact_pair(&self, c: &PairFilterContext) -> Option<SolverFlags> {
        let a = c.colliders[c.collider1].user_data;
        let b = c.colliders[c.collider2].user_data;
        let carried = |load: u128, hull: u128| load & LOAD_TAG != 0 && load & !LOAD_TAG == hull;
        if carried(a, b) || carried(b, a) {
            None
        } else {
            Some(SolverFlags::default())
        }
    }
}

/// The initial offsets (heave m, roll, pitch, yaw rad; see [`SimWorld::new`]) with each free
/// vessel moved to where the loads hanging from it hold it: the pull of each wire at its tip,
/// (weight − buoyancy) cos² θ down for a load released at a swing θ, taken through the
/// vessel's restoring matrix about its own equilibrium (exact for linear and BEM
/// hydrostatics), then Newton steps with that matrix on the clipped hull's buoyancy for mesh
/// hydrostatics (the linear step alone left PX121, heeled 2.9° by a 20 t side load, 3.7 %
/// short). A vessel started at its unloaded equilibrium rolled through twice that heel at
/// the start, in calm water (tested: the roll stays within 1e-3° of its start). A vessel the
/// estimate would move by 1 (m or rad) or more starts at its own equilibrium, and is named
/// in the notes returned beside the offsets.
fn loaded_start(
    vessels: &[VesselModel],
    loads: &[LoadModel],
    initial: &[[f64; 4]],
    sea: &Sea,
    rho: f64,
    g: f64,
) -> (Vec<[f64; 4]>, Vec<String>) {
    let mut out = initial.to_vec();
    let mut notes = Vec::new();
    for (i, m) in vessels.iter().enumerate() {
        if m.motion != MotionMode::Free || !loads.iter().any(|l| l.vessel == i) {
            continue;
        }
        let heading =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), m.heading + initial[i][3]);
        // The wires' pull (heave force, roll and pitch moments about G, heading frame).
        let pull_at = |s: &BodyState| -> Vector3<f64> {
            let mut f = Vector3::zeros();
            for l in loads.iter().filter(|l| l.vessel == i) {
                let swing = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), l.initial_swing[0])
                    * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), l.initial_swing[1]);
                let down = swing * Vector3::new(0.0, 0.0, -1.0);
                let len = l.initial_length;
                let tip = s.position + s.rotation * l.tip_body;
                let p = tip + down * len;
                let wet = l.hydro.fraction(p.z, sea.elevation(p.x, p.y, 0.0));
                let net = (l.weight(g, len) - rho * g * l.hydro.volume_m3 * wet).max(0.0);
                // Along the wire (weight − buoyancy) cos θ; its vertical part.
                let pull = net * down.z * down.z;
                let r = heading.inverse() * (s.rotation * l.tip_body);
                f += Vector3::new(-pull, -r.y * pull, r.x * pull);
            }
            f
        };
        let Some(c_inv) = m.restoring.try_inverse() else {
            notes.push(format!(
                "vessel {}: its restoring matrix is singular, so where its loads hold it cannot be estimated: it starts at its own equilibrium and the loads pull it from there",
                m.id
            ));
            continue;
        };
        // Solved about the vessel's own equilibrium (at its initial yaw); the scene's initial
        // heave, roll and pitch are then added to where the loads hold it.
        let state = |x: &Vector3<f64>| m.initial_state(x[0], x[1], x[2], initial[i][3]);
        // The linear step; on the mesh, Newton steps with the same matrix on the clipped hull's
        // buoyancy until the residual is round-off (the restoring softens as a hull heels).
        let mut x = c_inv * pull_at(&state(&Vector3::zeros()));
        if m.hydrostatics == crate::vessel::Hydrostatics::Mesh {
            for _ in 0..8 {
                let s = state(&x);
                let w = crate::forces::calm_hydrostatics(&m.mesh, &s, rho, g);
                let t = heading.inverse() * w.torque;
                let r = Vector3::new(w.force.z - m.mass * g, t.x, t.y) + pull_at(&s);
                let step = c_inv * r;
                x += step;
                if step.norm() < 1e-9 {
                    break;
                }
            }
        }
        if x.iter().all(|v| v.is_finite()) && x.norm() < 1.0 {
            out[i][0] += x[0];
            out[i][1] += x[1];
            out[i][2] += x[2];
        } else {
            notes.push(format!(
                "vessel {}: the loads hanging from it pull it further from its own equilibrium than its restoring can estimate (1 m or 1 rad, or no settled pose at all): it starts at its own equilibrium and the loads pull it from there (a load this heavy may sink or capsize it)",
                m.id
            ));
        }
    }
    (out, notes)
}

/// A load on an elastic wire from a vessel's A-frame, paid out by a winch.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadModel {
    /// Identifier.
    pub id: String,
    /// Index of the vessel carrying the A-frame.
    pub vessel: usize,
    /// Rope hanging point relative to the vessel's CG, body axes, m.
    pub tip_body: Vector3<f64>,
    /// Mass, kg.
    pub mass: f64,
    /// Sphere radius, m.
    pub radius: f64,
    /// Box size (length, breadth, height), m, for a box-shaped load.
    pub size: Option<Vector3<f64>>,
    /// Unstretched wire length at t = 0, m.
    pub initial_length: f64,
    /// The winch and its program.
    pub winch: Winch,
    /// The wire (its damping coefficient adds to [`LoadModel::wire_damping_ratio`]'s).
    pub wire: ElasticWire,
    /// Minimum breaking load of the wire, N, where known: a tension above it is warned about
    /// (the wire is kept whole).
    pub breaking_load_n: Option<f64>,
    /// Damping ratio of the wire's axial mode, on the load's current mass and wire length.
    pub wire_damping_ratio: f64,
    /// What the water sees of the load.
    pub hydro: LoadHydro,
    /// Initial swing angles (about world x, about world y), rad.
    pub initial_swing: [f64; 2],
}

impl LoadModel {
    /// How far the load's lowest point is below its centre (m) when it is turned by `rotation`
    /// (body to world): its radius for a sphere; for a box, Σ_j |R_zj| s_j / 2 over its sides
    /// s (its upright half-height only when it hangs level).
    pub fn depth_below_centre(&self, rotation: &nalgebra::UnitQuaternion<f64>) -> f64 {
        depth_below_centre(self.size, self.radius, rotation)
    }

    /// The weight in air of the load and of a wire of length `length` (m), N.
    pub fn weight(&self, g: f64, length: f64) -> f64 {
        (self.mass + self.wire.mass_kg_m * length) * g
    }

    /// The length of the rapier rope joint kept as a safety limit behind the elastic wire of
    /// unstretched length `length` (m): the stretch at which the wire would carry 20 times the
    /// load's weight (far beyond a wire's breaking load), plus `margin` (m).
    pub fn joint_length(&self, g: f64, length: f64, margin: f64) -> f64 {
        let stretch = 20.0 * self.weight(g, length) * length / self.wire.ea_n.max(1e-300);
        length + stretch.max(0.01) + margin
    }
}

struct SimVessel {
    model: VesselModel,
    handle: RigidBodyHandle,
    /// The force models, summed in order (see [`crate::force_model`]).
    forces: Vec<Box<dyn ForceModel>>,
    /// The volume its hull mesh encloses, m³: its buoyancy when wholly under water.
    volume: f64,
}

/// The tilt from upright beyond which a free vessel is taken as capsized and its run stops,
/// rad: on its beam ends (90°), its deck vertical; no righting of a hull form or a loading the
/// engine models brings it back from there within the run's meaning.
pub const CAPSIZE_TILT: f64 = std::f64::consts::FRAC_PI_2;

struct SimLoad {
    model: LoadModel,
    handle: RigidBodyHandle,
    collider: ColliderHandle,
    /// The safety rope joint; `None` once the load is released.
    joint: Option<ImpulseJointHandle>,
    winch: WinchState,
    prev_linvel: Vector3<f64>,
    /// Acceleration of the load over the last step, m/s².
    accel: Vector3<f64>,
    prev_tip_vel: Vector3<f64>,
    /// Wire tension applied over the last step, N.
    tension: f64,
    /// Submerged fraction at the last step.
    submerged: f64,
    /// Force of the wire on the load over the last step (world), N.
    wire_force: Vector3<f64>,
    /// Mass added to the load's collider mass in rapier (wire and heave added mass), kg.
    extra_mass: f64,
    stats: HookLoad,
    /// Steps at which the safety rope joint held the load (the wire would have parted).
    limit_hits: usize,
    /// When the tension first went above the wire's breaking load (s), and its highest (N).
    over_breaking: Option<(f64, f64)>,
    /// Largest lag of the winch behind its length schedule, m.
    max_lag: f64,
    /// Steps at which the winch stood at an end stop while its program asked for more.
    end_stop_steps: usize,
}

/// One vessel in a sample (world frame; angles from the equilibrium pose and heading).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VesselSample {
    /// x of the CG, m.
    pub x: f64,
    /// y of the CG, m.
    pub y: f64,
    /// Heave from equilibrium, m.
    pub heave: f64,
    /// Roll, rad.
    pub roll: f64,
    /// Pitch, rad.
    pub pitch: f64,
    /// Yaw from the heading, rad.
    pub yaw: f64,
}

/// One load in a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadSample {
    /// Position, world frame, m.
    pub position: Vector3<f64>,
    /// Swing from the vertical, rad.
    pub swing: f64,
    /// Wire tension applied over the last step (instantaneous, not averaged), N.
    pub tension: f64,
    /// Unstretched wire length, m.
    pub rope_length: f64,
    /// Wire stretch (distance less unstretched length; negative when slack), m.
    pub stretch: f64,
    /// Winch line speed (payout positive), m/s.
    pub winch_speed: f64,
    /// Submerged fraction of the load's volume.
    pub submerged_fraction: f64,
    /// Signed swing in the world x–z plane (positive towards +x of the tip), rad.
    pub swing_x: f64,
    /// Signed swing in the world y–z plane (positive towards +y of the tip), rad.
    pub swing_y: f64,
}

/// What one sample of the world holds, per vessel and per load (the channels of
/// [`crate::channel`] read it).
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Per vessel.
    pub vessels: Vec<VesselSample>,
    /// Per load.
    pub loads: Vec<LoadSample>,
}

/// Many vessels and loads in one rapier world.
pub struct SimWorld {
    world: PhysicsWorld,
    vessels: Vec<SimVessel>,
    loads: Vec<SimLoad>,
    /// The sea.
    pub sea: Sea,
    /// Warnings about the model (under-resolved waves, …), for the summary and the user.
    pub warnings: Vec<String>,
    /// The floating origin: world position of rapier's origin, m.
    origin: Vector3<f64>,
    rho: f64,
    g: f64,
    /// Simulated time, s: `steps` × `dt` (not a running sum, whose round-off put a step at
    /// 30.039999999998308 s and a schedule's change at 30.04 s a step late).
    t: f64,
    /// Steps taken.
    steps: u64,
    dt: f64,
    params: EngineParams,
    custom_forces: bool,
    /// The sea floor's depth, m (`None`: deep water, no floor); keel models no contact with
    /// it, so a hull or load that reaches it is only reported.
    sea_floor: Option<f64>,
    /// Per body that reached the sea floor ("vessel v", "load l"): when it first did (s) and
    /// its deepest point below the floor (m), seen at the samples.
    floor_hits: std::collections::BTreeMap<String, (f64, f64)>,
    /// The physical verdict that stopped the run (a capsize, a sinking), if one did.
    verdict: Option<String>,
}

/// Everything a world is built from.
pub struct WorldSetup {
    /// The vessels.
    pub vessels: Vec<VesselModel>,
    /// Per vessel: (heave m, roll, pitch, yaw rad) offsets from its equilibrium at t = 0.
    pub initial: Vec<[f64; 4]>,
    /// The loads.
    pub loads: Vec<LoadModel>,
    /// The sea.
    pub sea: Sea,
    /// Water density, kg/m³.
    pub rho: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
    /// Time step, s.
    pub dt: f64,
    /// Engine thresholds and constants.
    pub params: EngineParams,
}

/// How far the lowest point of a load is below its centre (m) when it is turned by `rotation`
/// (body to world): `radius` (m) for a sphere (`size` None); for a box of sides `size` (m,
/// body axes), Σ_j |R_zj| s_j / 2, its upright half-height only when it is level.
pub fn depth_below_centre(
    size: Option<Vector3<f64>>,
    radius: f64,
    rotation: &nalgebra::UnitQuaternion<f64>,
) -> f64 {
    match size {
        None => radius,
        Some(b) => {
            let m = rotation.to_rotation_matrix();
            let r = m.matrix().row(2);
            0.5 * (r[0].abs() * b.x + r[1].abs() * b.y + r[2].abs() * b.z)
        }
    }
}

/// The world heights (m) of the lowest and the highest vertex of `mesh` (about the CG, body
/// axes) on a body in state `s`.
fn hull_heights(mesh: &BodyMesh, s: &BodyState) -> (f64, f64) {
    let row = s.rotation.to_rotation_matrix().matrix().row(2).transpose();
    let (lo, hi) = mesh
        .vertices
        .iter()
        .map(|p| row.dot(p))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
            (lo.min(z), hi.max(z))
        });
    (lo + s.position.z, hi + s.position.z)
}

/// The state of a rapier body in the world frame: rapier holds positions (in f32) relative to
/// the scene's origin `o`, a point near the fleet, so that its resolution does not depend on
/// where the scene is placed; keel's force models see world positions in f64.
fn body_state(rb: &RigidBody, o: &Vector3<f64>) -> BodyState {
    BodyState {
        position: vec_from_glam(rb.translation()) + o,
        rotation: rot_from_glam(rb.rotation()),
        linvel: vec_from_glam(rb.linvel()),
        angvel: vec_from_glam(rb.angvel()),
    }
}

/// Why `params.froude_krylov_dt_s` is too long (at time steps of `dt`, s) for the free vessels
/// of `models` that take Froude–Krylov on their mesh: against `wave` (the sea's frequency,
/// rad/s, 0 for a sea of no height, and what it is; `None`: still water, no components) and
/// each such vessel's heave, roll and pitch natural frequencies, if it is (`None` also when no
/// vessel takes it).
pub fn fk_interval_problem<'a>(
    models: impl IntoIterator<Item = &'a VesselModel>,
    wave: Option<(f64, String)>,
    params: &EngineParams,
    dt: f64,
) -> Option<String> {
    let wave = wave?;
    params.froude_krylov_dt_s?;
    let mesh_fk: Vec<&VesselModel> = models
        .into_iter()
        .filter(|m| {
            m.motion == MotionMode::Free
                && m.hydrostatics == crate::vessel::Hydrostatics::Mesh
                && m.excitation == crate::vessel::Excitation::FroudeKrylov
        })
        .collect();
    if mesh_fk.is_empty() {
        return None;
    }
    let modes = mesh_fk.iter().flat_map(|m| {
        m.natural_periods()
            .into_iter()
            .zip(["heave", "roll", "pitch"])
            .map(move |(p, mode)| {
                (
                    2.0 * std::f64::consts::PI / p,
                    format!("vessel {}'s {mode} (natural period {p:.2} s)", m.id),
                )
            })
    });
    params.fk_interval_problem(std::iter::once(wave).chain(modes), dt)
}

/// Why vessel `m`'s surge or sway added mass is too far from its heave added mass for the
/// explicit correction (more than `bound` times m + A33 apart), if it is.
pub fn unstable_added_mass(m: &VesselModel, bound: f64) -> Option<String> {
    let a = m.added_mass;
    let total = m.mass + a[2];
    [(0, "surge"), (1, "sway")].into_iter().find_map(|(j, name)| {
        ((a[j] - a[2]).abs() >= bound * total).then(|| {
            format!(
                "{name} added mass {:.4e} kg differs from heave's {:.4e} kg by more than {bound} (m + A33): the explicit correction would be unstable",
                a[j], a[2]
            )
        })
    })
}

/// Makes the calling thread one of the threads of rayon's global pool, the pool on which
/// [`SimWorld::step`] evaluates the force models of several free vessels in parallel; the pool
/// has [`pool_threads`] threads in all (`RAYON_NUM_THREADS`, or one per core). A step taken on
/// this thread then splits its vessels between this thread and the pool's others, rather than
/// handing them all to the pool and sleeping until they are done (on 2 cores, measured in
/// `benches/engine.rs` against `step/*_handed_off`: 10 PSVs in waves 92–129 against 97–195 µs
/// per step in the runs where they differed; 100 in still water 181 against 199 µs in one run,
/// within the machine's noise in others). The results are the same bits either way.
///
/// Call it once, early, from the thread that steps the worlds (the binary's `run` and `view`
/// call it from the main thread), and keep that thread alive: the pool does not give this
/// thread work started on other threads, so such work gets the pool's other threads only.
/// Nothing is done, and false returned, where that would leave none: with one thread in all
/// (the pool as it is then serves every thread alike); and where it cannot be done: if the
/// global pool was already built, if this thread is already in a pool, or if the pool's threads
/// could not be started.
pub fn join_thread_pool() -> bool {
    if rayon::current_thread_index().is_some() {
        return false;
    }
    let (threads, _) = pool_threads();
    threads > 1
        && rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .use_current_thread()
            .build_global()
            .is_ok()
}

/// The most threads rayon's global pool is given, per core: more gain nothing for the vessels'
/// force models, and a mistyped `RAYON_NUM_THREADS` (100000) would spend minutes and gigabytes
/// starting threads before the first step.
pub const MAX_THREADS_PER_CORE: usize = 4;

/// How many threads rayon's global pool is to have: `RAYON_NUM_THREADS` where it is a positive
/// whole number (as rayon reads it), else one per core; at most [`MAX_THREADS_PER_CORE`] per
/// core, with a warning when that cuts the number asked for.
pub fn pool_threads() -> (usize, Option<String>) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let most = MAX_THREADS_PER_CORE * cores;
    match std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|&n| n > 0)
    {
        Some(n) if n > most => (
            most,
            Some(format!(
                "RAYON_NUM_THREADS={n} is more than {MAX_THREADS_PER_CORE} threads per core on {cores} core(s): {most} are used"
            )),
        ),
        Some(n) => (n, None),
        None => (cores, None),
    }
}

/// Builds rayon's global pool (not joined) with [`pool_threads`]'s number where that number is
/// cut, so that no later use of the pool starts the number asked for; returns the warning then.
pub fn cap_thread_pool() -> Option<String> {
    let (threads, warning) = pool_threads();
    if warning.is_some() {
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build_global();
    }
    warning
}

impl SimWorld {
    /// Builds the world with the default [`EngineParams`]. `initial[i]` = (heave m, roll,
    /// pitch, yaw rad) offsets of vessel i.
    pub fn new(
        vessels: Vec<VesselModel>,
        initial: &[[f64; 4]],
        loads: Vec<LoadModel>,
        sea: Sea,
        rho: f64,
        g: f64,
        dt: f64,
    ) -> Result<SimWorld> {
        SimWorld::build(WorldSetup {
            vessels,
            initial: initial.to_vec(),
            loads,
            sea,
            rho,
            g,
            dt,
            params: EngineParams::default(),
        })
    }

    /// Builds the world; every vessel carries the [`standard_models`] of its model.
    pub fn build(setup: WorldSetup) -> Result<SimWorld> {
        let WorldSetup {
            vessels,
            initial,
            loads,
            sea,
            rho,
            g,
            dt,
            params,
        } = setup;
        if initial.len() != vessels.len() {
            return Err(Error::input(
                "initial",
                format!(
                    "one initial offset per vessel: {} for {} vessels",
                    initial.len(),
                    vessels.len()
                ),
            ));
        }
        // The floating origin: the mean horizontal position of the vessels.
        let origin = if vessels.is_empty() {
            Vector3::zeros()
        } else {
            let n = vessels.len() as f64;
            let c = vessels.iter().map(|m| m.position).sum::<Vector2<f64>>() / n;
            Vector3::new(c.x, c.y, 0.0)
        };
        let (initial, start_notes) = loaded_start(&vessels, &loads, &initial, &sea, rho, g);
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -(g as f32));
        world.integration_parameters.dt = dt as f32;
        let mut sim_vessels = Vec::new();
        for (i, m) in vessels.into_iter().enumerate() {
            if let Some(why) = unstable_added_mass(&m, params.added_mass_bound) {
                return Err(Error::input(format!("vessel {}: added_mass", m.id), why));
            }
            let total = m.mass + m.added_mass[2];
            // A prescribed vessel starts where its motion is at t = 0 (no jump at the first step).
            let s0 = match m.motion {
                MotionMode::Prescribed => m.prescribed_state(0.0),
                _ => m.initial_state(initial[i][0], initial[i][1], initial[i][2], initial[i][3]),
            };
            let builder = match m.motion {
                MotionMode::Free => RigidBodyBuilder::dynamic(),
                MotionMode::Fixed | MotionMode::Prescribed => {
                    RigidBodyBuilder::kinematic_position_based()
                }
            };
            // With couplings (a BEM database), the whole explicit part ΔA must keep the
            // fixed-point iteration of the explicit correction contracting: the spectral
            // radius of M⁻¹ᐟ² ΔA M⁻¹ᐟ² (M = blockdiag((m + A33) I, I + A_rot)) below the bound.
            let rot = m.added_mass_matrix.fixed_view::<3, 3>(3, 3).into_owned();
            let rot = 0.5 * (rot + rot.transpose());
            let it = m.inertia + rot;
            let delta = crate::force_model::explicit_added_mass(&m);
            if m.hydro.is_some() {
                let mut msqrt = nalgebra::Matrix6::<f64>::zeros();
                for k in 0..3 {
                    msqrt[(k, k)] = 1.0 / total.sqrt();
                }
                let e = SymmetricEigen::new(it);
                let inv_sqrt = e.eigenvectors
                    * Matrix3::from_diagonal(&e.eigenvalues.map(|l| 1.0 / l.max(1e-300).sqrt()))
                    * e.eigenvectors.transpose();
                msqrt.fixed_view_mut::<3, 3>(3, 3).copy_from(&inv_sqrt);
                // (ΔA as it is: a database's couplings need not be symmetric, and the
                // iteration converges on the whole matrix, not on its symmetric part.)
                let rho = (msqrt * delta * msqrt)
                    .complex_eigenvalues()
                    .iter()
                    .map(|z| z.norm())
                    .fold(0.0, f64::max);
                if rho.is_nan() || rho >= params.added_mass_bound {
                    return Err(Error::input(
                        format!("vessel {}: hydrodynamics.database", m.id),
                        format!(
                            "the added mass rapier cannot hold (couplings and surge/sway beyond heave) is {rho:.3} of the body's mass matrix, more than {}: the explicit correction would be unstable",
                            params.added_mass_bound
                        ),
                    ));
                }
            }
            let eig = SymmetricEigen::new(it);
            let mut frame = eig.eigenvectors;
            if frame.determinant() < 0.0 {
                frame.column_mut(2).neg_mut();
            }
            let frame_q = UnitQuaternion::from_matrix(&frame);
            let props = MassProperties::with_principal_inertia_frame(
                Vector::ZERO,
                total as f32,
                vec_to_glam(&eig.eigenvalues),
                rot_to_glam(&frame_q),
            );
            let rb = builder
                .pose(pose(&(s0.position - origin), &s0.rotation))
                .additional_mass_properties(props)
                .gravity_scale((m.mass / total) as f32)
                .gyroscopic_forces_enabled(false)
                .can_sleep(false)
                .build();
            let handle = world.bodies.insert(rb);
            let verts: Vec<Vector> = m.collision_mesh.vertices.iter().map(vec_to_glam).collect();
            let collider = ColliderBuilder::trimesh(verts, m.collision_mesh.triangles.clone())
                .map_err(|e| Error::Simulation(format!("vessel {}: hull collider: {e}", m.id)))?
                .density(0.0)
                .collision_groups(InteractionGroups::new(
                    HULLS,
                    Group::ALL,
                    InteractionTestMode::And,
                ))
                .user_data(i as u128)
                .build();
            world
                .colliders
                .insert_with_parent(collider, handle, &mut world.bodies);
            let forces = standard_models(&m, &s0, m.heading + initial[i][3], &params);
            // Σ a·(b × c)/6 over the outward triangles (about any point: the CG here).
            let volume = m
                .mesh
                .triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| m.mesh.vertices[i as usize]);
                    a.dot(&b.cross(&c)) / 6.0
                })
                .sum::<f64>();
            sim_vessels.push(SimVessel {
                model: m,
                handle,
                forces,
                volume,
            });
        }
        let mut sim_loads = Vec::new();
        for l in loads {
            let v = &sim_vessels[l.vessel];
            let id = l.id.clone();
            let bad = |field: &str, why: String| Error::input(format!("load {id}: {field}"), why);
            if !(l.wire.ea_n.is_finite() && l.wire.ea_n > 0.0) {
                return Err(bad(
                    "wire.ea_n",
                    format!("expected EA > 0 N, found {}", l.wire.ea_n),
                ));
            }
            // The surge and sway added mass beyond heave's is explicit (as for hulls).
            let ratio = l.hydro.explicit_added_mass_ratio(l.mass, rho);
            if ratio >= params.added_mass_bound {
                return Err(bad(
                    "added_mass_coefficient",
                    format!(
                        "the horizontal added mass differs from the vertical by {ratio:.3} of the mass with added mass, more than {}: the explicit correction would be unstable",
                        params.added_mass_bound
                    ),
                ));
            }
            // The load starts moving with its hanging point (a prescribed ship already moves),
            // at the static stretch of its weight less its buoyancy there.
            let vs = match v.model.motion {
                MotionMode::Prescribed => v.model.prescribed_state(0.0),
                _ => body_state(&world.bodies[v.handle], &origin),
            };
            let r_tip = vs.rotation * l.tip_body;
            let tip = vs.position + r_tip;
            let v_tip = vs.linvel + vs.angvel.cross(&r_tip);
            let len = l.initial_length;
            let swing = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), l.initial_swing[0])
                * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), l.initial_swing[1]);
            let down = swing * Vector3::new(0.0, 0.0, -1.0);
            // Released at rest at a swing θ from the vertical, the wire carries the weight's
            // share along it, (weight − buoyancy) cos θ (the rest swings the load); the full
            // weight there would start an axial bounce.
            let along = (-down.z).max(0.0);
            let k = l.wire.stiffness(len);
            let mut stretch = l.weight(g, len) * along / k;
            for _ in 0..3 {
                let p = tip + down * (len + stretch);
                let f = l.hydro.fraction(p.z, sea.elevation(p.x, p.y, 0.0));
                let net = l.weight(g, len) - rho * g * l.hydro.volume_m3 * f;
                stretch = (net * along / k).max(0.0);
            }
            let p = tip + down * (len + stretch);
            // What the first sample records, before a step has looked at the water.
            let submerged = l.hydro.fraction(p.z, sea.elevation(p.x, p.y, 0.0));
            let rb = RigidBodyBuilder::dynamic()
                .translation(vec_to_glam(&(p - origin)))
                .linvel(vec_to_glam(&v_tip))
                .can_sleep(false)
                .build();
            let handle = world.bodies.insert(rb);
            let shape = match l.size {
                Some(sz) => ColliderBuilder::cuboid(
                    (sz.x / 2.0) as f32,
                    (sz.y / 2.0) as f32,
                    (sz.z / 2.0) as f32,
                ),
                None => ColliderBuilder::ball(l.radius as f32),
            };
            // Loads meet every hull but their carrier's (the hook below filters that pair) and
            // never each other.
            let collider = shape
                .mass(l.mass as f32)
                .collision_groups(InteractionGroups::new(
                    LOADS,
                    HULLS,
                    InteractionTestMode::And,
                ))
                .user_data(LOAD_TAG | l.vessel as u128)
                .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                .build();
            let collider = world
                .colliders
                .insert_with_parent(collider, handle, &mut world.bodies);
            let joint = RopeJointBuilder::new(l.joint_length(g, len, params.rope_slack_m) as f32)
                .local_anchor1(vec_to_glam(&l.tip_body))
                .local_anchor2(Vector::ZERO)
                .build();
            let jh = world.impulse_joints.insert(v.handle, handle, joint, true);
            let stats = HookLoad::new(l.mass * g);
            sim_loads.push(SimLoad {
                winch: WinchState::at(len),
                model: l,
                handle,
                collider,
                joint: Some(jh),
                prev_linvel: v_tip,
                accel: Vector3::zeros(),
                prev_tip_vel: v_tip,
                tension: k * stretch,
                submerged,
                wire_force: Vector3::zeros(),
                extra_mass: 0.0,
                stats,
                limit_hits: 0,
                over_breaking: None,
                max_lag: 0.0,
                end_stop_steps: 0,
            });
        }
        Ok(SimWorld {
            world,
            vessels: sim_vessels,
            loads: sim_loads,
            sea,
            warnings: start_notes,
            origin,
            rho,
            g,
            t: 0.0,
            steps: 0,
            dt,
            params,
            custom_forces: false,
            sea_floor: None,
            floor_hits: Default::default(),
            verdict: None,
        })
    }

    /// Adds a force model to vessel i, summed after its standard models from the next step on
    /// (see [`crate::force_model`]).
    pub fn add_force_model(&mut self, i: usize, model: Box<dyn ForceModel>) -> Result<()> {
        let n = self.vessels.len();
        let v = self
            .vessels
            .get_mut(i)
            .ok_or_else(|| Error::input("vessel", format!("no vessel {i} (the world has {n})")))?;
        v.forces.push(model);
        self.custom_forces = true;
        Ok(())
    }

    /// Whether force models were added to the standard ones (they may feed energy in, so the
    /// still-water energy check of a run is off).
    pub fn has_custom_forces(&self) -> bool {
        self.custom_forces
    }

    /// Names of the force models of vessel i, in the order they are summed.
    pub fn force_model_names(&self, i: usize) -> Vec<String> {
        self.vessels
            .get(i)
            .map(|v| v.forces.iter().map(|f| f.name().to_string()).collect())
            .unwrap_or_default()
    }

    /// The engine's thresholds and constants.
    pub fn params(&self) -> &EngineParams {
        &self.params
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Gravitational acceleration, m/s².
    pub fn gravity(&self) -> f64 {
        self.g
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of collider pairs currently in contact (hull–hull and load–hull).
    pub fn active_contacts(&self) -> usize {
        self.world
            .narrow_phase
            .contact_pairs()
            .filter(|p| p.has_any_active_contact())
            .count()
    }

    /// The vessel models.
    pub fn vessel_models(&self) -> impl Iterator<Item = &VesselModel> {
        self.vessels.iter().map(|v| &v.model)
    }

    /// The load models.
    pub fn load_models(&self) -> impl Iterator<Item = &LoadModel> {
        self.loads.iter().map(|l| &l.model)
    }

    /// State of vessel i.
    pub fn vessel_state(&self, i: usize) -> BodyState {
        body_state(&self.world.bodies[self.vessels[i].handle], &self.origin)
    }

    /// State of load i.
    pub fn load_state(&self, i: usize) -> BodyState {
        body_state(&self.world.bodies[self.loads[i].handle], &self.origin)
    }

    /// World position of load i's rope hanging point, m.
    pub fn load_tip(&self, i: usize) -> Vector3<f64> {
        let l = &self.loads[i].model;
        let s = self.vessel_state(l.vessel);
        s.position + s.rotation * l.tip_body
    }

    /// Fraction p of the step at which force models are evaluated. rapier holds a force constant
    /// over a step and integrates it in N substeps (velocity, then position, per substep), so a
    /// position moves by dt v + c dt² a with c = (N + 1)/(2N). A force evaluated at the state
    /// extrapolated by p dt with p = 1 − c makes the step map of a linear oscillator
    /// area-preserving (determinant 1): no numerical damping, positive or negative, at any dt.
    pub fn force_lead(&self) -> f64 {
        let n = self
            .world
            .integration_parameters
            .num_solver_iterations
            .max(1) as f64;
        1.0 - (n + 1.0) / (2.0 * n)
    }

    /// The wrench the force models put on vessel i in its current state at the current time
    /// (the models are evaluated, so stateful ones see one more evaluation).
    pub fn vessel_wrench(&mut self, i: usize) -> Wrench {
        let states: Vec<Option<BodyState>> = (0..self.vessels.len())
            .map(|j| (j == i).then(|| self.vessel_state(i)))
            .collect();
        self.vessel_wrenches(&states, self.t)[i]
    }

    /// The sum of every free vessel's force models at its state in `states` (`None`: not
    /// free, no force) at time `t` (s). Vessels are independent here, so with more than one
    /// free vessel they are evaluated in parallel on rayon's pool; each vessel's sum is the same
    /// whatever the number of threads (the output is byte-identical).
    fn vessel_wrenches(&mut self, states: &[Option<BodyState>], t: f64) -> Vec<Wrench> {
        let (dt, sea, rho, g) = (self.dt, &self.sea, self.rho, self.g);
        let eval = |(i, (v, s)): (usize, (&mut SimVessel, &Option<BodyState>))| {
            let Some(s) = s else {
                return Wrench::default();
            };
            let cx = ForceContext {
                index: i,
                vessel: &v.model,
                state: s,
                t,
                dt,
                sea,
                rho,
                g,
            };
            let mut w = Wrench::default();
            for f in &mut v.forces {
                w = w + f.wrench(&cx);
            }
            w
        };
        if states.iter().flatten().count() > 1 {
            use rayon::prelude::*;
            self.vessels
                .par_iter_mut()
                .zip(states.par_iter())
                .enumerate()
                .map(eval)
                .collect()
        } else {
            self.vessels
                .iter_mut()
                .zip(states.iter())
                .enumerate()
                .map(eval)
                .collect()
        }
    }

    /// The state of vessel i advanced by `lead` (s) at constant velocity: where the force
    /// models are evaluated (see [`SimWorld::force_lead`]).
    fn predicted_state(&self, i: usize, lead: f64) -> BodyState {
        let mut s = self.vessel_state(i);
        s.position += s.linvel * lead;
        s.rotation = UnitQuaternion::from_scaled_axis(s.angvel * lead) * s.rotation;
        s
    }

    /// The state of the carrier of load `i` at `t + lead` (s): predicted at constant velocity
    /// for a free vessel, from its motion for a prescribed one, as it is for a fixed one.
    fn carrier_state(&self, i: usize, lead: f64) -> BodyState {
        let vi = self.loads[i].model.vessel;
        match self.vessels[vi].model.motion {
            MotionMode::Free => self.predicted_state(vi, lead),
            MotionMode::Prescribed => self.vessels[vi].model.prescribed_state(self.t + lead),
            MotionMode::Fixed => self.vessel_state(vi),
        }
    }

    /// Moves load i's winch on by one step and sets the forces on the load for the step; returns
    /// the force of the wire on the carrier and its point (world), N and m.
    fn load_step(&mut self, i: usize, lead: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (t, dt, rho, g) = (self.t, self.dt, self.rho, self.g);
        let vi = self.loads[i].model.vessel;
        let now = self.vessel_state(vi);
        let r_now = now.rotation * self.loads[i].model.tip_body;
        let tip_vel = now.linvel + now.angvel.cross(&r_now);
        let cs = self.carrier_state(i, lead);
        let r_tip = cs.rotation * self.loads[i].model.tip_body;
        let tip = cs.position + r_tip;
        let v_tip = cs.linvel + cs.angvel.cross(&r_tip);
        let mut ls = self.load_state(i);
        ls.position += ls.linvel * lead;
        let l = &mut self.loads[i];
        let old = l.winch;
        l.winch = l.model.winch.step(&old, t, dt, tip_vel.z);
        let asked = l.model.winch.command(&old, t, tip_vel.z);
        let w = &l.model.winch;
        if (l.winch.length_m <= w.min_length_m && asked < -1e-6)
            || (l.winch.length_m >= w.max_length_m && asked > 1e-6)
        {
            l.end_stop_steps += 1;
        }
        if l.model.winch.heave_compensation.is_none()
            && !l.model.winch.braking(t)
            && let Some(target) = l.model.winch.target_length(t + dt)
        {
            l.max_lag = l.max_lag.max((target - l.winch.length_m).abs());
        }
        let frac = if dt > 0.0 { lead / dt } else { 0.0 };
        let len = old.length_m + (l.winch.length_m - old.length_m) * frac;
        let line_speed = (l.winch.length_m - old.length_m) / dt;
        // The water: submerged fraction against the incident surface, buoyancy, drag and wave
        // inertia, and the heave added mass of the wet part in the body's mass.
        let te = t + lead;
        let p = ls.position;
        let eta = self.sea.elevation(p.x, p.y, te);
        let f = l.model.hydro.fraction(p.z, eta);
        let mut force = Vector3::zeros();
        let ca = l.model.hydro.added_mass_coefficient;
        let vol = l.model.hydro.added_mass_volume_m3 * f;
        if f > 0.0 {
            let zc = l.model.hydro.wet_centroid(p.z, eta);
            let q = Vector3::new(p.x, p.y, zc);
            let u = self.sea.velocity(&q, te);
            let a = self.sea.acceleration(&q, te);
            force += wave_zone_force(&l.model.hydro, f, rho, g, &u, &a, &ls.linvel);
            for k in 0..2 {
                force[k] -= (ca[k] - ca[2]) * rho * vol * l.accel[k];
            }
        }
        let wire_mass = l.model.wire.mass_kg_m * len;
        let extra = wire_mass + ca[2] * rho * vol;
        let m_eff = l.model.mass + extra;
        // The wire: tension while taut, with the dashpot on the stretch rate.
        let d = ls.position - tip;
        let dist = d.norm();
        let along = if dist > 0.0 { d / dist } else { -Vector3::z() };
        let rate = (ls.linvel - v_tip).dot(&along) - line_speed;
        let k = l.model.wire.stiffness(len);
        let c = l.model.wire.damping_n_s_m + 2.0 * l.model.wire_damping_ratio * (k * m_eff).sqrt();
        let wire = ElasticWire {
            damping_n_s_m: c,
            ..l.model.wire
        };
        let released = l.joint.is_none();
        let tension = if released {
            0.0
        } else {
            wire.tension(len, dist, rate)
        };
        l.tension = tension;
        if l.model.breaking_load_n.is_some_and(|b| tension > b) {
            let e = l.over_breaking.get_or_insert((t, 0.0));
            e.1 = e.1.max(tension);
        }
        l.submerged = f;
        l.wire_force = -tension * along;
        force += l.wire_force;
        let joint_len = l
            .model
            .joint_length(g, l.winch.length_m, self.params.rope_slack_m);
        let rb = &mut self.world.bodies[l.handle];
        if (extra - l.extra_mass).abs() > 1e-9 * l.model.mass {
            l.extra_mass = extra;
            rb.set_additional_mass(extra as f32, true);
            rb.set_gravity_scale(((l.model.mass + wire_mass) / m_eff) as f32, true);
        }
        rb.reset_forces(false);
        rb.add_force(vec_to_glam(&force), true);
        if let Some(j) = l
            .joint
            .and_then(|h| self.world.impulse_joints.get_mut(h, true))
        {
            j.data.set_limits(JointAxis::LinX, [0.0, joint_len as f32]);
        }
        (tension * along, tip)
    }

    /// Advances the world by one time step. Errors name the time and the body when a state
    /// becomes non-finite or runs away.
    pub fn step(&mut self) -> Result<()> {
        let t1 = (self.steps + 1) as f64 * self.dt;
        let lead = self.force_lead() * self.dt;
        let states: Vec<Option<BodyState>> = (0..self.vessels.len())
            .map(|i| {
                (self.vessels[i].model.motion == MotionMode::Free)
                    .then(|| self.predicted_state(i, lead))
            })
            .collect();
        let mut wrenches = self.vessel_wrenches(&states, self.t + lead);
        // The wires pull on their carriers at the tips (two-way coupling).
        for i in 0..self.loads.len() {
            let (f, at) = self.load_step(i, lead);
            let vi = self.loads[i].model.vessel;
            let cg = self.predicted_state(vi, lead).position;
            wrenches[vi].force += f;
            wrenches[vi].torque += (at - cg).cross(&f);
        }
        for (i, w) in wrenches.iter().enumerate() {
            match self.vessels[i].model.motion {
                MotionMode::Free => {
                    let rb = &mut self.world.bodies[self.vessels[i].handle];
                    rb.reset_forces(false);
                    rb.reset_torques(false);
                    rb.add_force(vec_to_glam(&w.force), true);
                    rb.add_torque(vec_to_glam(&w.torque), true);
                }
                MotionMode::Fixed => {}
                MotionMode::Prescribed => {
                    let s = self.vessels[i].model.prescribed_state(t1);
                    let rb = &mut self.world.bodies[self.vessels[i].handle];
                    rb.set_next_kinematic_position(pose(&(s.position - self.origin), &s.rotation));
                }
            }
        }
        self.world.step_with_events(&CarrierFilter, &());
        self.t = t1;
        self.steps += 1;
        let max_v = self.params.max_speed_m_s;
        let max_w = self.params.max_angular_speed_rad_s;
        for (i, v) in self.vessels.iter_mut().enumerate() {
            let rb = &self.world.bodies[v.handle];
            let s = body_state(rb, &self.origin);
            let ok = s
                .position
                .iter()
                .chain(s.linvel.iter())
                .chain(s.angvel.iter())
                .all(|x| x.is_finite());
            if !ok || s.linvel.norm() > max_v || s.angvel.norm() > max_w {
                return Err(Error::Simulation(format!(
                    "vessel {} diverged at t = {:.3} s (velocity {:.3e} m/s, angular velocity {:.3e} rad/s): the model is unstable for this input",
                    v.model.id,
                    self.t,
                    s.linvel.norm(),
                    s.angvel.norm()
                )));
            }
            if v.model.motion == MotionMode::Free {
                // A run past capsize or sinking has no meaning left: it stops, its record kept.
                let up = (s.rotation * Vector3::z()).z.clamp(-1.0, 1.0);
                if up < CAPSIZE_TILT.cos() {
                    let why = format!(
                        "vessel {} capsized at t = {:.3} s (tilted past {:.0}° from upright): the loading, the load or the sea is beyond what it survives",
                        v.model.id,
                        self.t,
                        CAPSIZE_TILT.to_degrees()
                    );
                    self.verdict = Some(why.clone());
                    return Err(Error::Simulation(why));
                }
                // Sunk: heavier (with what hangs from it) than the water it can displace,
                // going down, and wholly under water (its highest point below the lowest the
                // surface can be): nothing brings it back up. The first two are cheap and
                // false for a vessel afloat, so the hull is looked at only then.
                let pull: f64 = self
                    .loads
                    .iter()
                    .filter(|l| l.model.vessel == i)
                    .map(|l| l.tension)
                    .sum();
                if s.linvel.z < 0.0 && v.model.mass * self.g + pull > self.rho * self.g * v.volume {
                    // The lowest trough: the sum of the amplitudes, or six standard deviations
                    // of the elevation in a sea of many components (the sum grows with their
                    // number).
                    let (sum, sq) = self.sea.components.iter().fold((0.0, 0.0), |(a, b), w| {
                        (a + w.amplitude.abs(), b + w.amplitude * w.amplitude)
                    });
                    let trough = sum.min(6.0 * (sq / 2.0).sqrt());
                    let (_, highest) = hull_heights(&v.model.mesh, &s);
                    if highest < -trough {
                        let why = format!(
                            "vessel {} sank at t = {:.3} s (wholly under water, its highest point {:.2} m deep)",
                            v.model.id, self.t, -highest
                        );
                        self.verdict = Some(why.clone());
                        return Err(Error::Simulation(why));
                    }
                }
            }
            let cx = ForceContext {
                index: i,
                vessel: &v.model,
                state: &s,
                t: self.t,
                dt: self.dt,
                sea: &self.sea,
                rho: self.rho,
                g: self.g,
            };
            for f in &mut v.forces {
                f.after_step(&cx);
            }
        }
        for i in 0..self.loads.len() {
            let s = self.load_state(i);
            let vs = self.vessel_state(self.loads[i].model.vessel);
            let l = &mut self.loads[i];
            if !s
                .position
                .iter()
                .chain(s.linvel.iter())
                .all(|x| x.is_finite())
                || s.linvel.norm() > self.params.max_load_speed_m_s
            {
                return Err(Error::Simulation(format!(
                    "load {} diverged at t = {:.3} s",
                    l.model.id, self.t
                )));
            }
            l.accel = (s.linvel - l.prev_linvel) / self.dt;
            l.prev_linvel = s.linvel;
            let r_tip = vs.rotation * l.model.tip_body;
            let tip = vs.position + r_tip;
            let tip_vel = vs.linvel + vs.angvel.cross(&r_tip);
            let tip_acc = (tip_vel - l.prev_tip_vel) / self.dt;
            l.prev_tip_vel = tip_vel;
            let d = s.position - tip;
            let dist = d.norm();
            if l.joint.is_some()
                && dist
                    >= l.model
                        .joint_length(self.g, l.winch.length_m, self.params.rope_slack_m)
                        - 1e-3
            {
                l.limit_hits += 1;
            }
            let landed = self
                .world
                .narrow_phase
                .contact_pairs_with(l.collider)
                .any(|p| p.has_any_active_contact());
            let swing = if dist > 0.0 {
                (-d.z / dist).clamp(-1.0, 1.0).acos()
            } else {
                0.0
            };
            l.stats.push(&HookSample {
                t: self.t,
                tension: l.tension,
                landed,
                swing,
                tip_velocity: tip_vel,
                tip_acceleration: tip_acc,
                reaction: -l.wire_force,
                at_rest: l.model.weight(self.g, l.winch.length_m)
                    - self.rho * self.g * l.model.hydro.volume_m3 * l.submerged,
            });
        }
        Ok(())
    }

    /// The physical verdict that stopped the run, if one did: a vessel capsized or sank (the
    /// step's error says the same). A sweep counts such a case as run, and failing.
    pub fn verdict(&self) -> Option<&str> {
        self.verdict.as_deref()
    }

    /// Sets the depth of the sea floor (m; `None` for deep water), below which [`Self::sample`]
    /// notes a hull or load that reaches it: keel has no contact with it.
    pub fn set_sea_floor(&mut self, depth: Option<f64>) {
        self.sea_floor = depth.filter(|d| d.is_finite() && *d > 0.0);
    }

    /// Notes the bodies below the sea floor now (see [`Self::set_sea_floor`]).
    fn note_sea_floor(&mut self) {
        let Some(depth) = self.sea_floor else {
            return;
        };
        // Only a body below the floor is named (no string per body and sample otherwise).
        let mut below: Vec<(String, f64)> = Vec::new();
        for i in 0..self.vessels.len() {
            let (lowest, _) = hull_heights(&self.vessels[i].model.mesh, &self.vessel_state(i));
            if lowest < -depth {
                below.push((
                    format!("vessel {}", self.vessels[i].model.id),
                    -depth - lowest,
                ));
            }
        }
        for i in 0..self.loads.len() {
            let l = &self.loads[i].model;
            let st = self.load_state(i);
            let lowest = st.position.z - l.depth_below_centre(&st.rotation);
            if lowest < -depth {
                below.push((format!("load {}", l.id), -depth - lowest));
            }
        }
        for (who, by) in below {
            let e = self.floor_hits.entry(who).or_insert((self.t, 0.0));
            e.1 = e.1.max(by);
        }
    }

    /// The current sample (wire tensions are those of the last step); notes the bodies below
    /// the sea floor.
    pub fn sample(&mut self) -> Sample {
        self.note_sea_floor();
        let vessels = (0..self.vessels.len())
            .map(|i| {
                let s = self.vessel_state(i);
                let m = self.vessels[i].model.motions(&s);
                VesselSample {
                    x: s.position.x,
                    y: s.position.y,
                    heave: m[0],
                    roll: m[1],
                    pitch: m[2],
                    yaw: m[3],
                }
            })
            .collect();
        let loads = (0..self.loads.len())
            .map(|i| {
                let s = self.load_state(i);
                let tip = self.load_tip(i);
                let d = s.position - tip;
                let swing = if d.norm() > 0.0 {
                    (-d.z / d.norm()).clamp(-1.0, 1.0).acos()
                } else {
                    0.0
                };
                let l = &self.loads[i];
                LoadSample {
                    position: s.position,
                    swing,
                    tension: l.tension,
                    rope_length: l.winch.length_m,
                    stretch: d.norm() - l.winch.length_m,
                    winch_speed: l.winch.speed_m_s,
                    submerged_fraction: l.submerged,
                    swing_x: d.x.atan2(-d.z),
                    swing_y: d.y.atan2(-d.z),
                }
            })
            .collect();
        Sample {
            t: self.t,
            vessels,
            loads,
        }
    }

    /// The warnings of the model and of the run so far: the build's, then a wire that would
    /// have parted, a winch held at an end stop, and a winch that lagged its length schedule by
    /// more than 5 cm beyond what its acceleration limit explains.
    pub fn all_warnings(&self) -> Vec<String> {
        let mut out = self.warnings.clone();
        for (who, (t, by)) in &self.floor_hits {
            out.push(format!(
                "{who} reached the sea floor at t = {t:.2} s (up to {by:.2} m below it, {} m deep): keel models no contact with the floor: the record from then has no reaction from it",
                self.sea_floor.unwrap_or(f64::NAN)
            ));
        }
        for l in &self.loads {
            if let (Some((t, peak)), Some(mbl)) = (l.over_breaking, l.model.breaking_load_n) {
                out.push(format!(
                    "load {}: the wire's tension reached {peak:.4e} N, above its breaking load {mbl:.4e} N (first at t = {t:.2} s): it would have parted (keel keeps it whole)",
                    l.model.id
                ));
            }
            if l.limit_hits > 0 {
                out.push(format!(
                    "load {}: at {} steps the wire stretched to 20 times the load's weight and was held by the safety rope joint: it would have parted (its tension is not recorded there)",
                    l.model.id, l.limit_hits
                ));
            }
            if l.end_stop_steps > 0 {
                out.push(format!(
                    "load {}: the winch stood at an end stop ({} to {} m) for {:.1} s while its program asked for more",
                    l.model.id,
                    l.model.winch.min_length_m,
                    l.model.winch.max_length_m,
                    l.end_stop_steps as f64 * self.dt
                ));
            }
            if l.max_lag > 0.05 + l.model.winch.expected_lag() {
                out.push(format!(
                    "load {}: the winch lagged its length schedule by up to {:.3} m (its limits: {} m/s, {} m/s², and its end stops)",
                    l.model.id, l.max_lag, l.model.winch.max_speed_m_s, l.model.winch.max_accel_m_s2
                ));
            }
        }
        out
    }

    /// Wire tension on load i over the last step, N.
    pub fn load_tension(&self, i: usize) -> f64 {
        self.loads[i].tension
    }

    /// Unstretched wire length of load i now, m.
    pub fn load_rope_length(&self, i: usize) -> f64 {
        self.loads[i].winch.length_m
    }

    /// The submerged fraction of load i at the last step (0 dry to 1 wholly under water).
    pub fn load_submerged_fraction(&self, i: usize) -> f64 {
        self.loads[i].submerged
    }

    /// Winch line speed of load i now (payout positive), m/s.
    pub fn load_winch_speed(&self, i: usize) -> f64 {
        self.loads[i].winch.speed_m_s
    }

    /// The hook-load statistics of load i so far.
    pub fn hook_load(&self, i: usize) -> &HookLoad {
        &self.loads[i].stats
    }

    /// Counts the hook-load statistics of every load from time `t` (s) on (the steps before it
    /// are left out: a start-up transient).
    pub fn set_hook_load_start(&mut self, t: f64) {
        for l in &mut self.loads {
            l.stats.start_t_s = t;
        }
    }

    /// Steps at which the safety rope joint behind load i's wire held the load: the elastic
    /// wire would have stretched beyond 20 times the load's weight (it would have parted).
    pub fn wire_limit_hits(&self, i: usize) -> usize {
        self.loads[i].limit_hits
    }

    /// Sends load i's winch to a constant length from now on (a winch moved by hand), m; it
    /// gets there within its speed and acceleration limits.
    pub fn set_rope_length(&mut self, i: usize, length: f64) {
        if let Some(l) = self.loads.get_mut(i) {
            let length = length.max(l.model.winch.min_length_m).max(0.1);
            l.model.winch.program = WinchProgram::Length(vec![(self.t, length)]);
            l.model.winch.heave_compensation = None;
        }
    }

    /// Replaces the sea from now on (a controller changing the weather). Refused when a
    /// vessel's motion or excitation is the closed form of the scene's own wave (prescribed
    /// motion, closed-form excitation), which a new sea would not change.
    pub fn set_sea(&mut self, sea: Sea) -> Result<()> {
        if let Some(v) = self.vessels.iter().find(|v| {
            v.model.motion == MotionMode::Prescribed
                || v.model.excitation == crate::vessel::Excitation::ClosedForm
        }) {
            return Err(Error::input(
                format!("vessel {}", v.model.id),
                "its motion or excitation is the closed form of the scene's wave: change the scene's waves instead",
            ));
        }
        // The sea's (Σ a² ω⁶ / Σ a²)^{1/6}: a regular wave's ω, an irregular sea's discrete
        // (m₆/m₀)^{1/6} (the scene's check takes its spectrum's).
        let (a2, a2w6) = sea.components.iter().fold((0.0, 0.0), |(s, t), w| {
            let a2 = w.amplitude * w.amplitude;
            (s + a2, t + a2 * w.omega.powi(6))
        });
        let omega = if a2 > 0.0 {
            (a2w6 / a2).powf(1.0 / 6.0)
        } else {
            0.0
        };
        if let Some(why) = fk_interval_problem(
            self.vessels.iter().map(|v| &v.model),
            (!sea.components.is_empty()).then(|| (omega, "the new sea".to_string())),
            &self.params,
            self.dt,
        ) {
            return Err(Error::input("simulation.engine.froude_krylov_dt_s", why));
        }
        self.sea = sea;
        for v in &mut self.vessels {
            for f in &mut v.forces {
                f.sea_changed();
            }
        }
        Ok(())
    }

    /// Releases load i from its wire (the hook opens): no tension from now on.
    pub fn release_load(&mut self, i: usize) {
        if let Some(l) = self.loads.get_mut(i)
            && let Some(h) = l.joint.take()
        {
            self.world.impulse_joints.remove(h, true);
        }
    }

    /// Horizontal position of vessel i, m.
    pub fn vessel_xy(&self, i: usize) -> Vector2<f64> {
        let s = self.vessel_state(i);
        Vector2::new(s.position.x, s.position.y)
    }
}
