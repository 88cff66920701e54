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

use nalgebra::{Matrix3, UnitQuaternion, Vector2, Vector3};

use crate::engine::EngineParams;
use crate::forces::{
    BodyState, FirstOrderFk, Wrench, calm_hydrostatics, damping, froude_krylov,
    froude_krylov_linear, heading_angle, heading_frame, linear_restoring,
};
use crate::vessel::{Excitation, Hydrostatics, VesselModel};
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
    /// Low-frequency horizontal position, m: where first-order wave loads act.
    lf_xy: Vector2<f64>,
    /// Low-frequency yaw (unwrapped), rad.
    lf_yaw: f64,
    /// First-order Froude–Krylov phasors at the low-frequency pose.
    fk1: Option<FirstOrderFk>,
    /// Time constant of the low-frequency filter, s.
    lf_time: f64,
    /// Yaw change after which the phasors are rebuilt, rad.
    rebuild_yaw: f64,
}

impl HydrostaticsAndWaves {
    /// The model for a vessel starting at the horizontal position `xy` (m) with heading `yaw`
    /// (rad).
    pub fn new(xy: Vector2<f64>, yaw: f64, params: &EngineParams) -> Self {
        HydrostaticsAndWaves {
            lf_xy: xy,
            lf_yaw: yaw,
            fk1: None,
            lf_time: params.low_frequency_time_s,
            rebuild_yaw: params.fk_rebuild_yaw(),
        }
    }

    /// The reference pose of first-order wave loads: the equilibrium heave, heel and trim at
    /// the low-frequency horizontal position and yaw, at rest.
    fn reference_state(&self, m: &VesselModel) -> BodyState {
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.lf_yaw);
        BodyState {
            position: Vector3::new(self.lf_xy.x, self.lf_xy.y, m.z_eq),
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
            (fk.yaw - self.lf_yaw).abs() > self.rebuild_yaw
                || fk.amplitudes.len() != sea.components.len()
        });
        if stale {
            let r = self.reference_state(m);
            let mut fk = FirstOrderFk::new(&m.mesh, &r, sea, rho, g);
            fk.yaw = self.lf_yaw; // the filter's unwrapped yaw, so that turning through ±π is smooth
            self.fk1 = Some(fk);
        }
    }
}

impl ForceModel for HydrostaticsAndWaves {
    fn name(&self) -> &str {
        "hydrostatics and waves"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let m = cx.vessel;
        let (rho, g, sea, t) = (cx.rho, cx.g, cx.sea, cx.t);
        self.refresh(m, sea, rho, g);
        let s = *cx.state;
        let wave = !sea.components.is_empty();
        let first_order = || match &self.fk1 {
            Some(fk) => fk.wrench(sea, t, &self.lf_xy),
            None => froude_krylov_linear(&m.mesh, &self.reference_state(m), sea, t, rho, g),
        };
        match (m.hydrostatics, m.excitation, wave) {
            (Hydrostatics::Mesh, Excitation::FroudeKrylov, true) => {
                let nl = froude_krylov(&m.mesh, &s, sea, t, rho, g);
                let lin = first_order();
                Wrench {
                    force: Vector3::new(lin.force.x, lin.force.y, nl.force.z),
                    torque: Vector3::new(nl.torque.x, nl.torque.y, lin.torque.z),
                }
            }
            (Hydrostatics::Mesh, _, _) => calm_hydrostatics(&m.mesh, &s, rho, g),
            (Hydrostatics::Linear, excitation, wave) => {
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

    /// Follows the body's slow motion: a first-order low-pass filter of position and yaw.
    fn after_step(&mut self, cx: &ForceContext) {
        let s = cx.state;
        let a = (cx.dt / self.lf_time).min(1.0);
        self.lf_xy += a * (Vector2::new(s.position.x, s.position.y) - self.lf_xy);
        let yaw = heading_angle(&s.rotation);
        let d = (yaw - self.lf_yaw + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        self.lf_yaw += a * d;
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
        cx.vessel.closed_form_wrench(cx.t)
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

/// The explicit surge/sway added-mass correction −(A_jj − A33) a_j, in the heading frame
/// (horizontal axes that follow the yaw, so that heave acceleration of a heeled hull never
/// feeds a sway force), from the previous step's acceleration. (The heave added mass is in the
/// body's mass; see the `sim` module.)
#[derive(Debug, Clone, Copy)]
pub struct AddedMassCorrection {
    /// Heave added mass A33, kg (the part already in the body's mass).
    a_iso: f64,
    /// Velocity at the end of the previous step, m/s.
    prev_linvel: Vector3<f64>,
    /// Acceleration over the previous step, m/s².
    accel: Vector3<f64>,
}

impl AddedMassCorrection {
    /// The correction for a vessel, starting at rest.
    pub fn new(vessel: &VesselModel) -> Self {
        AddedMassCorrection {
            a_iso: vessel.added_mass[2],
            prev_linvel: Vector3::zeros(),
            accel: Vector3::zeros(),
        }
    }
}

impl ForceModel for AddedMassCorrection {
    fn name(&self) -> &str {
        "surge and sway added mass"
    }

    fn wrench(&mut self, cx: &ForceContext) -> Wrench {
        let m = cx.vessel;
        let h = heading_frame(&cx.state.rotation);
        let a_h = h.inverse() * self.accel;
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
