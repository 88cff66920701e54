//! Spherical pendulum with a moving pivot (model book §7, with the corrected fore-aft equation:
//! the φ̇x² term, where Vessel.js has φx², bug 26).
//!
//! Coordinates: two world-frame angles (φx, φy); the load sits at
//! r = p + ℓ (−sin φy, sin φx cos φy, −cos φx cos φy) below the pivot p(t). The pivot enters
//! through its acceleration a = (ẍ, ÿ, z̈) only:
//! φ̈x = [2ℓ φ̇x φ̇y sin φy − (g + z̈) sin φx − ÿ cos φx] / (ℓ cos φy),
//! φ̈y = [−½ ℓ φ̇x² sin 2φy − (g + z̈) cos φx sin φy + ẍ cos φy + ÿ sin φx sin φy] / ℓ.
//! State: [φx, φy, φ̇x, φ̇y]. Singular at |φy| = 90°.
//!
//! The pivot may follow a ship's closed-form motion at the A-frame tip: rigid-body kinematics
//! a_P = a_G + α × r + ω × (ω × r) with the second derivatives of the same sinusoids (bug 27).

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::dopri::{Options, Solution, integrate};
use super::timedomain::ClosedFormMotion;
use crate::error::Result;

/// A pivot whose world acceleration is known at any time.
pub trait Pivot {
    /// Pivot acceleration in the world frame at t, m/s².
    fn acceleration(&self, t: f64) -> Vector3<f64>;
}

/// A pivot at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedPivot;

impl Pivot for FixedPivot {
    fn acceleration(&self, _t: f64) -> Vector3<f64> {
        Vector3::zeros()
    }
}

/// A pivot fixed to a ship moving with its closed-form heave, roll and pitch.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipPivot {
    /// The ship's motion.
    pub motion: ClosedFormMotion,
    /// Pivot relative to the ship's CG in ship axes, m.
    pub lever: Vector3<f64>,
}

impl ShipPivot {
    /// Pivot position relative to the CG's mean position, world frame, m.
    pub fn offset(&self, t: f64) -> Vector3<f64> {
        let s = self.motion.at(t);
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), self.motion.heading)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), s.value[2])
            * Rotation3::from_axis_angle(&Vector3::x_axis(), s.value[1]);
        Vector3::new(0.0, 0.0, s.value[0]) + r * self.lever
    }
}

impl Pivot for ShipPivot {
    fn acceleration(&self, t: f64) -> Vector3<f64> {
        let s = self.motion.at(t);
        let yaw = Rotation3::from_axis_angle(&Vector3::z_axis(), self.motion.heading);
        let rot: Matrix3<f64> = (Rotation3::from_axis_angle(&Vector3::y_axis(), s.value[2])
            * Rotation3::from_axis_angle(&Vector3::x_axis(), s.value[1]))
        .into_inner();
        // In the ship's heading frame: small-angle angular velocity and acceleration.
        let r = rot * self.lever;
        let omega = Vector3::new(s.rate[1], s.rate[2], 0.0);
        let alpha = Vector3::new(s.accel[1], s.accel[2], 0.0);
        let a =
            Vector3::new(0.0, 0.0, s.accel[0]) + alpha.cross(&r) + omega.cross(&omega.cross(&r));
        yaw * a
    }
}

/// Right-hand side of the pendulum equations.
pub fn rhs(length: f64, g: f64, a: &Vector3<f64>, y: &[f64; 4]) -> [f64; 4] {
    let [px, py, dx, dy] = *y;
    let (sx, cx) = px.sin_cos();
    let (sy, cy) = py.sin_cos();
    let ge = g + a.z;
    let ddx = (2.0 * length * dx * dy * sy - ge * sx - a.y * cx) / (length * cy);
    let ddy =
        (-0.5 * length * dx * dx * (2.0 * py).sin() - ge * cx * sy + a.x * cy + a.y * sx * sy)
            / length;
    [dx, dy, ddx, ddy]
}

/// Specific energy of the pendulum about a fixed pivot, J/kg.
pub fn energy(length: f64, g: f64, y: &[f64; 4]) -> f64 {
    let [px, py, dx, dy] = *y;
    0.5 * length * length * (py.cos().powi(2) * dx * dx + dy * dy)
        - g * length * px.cos() * py.cos()
}

/// Swing angle from the vertical, rad.
pub fn swing(y: &[f64; 4]) -> f64 {
    (y[0].cos() * y[1].cos()).clamp(-1.0, 1.0).acos()
}

/// Load position relative to the pivot, world frame, m.
pub fn load_offset(length: f64, y: &[f64; 4]) -> Vector3<f64> {
    let (px, py) = (y[0], y[1]);
    length * Vector3::new(-py.sin(), px.sin() * py.cos(), -px.cos() * py.cos())
}

/// Integrates the pendulum of cable length `length` (m) on `pivot` from t0 to t1.
pub fn simulate<P: Pivot>(
    pivot: &P,
    length: f64,
    g: f64,
    y0: [f64; 4],
    t0: f64,
    t1: f64,
    opts: &Options,
) -> Result<Solution<4>> {
    integrate(
        |t, y| rhs(length, g, &pivot.acceleration(t), y),
        t0,
        t1,
        y0,
        opts,
    )
}
