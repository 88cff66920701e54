//! The force pipeline: every force on a vessel is a [`ForceModel`], and each vessel of a world
//! carries a list of them ([`standard_models`] builds the list a scene asks for). Every step,
//! the engine asks each model of a free vessel for its wrench at the state extrapolated by the
//! force lead (see `SimWorld::force_lead`), sums them in list order, and after the step tells
//! each model the new state ([`ForceModel::after_step`]), so a model may keep state: a filter,
//! a history (radiation memory), a winch or a mooring line.
//!
//! **Where a new model plugs in**: implement [`ForceModel`] (outside the crate too) and add it
//! to a vessel with `SimWorld::add_force_model`; or, for a model a scene switches on, add it to
//! [`standard_models`]. No rapier type appears here: models are tested without the engine.

use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector2, Vector3, Vector6};

use crate::engine::EngineParams;
use crate::forces::{
    BodyState, FirstOrderFk, Wrench, calm_hydrostatics_memo, damping, froude_krylov_linear,
    heading_angle, heading_frame, linear_restoring,
};
use crate::vessel::{Excitation, Hydrostatics, Radiation, VesselModel};
use crate::waves::Sea;

/// What a force model sees when it is evaluated or told of a step.
#[derive(Debug, Clone, Copy)]
pub struct ForceContext<'a> {
    /// Index of the vessel in its world.
    pub index: usize,
    /// The vessel.
    pub vessel: &'a VesselModel,
    /// The body's state, world frame: in [`ForceModel::wrench`], the state at which the force
    /// acts (positions extrapolated by the force lead, velocities of the step's start); in
    /// [`ForceModel::after_step`], the state at the end of the step.
    pub state: &'a BodyState,
    /// Time of the evaluation (or the end of the step), s.
    pub t: f64,
    /// Time step, s.
    pub dt: f64,
    /// The sea.
    pub sea: &'a Sea,
    /// Water density, kg/m³.
    pub rho: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
}

/// A force on a vessel, with the state it needs kept in `self`.
pub trait ForceModel: Send {
    /// A short name (for diagnostics).
    fn name(&self) -> &str;

    /// The wrench on the vessel (world frame, about its CG) at `cx.state` and `cx.t`.
    fn wrench(&mut self, cx: &ForceContext) -> Wrench;

    /// Called after every step with the new state (`cx.state`) and time; the default does
    /// nothing.
    fn after_step(&mut self, _cx: &ForceContext) {}

    /// Called when the world's sea is replaced: a model that caches anything of the waves
    /// drops it; the default does nothing.
    fn sea_changed(&mut self) {}
}

/// The models a vessel carries, in the order they are summed: hydrostatics and wave
/// excitation, the closed-form excitation when asked, damping, the surge/sway added-mass
/// correction and the gyroscopic torque. `initial` is the vessel's state at t = 0 and
/// `initial_yaw` its heading then (rad, counter-clockwise from +x).
pub fn standard_models(
    vessel: &VesselModel,
    initial: &BodyState,
    initial_yaw: f64,
    params: &EngineParams,
) -> Vec<Box<dyn ForceModel>> {
    let mut list: Vec<Box<dyn ForceModel>> = vec![Box::new(HydrostaticsAndWaves::new(
        Vector2::new(initial.position.x, initial.position.y),
        initial_yaw,
        params,
    ))];
    if vessel.excitation == Excitation::ClosedForm {
        list.push(Box::new(ClosedFormExcitation));
    }
    if let Some(h) = &vessel.hydro {
        if vessel.excitation == Excitation::Bem {
            list.push(Box::new(BemExcitation::new(
                Vector2::new(initial.position.x, initial.position.y),
                initial_yaw,
                params,
            )));
        }
        match &h.radiation {
            Radiation::Convolution(irf) => list.push(Box::new(RadiationMemory::new(irf))),
            Radiation::StateSpace(sys) => list.push(Box::new(RadiationStateSpace::new(sys))),
            Radiation::Constant { .. } => list.push(Box::new(ConstantRadiationDamping)),
        }
    }
    list.push(Box::new(Damping));
    list.push(Box::new(AddedMassCorrection::new(vessel)));
    list.push(Box::new(Gyroscopic));
    list
}

/// Hydrostatics (mesh or linear) and Froude–Krylov wave loads. With mesh hydrostatics in
/// waves, the vertical force and the roll and pitch moments come from the pressure on the
/// instantaneous wetted mesh (weakly nonlinear: parametric effects of the waterplane in waves);
/// the horizontal force and yaw moment from the first-order force on the low-frequency pose.
/// Without diffraction the model has no physical drift force, and the nonlinear part's
/// second-order horizontal mean (which points up-wave for a heaving, pitching hull) would
/// drift and turn the body.
#[derive(Debug, Clone)]
pub struct HydrostaticsAndWaves {
    /// The low-frequency pose: where first-order wave loads act.
    lf: LowFrequencyPose,
    /// First-order Froude–Krylov phasors at the low-frequency pose.
    fk1: Option<FirstOrderFk>,
    /// Yaw change after which the phasors are rebuilt, rad.
    rebuild_yaw: f64,
    /// The nonlinear Froude–Krylov evaluator of the vessel's mesh (built on first use).
    fk: Option<crate::forces::froude_krylov::FroudeKrylov>,
    /// What the last still-water clip found wholly under water (the clusters are the
    /// vessel's, shared: `VesselModel::prepared`).
    calm: crate::hydrostatics::clip::WetMemo,
    /// Time between evaluations of the nonlinear wrench, s (`EngineParams::froude_krylov_dt_s`;
    /// `None`: every call).
    nl_interval: Option<f64>,
    /// The last evaluations' part beyond the linear restoring, extrapolated between them.
    nl_rest: Extrapolated,
}

/// The last (up to) three samples of a smooth function of time, and their extrapolation: the
/// vertical force (N) and the roll and pitch moments (N·m, world axes) of the nonlinear
/// Froude–Krylov wrench less the linear restoring at the same pose.
#[derive(Debug, Clone, Copy, Default)]
struct Extrapolated {
    /// Sample times, s, the latest last (of the last `n`).
    t: [f64; 3],
    /// The samples.
    v: [Vector3<f64>; 3],
    /// How many samples are held (0–3).
    n: usize,
}

impl Extrapolated {
    /// Whether a sample is due at `t` (s) for samples every `interval` (s, as the steps give
    /// it: [`crate::engine::interval_in_steps`]) taken at steps of `dt` (s): none yet, or the
    /// latest an interval ago (less half a step, for round-off in the times).
    fn due(&self, t: f64, interval: f64, dt: f64) -> bool {
        self.n == 0 || t >= self.t[2] + interval - 0.5 * dt || t < self.t[2]
    }

    /// Adds a sample at `t` (s; later than the held ones: earlier ones are dropped).
    fn push(&mut self, t: f64, v: Vector3<f64>) {
        if self.n > 0 && t <= self.t[2] {
            self.n = 0;
        }
        self.t = [self.t[1], self.t[2], t];
        self.v = [self.v[1], self.v[2], v];
        self.n = (self.n + 1).min(3);
    }

    /// The polynomial through the held samples (constant, line or parabola) at `t` (s).
    fn at(&self, t: f64) -> Vector3<f64> {
        let [t0, t1, t2] = self.t;
        let [v0, v1, v2] = self.v;
        match self.n {
            0 => Vector3::zeros(),
            1 => v2,
            2 => v2 + (v2 - v1) * ((t - t2) / (t2 - t1)),
            _ => {
                let l0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2));
                let l1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2));
                let l2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
                v0 * l0 + v1 * l1 + v2 * l2
            }
        }
    }
}

/// The slow (low-frequency) horizontal position and yaw of a body: a first-order low-pass
/// filter of its motion, which first-order wave loads follow (wave-frequency motions are
/// filtered out, slow drift and turning followed).
#[derive(Debug, Clone, Copy)]
pub struct LowFrequencyPose {
    /// Horizontal position of the CG, m.
    pub xy: Vector2<f64>,
    /// Yaw (unwrapped), rad.
    pub yaw: f64,
    /// Time constant, s.
    pub time: f64,
}

impl LowFrequencyPose {
    /// Follows the body's state over one step of `dt` (s).
    pub fn update(&mut self, s: &BodyState, dt: f64) {
        let a = (dt / self.time).min(1.0);
        self.xy += a * (Vector2::new(s.position.x, s.position.y) - self.xy);
        let yaw = heading_angle(&s.rotation);
        let d = (yaw - self.yaw + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        self.yaw += a * d;
    }
}

impl HydrostaticsAndWaves {
    /// The model for a vessel starting at the horizontal position `xy` (m) with heading `yaw`
    /// (rad).
    pub fn new(xy: Vector2<f64>, yaw: f64, params: &EngineParams) -> Self {
        HydrostaticsAndWaves {
            lf: LowFrequencyPose {
                xy,
                yaw,
                time: params.low_frequency_time_s,
            },
            fk1: None,
            rebuild_yaw: params.fk_rebuild_yaw(),
            fk: None,
            calm: Default::default(),
            nl_interval: params.froude_krylov_dt_s,
            nl_rest: Extrapolated::default(),
        }
    }

    /// The reference pose of first-order wave loads: the equilibrium heave, heel and trim at
    /// the low-frequency horizontal position and yaw, at rest.
    fn reference_state(&self, m: &VesselModel) -> BodyState {
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.lf.yaw);
        BodyState {
            position: Vector3::new(self.lf.xy.x, self.lf.xy.y, m.z_eq),
            rotation: yaw * m.tilt_eq,
            linvel: Vector3::zeros(),
            angvel: Vector3::zeros(),
        }
    }

    /// Rebuilds the first-order phasors when there are waves and none yet, or when the
    /// low-frequency yaw has turned by more than the rebuild angle.
    fn refresh(&mut self, m: &VesselModel, sea: &Sea, rho: f64, g: f64) {
        if sea.components.is_empty() || m.excitation != Excitation::FroudeKrylov {
            return;
        }
        let stale = self.fk1.as_ref().is_none_or(|fk| {
            (fk.yaw - self.lf.yaw).abs() > self.rebuild_yaw
                || fk.amplitudes.len() != sea.components.len()
        });
        if stale {
            let r = self.reference_state(m);
            let mut fk = FirstOrderFk::new(&m.mesh, &r, sea, rho, g);
            fk.yaw = self.lf.yaw; // the filter's unwrapped yaw, so that turning through ±π is smooth
            self.fk1 = Some(fk);
        }
    }
}

impl ForceModel for HydrostaticsAndWaves {
    fn name(&self) -> &str {
        "hydrostatics and waves"
    }

    fn sea_changed(&mut self) {
        self.fk1 = None;
        self.fk = None;
        self.nl_rest = Extrapolated::default();
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let m = cx.vessel;
        let (rho, g, sea, t) = (cx.rho, cx.g, cx.sea, cx.t);
        self.refresh(m, sea, rho, g);
        let s = *cx.state;
        let wave = !sea.components.is_empty();
        let reference = self.reference_state(m);
        let (fk1, lf_xy) = (&self.fk1, self.lf.xy);
        let first_order = || match fk1 {
            Some(fk) => fk.wrench(sea, t, &lf_xy),
            None => froude_krylov_linear(&m.mesh, &reference, sea, t, rho, g),
        };
        match (m.hydrostatics, m.excitation, wave) {
            (Hydrostatics::Mesh, Excitation::FroudeKrylov, true) => {
                let restoring = |s: &BodyState| {
                    let l = linear_restoring(
                        s,
                        &m.restoring,
                        m.mass * g,
                        m.heading,
                        &m.tilt_eq,
                        m.z_eq,
                    );
                    Vector3::new(l.force.z, l.torque.x, l.torque.y)
                };
                let lin = first_order();
                let interval = self
                    .nl_interval
                    .map(|d| crate::engine::interval_in_steps(d, cx.dt));
                if let Some(interval) = interval
                    && !self.nl_rest.due(t, interval, cx.dt)
                {
                    // Between evaluations: the linear restoring at this pose (the hull's own
                    // stiff feedback, undelayed) plus the rest, extrapolated.
                    let v = restoring(&s) + self.nl_rest.at(t);
                    return Wrench {
                        force: Vector3::new(lin.force.x, lin.force.y, v.x),
                        torque: Vector3::new(v.y, v.z, lin.torque.z),
                    };
                }
                let fk = match &mut self.fk {
                    Some(fk) if fk.fits(&m.mesh) => fk,
                    slot => {
                        let geo = m.prepared.fk_geometry(&m.mesh);
                        let fk = if geo.fits(&m.mesh) {
                            crate::forces::froude_krylov::FroudeKrylov::with_geometry(geo)
                        } else {
                            crate::forces::froude_krylov::FroudeKrylov::new(&m.mesh)
                        };
                        slot.insert(fk)
                    }
                };
                let mut rest = |t: f64| {
                    let nl = fk.wrench(&m.mesh, &s, sea, t, rho, g);
                    (
                        nl,
                        Vector3::new(nl.force.z, nl.torque.x, nl.torque.y) - restoring(&s),
                    )
                };
                let nl = match interval {
                    None => fk.wrench(&m.mesh, &s, sea, t, rho, g),
                    Some(interval) => {
                        if self.nl_rest.n == 0 {
                            // The first evaluation: two more an interval and two before, at
                            // the same pose, so that the extrapolation starts as a parabola.
                            for back in [2.0, 1.0] {
                                let (_, r) = rest(t - back * interval);
                                self.nl_rest.push(t - back * interval, r);
                            }
                        }
                        let (nl, r) = rest(t);
                        self.nl_rest.push(t, r);
                        nl
                    }
                };
                Wrench {
                    force: Vector3::new(lin.force.x, lin.force.y, nl.force.z),
                    torque: Vector3::new(nl.torque.x, nl.torque.y, lin.torque.z),
                }
            }
            (Hydrostatics::Mesh, _, _) => {
                let index = m.prepared.clip_index(&m.mesh);
                calm_hydrostatics_memo(index, &mut self.calm, &m.mesh, &s, rho, g)
            }
            (Hydrostatics::Linear | Hydrostatics::Bem, excitation, wave) => {
                let r =
                    linear_restoring(&s, &m.restoring, m.mass * g, m.heading, &m.tilt_eq, m.z_eq);
                if excitation == Excitation::FroudeKrylov && wave {
                    r + first_order()
                } else {
                    r
                }
            }
        }
    }

    /// Follows the body's slow motion.
    fn after_step(&mut self, cx: &ForceContext) {
        self.lf.update(cx.state, cx.dt);
    }
}

/// The closed-form excitation: the force that makes the engine's linear model reproduce
/// Jensen's complex amplitudes in the scene's regular wave.
#[derive(Debug, Clone, Copy, Default)]
pub struct ClosedFormExcitation;

impl ForceModel for ClosedFormExcitation {
    fn name(&self) -> &str {
        "closed-form excitation"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let w = cx.vessel.closed_form_wrench(cx.t, &cx.state.rotation);
        let r = cx.sea.ramp(cx.t);
        Wrench {
            force: w.force * r,
            torque: w.torque * r,
        }
    }
}

/// Linear and quadratic damping per DOF, in the heading frame, at the step's velocities.
#[derive(Debug, Clone, Copy, Default)]
pub struct Damping;

impl ForceModel for Damping {
    fn name(&self) -> &str {
        "damping"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        damping(cx.state, &cx.vessel.damping, &cx.vessel.quadratic_damping)
    }
}

/// The part of the added mass rapier cannot hold, applied explicitly from the previous
/// step's acceleration, in the heading frame (horizontal axes that follow the yaw, so that
/// heave acceleration of a heeled hull never feeds a sway force): −ΔA a with
/// ΔA = A − blockdiag(A33 I, A_rot), A33 being in the body's scalar mass and A_rot in its
/// inertia (see the `sim` module). Without couplings this is −(A_jj − A33) a_j in surge and
/// sway; a BEM database adds the couplings (surge–pitch, sway–roll, …), which need the
/// angular acceleration too.
#[derive(Debug, Clone, Copy)]
pub struct AddedMassCorrection {
    /// Heave added mass A33, kg (the part already in the body's mass).
    a_iso: f64,
    /// ΔA, heading frame, when it has more than the surge and sway diagonal.
    coupled: Option<Matrix6<f64>>,
    /// Velocity at the end of the previous step, m/s.
    prev_linvel: Vector3<f64>,
    /// Angular velocity at the end of the previous step, rad/s.
    prev_angvel: Vector3<f64>,
    /// Acceleration over the previous step, m/s².
    accel: Vector3<f64>,
    /// Angular acceleration over the previous step, rad/s².
    ang_accel: Vector3<f64>,
}

/// ΔA = A − blockdiag(A33 I, A_rot) of a vessel (what the explicit correction applies).
pub fn explicit_added_mass(vessel: &VesselModel) -> Matrix6<f64> {
    let a = &vessel.added_mass_matrix;
    let mut d = *a;
    for k in 0..3 {
        d[(k, k)] -= a[(2, 2)];
    }
    d.fixed_view_mut::<3, 3>(3, 3).fill(0.0);
    d
}

impl AddedMassCorrection {
    /// The correction for a vessel, starting at rest.
    pub fn new(vessel: &VesselModel) -> Self {
        let d = explicit_added_mass(vessel);
        let only_diagonal = (0..6).all(|i| (0..6).all(|j| d[(i, j)] == 0.0 || (i == j && i < 2)));
        AddedMassCorrection {
            a_iso: vessel.added_mass[2],
            coupled: (!only_diagonal).then_some(d),
            prev_linvel: Vector3::zeros(),
            prev_angvel: Vector3::zeros(),
            accel: Vector3::zeros(),
            ang_accel: Vector3::zeros(),
        }
    }
}

impl ForceModel for AddedMassCorrection {
    fn name(&self) -> &str {
        "added-mass correction"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let m = cx.vessel;
        let h = heading_frame(&cx.state.rotation);
        let a_h = h.inverse() * self.accel;
        if let Some(d) = &self.coupled {
            let al_h = h.inverse() * self.ang_accel;
            let acc = Vector6::new(a_h.x, a_h.y, a_h.z, al_h.x, al_h.y, al_h.z);
            let f = -(d * acc);
            return Wrench {
                force: h * Vector3::new(f[0], f[1], f[2]),
                torque: h * Vector3::new(f[3], f[4], f[5]),
            };
        }
        let corr = Vector3::new(
            -(m.added_mass[0] - self.a_iso) * a_h.x,
            -(m.added_mass[1] - self.a_iso) * a_h.y,
            0.0,
        );
        Wrench {
            force: h * corr,
            torque: Vector3::zeros(),
        }
    }

    fn after_step(&mut self, cx: &ForceContext) {
        self.accel = (cx.state.linvel - self.prev_linvel) / cx.dt;
        self.prev_linvel = cx.state.linvel;
        self.ang_accel = (cx.state.angvel - self.prev_angvel) / cx.dt;
        self.prev_angvel = cx.state.angvel;
    }
}

/// Velocities of a body in its heading frame: (v, ω) as one 6-vector.
fn heading_velocity(s: &BodyState) -> Vector6<f64> {
    let h = heading_frame(&s.rotation).inverse();
    let (v, w) = (h * s.linvel, h * s.angvel);
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// A 6-vector of heading-frame force and moment as a world wrench.
fn heading_wrench(s: &BodyState, f: &Vector6<f64>) -> Wrench {
    let h = heading_frame(&s.rotation);
    Wrench {
        force: h * Vector3::new(f[0], f[1], f[2]),
        torque: h * Vector3::new(f[3], f[4], f[5]),
    }
}

/// The radiation memory of the Cummins equation, −∫₀ᵗ K(t − τ) ẋ(τ) dτ, by the trapezoidal
/// rule over the velocity history (heading frame) sampled at the engine's step; the body
/// was at rest before t = 0. Each DOF pair's weighted kernel and each DOF's history are
/// contiguous (the history is a doubled ring, newest first), so a step is one dot product per
/// pair.
#[derive(Debug, Clone)]
pub struct RadiationMemory {
    /// Per pair: (influenced, radiating, 0.5 K(0) Δt, [w_m K(m Δt) Δt for m = 1 … N]).
    kernels: Vec<(usize, usize, f64, Vec<f64>)>,
    /// Per DOF, the past velocities newest first from `pos`, stored twice (length 2N).
    history: [Vec<f64>; 6],
    pos: usize,
    /// The velocity of the current step's start (pushed after the step).
    current: Vector6<f64>,
}

impl RadiationMemory {
    /// A memory for sampled impulse responses.
    pub fn new(irf: &crate::bem::irf::Irf) -> Self {
        let n = irf.k.len().saturating_sub(1).max(1);
        let kernels = irf
            .pairs
            .iter()
            .map(|&(i, j)| {
                let w: Vec<f64> = (1..=n)
                    .map(|m| {
                        let k = irf.k.get(m).map_or(0.0, |k| k[(i, j)]);
                        let trap = if m == n { 0.5 } else { 1.0 };
                        trap * k * irf.dt
                    })
                    .collect();
                (i, j, 0.5 * irf.k[0][(i, j)] * irf.dt, w)
            })
            .collect();
        RadiationMemory {
            kernels,
            history: std::array::from_fn(|_| vec![0.0; 2 * n]),
            pos: 0,
            current: Vector6::zeros(),
        }
    }
}

impl ForceModel for RadiationMemory {
    fn name(&self) -> &str {
        "radiation memory"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let v0 = heading_velocity(cx.state);
        self.current = v0;
        let mut f = Vector6::zeros();
        for (i, j, k0, w) in &self.kernels {
            let h = &self.history[*j][self.pos..self.pos + w.len()];
            let past: f64 = w.iter().zip(h).map(|(a, b)| a * b).sum();
            f[*i] -= k0 * v0[*j] + past;
        }
        heading_wrench(cx.state, &f)
    }

    fn after_step(&mut self, _cx: &ForceContext) {
        let n = self.history[0].len() / 2;
        self.pos = (self.pos + n - 1) % n;
        for (j, h) in self.history.iter_mut().enumerate() {
            h[self.pos] = self.current[j];
            h[self.pos + n] = self.current[j];
        }
    }
}

/// The radiation force of a fitted state-space system (see [`crate::bem::state_space`]):
/// O(modes) per step.
#[derive(Debug, Clone)]
pub struct RadiationStateSpace {
    /// Per pair and mode: (i, j, residue, e^{λΔt}, φ₁, φ₂, state).
    modes: Vec<SsMode>,
    /// The velocity at the previous step's start.
    prev: Vector6<f64>,
    /// The velocity at the current step's start.
    current: Vector6<f64>,
}

#[derive(Debug, Clone, Copy)]
struct SsMode {
    i: usize,
    j: usize,
    c: nalgebra::Complex<f64>,
    e: nalgebra::Complex<f64>,
    phi1: nalgebra::Complex<f64>,
    phi2: nalgebra::Complex<f64>,
    s: nalgebra::Complex<f64>,
}

impl RadiationStateSpace {
    /// The model of a fitted system, at rest.
    pub fn new(sys: &crate::bem::state_space::RadiationSystem) -> Self {
        let mut modes = Vec::new();
        for p in &sys.pairs {
            for (l, c) in p.poles.iter().zip(&p.residues) {
                let (e, phi1, phi2) = crate::bem::state_space::mode_step(*l, sys.dt);
                modes.push(SsMode {
                    i: p.i,
                    j: p.j,
                    c: *c,
                    e,
                    phi1,
                    phi2,
                    s: nalgebra::Complex::new(0.0, 0.0),
                });
            }
        }
        RadiationStateSpace {
            modes,
            prev: Vector6::zeros(),
            current: Vector6::zeros(),
        }
    }
}

impl ForceModel for RadiationStateSpace {
    fn name(&self) -> &str {
        "radiation state space"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let v = heading_velocity(cx.state);
        self.current = v;
        let mut f = Vector6::zeros();
        for m in &self.modes {
            // The state at this step's start, with the velocity linear over the last step.
            let s = m.e * m.s + m.phi1 * self.prev[m.j] + m.phi2 * v[m.j];
            f[m.i] -= (m.c * s).re;
        }
        heading_wrench(cx.state, &f)
    }

    fn after_step(&mut self, _cx: &ForceContext) {
        let (prev, v) = (self.prev, self.current);
        for m in &mut self.modes {
            m.s = m.e * m.s + m.phi1 * prev[m.j] + m.phi2 * v[m.j];
        }
        self.prev = v;
    }
}

/// Radiation damping B(ω) at one frequency, −B ẋ in the heading frame (the constant model).
#[derive(Debug, Clone, Copy, Default)]
pub struct ConstantRadiationDamping;

impl ForceModel for ConstantRadiationDamping {
    fn name(&self) -> &str {
        "radiation damping at one frequency"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let Some(h) = &cx.vessel.hydro else {
            return Wrench::default();
        };
        let Radiation::Constant { damping, .. } = &h.radiation else {
            return Wrench::default();
        };
        let f = -(**damping * heading_velocity(cx.state));
        heading_wrench(cx.state, &f)
    }
}

/// The wave excitation of a BEM database: for every wave component, X(ω, β − ψ) at its
/// frequency and its heading relative to the vessel, phase-referenced to the wave at the
/// database's origin; both follow the vessel's low-frequency pose (position and yaw ψ), and
/// the interpolated X are rebuilt when ψ turns by the rebuild angle.
#[derive(Debug, Clone)]
pub struct BemExcitation {
    lf: LowFrequencyPose,
    rebuild_yaw: f64,
    /// (yaw they were built at, X per component about the CG, heading-frame axes).
    cache: Option<(f64, Vec<crate::bem::Excitation6>)>,
}

impl BemExcitation {
    /// The model for a vessel starting at `xy` (m) with heading `yaw` (rad).
    pub fn new(xy: Vector2<f64>, yaw: f64, params: &EngineParams) -> Self {
        BemExcitation {
            lf: LowFrequencyPose {
                xy,
                yaw,
                time: params.low_frequency_time_s,
            },
            rebuild_yaw: params.fk_rebuild_yaw(),
            cache: None,
        }
    }
}

impl ForceModel for BemExcitation {
    fn name(&self) -> &str {
        "BEM excitation"
    }

    fn sea_changed(&mut self) {
        self.cache = None;
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let Some(h) = &cx.vessel.hydro else {
            return Wrench::default();
        };
        let yaw = self.lf.yaw;
        let stale = self.cache.as_ref().is_none_or(|(y, x)| {
            (y - yaw).abs() > self.rebuild_yaw || x.len() != cx.sea.components.len()
        });
        if stale {
            let x = cx
                .sea
                .components
                .iter()
                .map(|w| {
                    let beta = w.heading - yaw;
                    h.db.excitation_at(w.omega, beta)
                        .unwrap_or([nalgebra::Complex::new(0.0, 0.0); 6])
                })
                .collect();
            self.cache = Some((yaw, x));
        }
        let (_, xs) = self.cache.as_ref().expect("built above");
        // The database origin's horizontal position at the low-frequency pose.
        let d = h.origin_ship - cx.vessel.cg_ship;
        let (sy, cy) = yaw.sin_cos();
        let o = self.lf.xy + Vector2::new(cy * d.x - sy * d.y, sy * d.x + cy * d.y);
        let mut f = Vector6::zeros();
        for (w, x) in cx.sea.components.iter().zip(xs) {
            let th = w.theta(o.x, o.y, cx.t);
            let (s, c) = th.sin_cos();
            for k in 0..6 {
                f[k] += w.amplitude * (x[k].re * c - x[k].im * s);
            }
        }
        let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let r = cx.sea.ramp(cx.t);
        Wrench {
            force: q * Vector3::new(f[0], f[1], f[2]) * r,
            torque: q * Vector3::new(f[3], f[4], f[5]) * r,
        }
    }

    fn after_step(&mut self, cx: &ForceContext) {
        self.lf.update(cx.state, cx.dt);
    }
}

/// The gyroscopic torque −ω × (I + A_rot) ω, explicit (rapier's own per-substep gyroscopic
/// correction is switched off: measured, it added energy to free roll and pitch decays, 0.7 %
/// over 20 periods at dt = 0.0025 s). The torque is perpendicular to ω, so it does no work.
#[derive(Debug, Clone, Copy, Default)]
pub struct Gyroscopic;

impl ForceModel for Gyroscopic {
    fn name(&self) -> &str {
        "gyroscopic"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let m = cx.vessel;
        let r = cx.state.rotation.to_rotation_matrix();
        let om_b = r.inverse() * cx.state.angvel;
        let i_b = m.inertia
            + Matrix3::from_diagonal(&Vector3::new(
                m.added_mass[3],
                m.added_mass[4],
                m.added_mass[5],
            ));
        Wrench {
            force: Vector3::zeros(),
            torque: -(r * om_b.cross(&(i_b * om_b))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extrapolation_is_exact_for_a_parabola_and_within_its_bound_for_a_wave() {
        // A parabola through any three samples is itself: exact to round-off (1e-9 of values
        // of order 10), ahead of the samples and between them.
        let f = |t: f64| Vector3::new(3.0 * t * t - 2.0 * t + 1.0, -t * t, 5.0 * t);
        let mut e = Extrapolated::default();
        for t in [0.1, 0.15, 0.2] {
            e.push(t, f(t));
        }
        for t in [0.2, 0.21, 0.24, 0.12] {
            assert!((e.at(t) - f(t)).norm() < 1e-9, "{t}");
        }
        // A wave cos(ω t) sampled every Δ: ahead by up to Δ the parabola is off by at most
        // (ω Δ)³ (the remainder term's bound), and by more than a tenth of it (the bound is
        // what it says: tight within ten).
        for omega_dt in [0.02, 0.1, 0.2] {
            let (omega, d) = (0.7, omega_dt / 0.7);
            let mut worst: f64 = 0.0;
            for k in 0..200 {
                let t0 = 0.37 * k as f64;
                let mut e = Extrapolated::default();
                for j in 0..3 {
                    let t = t0 + j as f64 * d;
                    e.push(t, Vector3::new((omega * t).cos(), 0.0, 0.0));
                }
                for q in 0..10 {
                    let t = t0 + 2.0 * d + q as f64 * d / 10.0;
                    worst = worst.max((e.at(t).x - (omega * t).cos()).abs());
                }
            }
            let bound = omega_dt.powi(3);
            assert!(
                worst <= bound && worst > 0.1 * bound,
                "{omega_dt}: {worst} vs {bound}"
            );
        }
        // Fewer samples: held, then a line; a sample earlier than the latest starts afresh.
        let mut e = Extrapolated::default();
        assert_eq!(e.at(1.0), Vector3::zeros());
        e.push(1.0, Vector3::new(2.0, 0.0, 0.0));
        assert_eq!(e.at(1.5).x, 2.0);
        e.push(2.0, Vector3::new(4.0, 0.0, 0.0));
        assert!((e.at(2.5).x - 5.0).abs() < 1e-12);
        assert!(!e.due(2.5, 1.0, 0.01) && e.due(2.995, 1.0, 0.01) && e.due(1.5, 1.0, 0.01));
        e.push(1.5, Vector3::new(7.0, 0.0, 0.0));
        assert_eq!((e.n, e.at(9.0).x), (1, 7.0));
    }
}
