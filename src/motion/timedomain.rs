//! Time-domain closed-form motion, the paper's Eq. (1) with the phases of the complex responses
//! (model book §5.8 (corrected form)): η_j(t) = Re{H_j e^{iϑ(t)}}, ϑ(t) = ω t − k·dist(t) − φ₀, where dist is
//! the signed distance of the ship's CG along the wave's direction, so that every ship, at any
//! position and heading, moves in phase with the wave elevation at its own CG. A ship advancing
//! at speed U changes dist with time, which gives the encounter frequency in the earth frame.

use nalgebra::{Complex, Vector2};

use super::jensen::Response;
use crate::waves::RegularWave;

/// One ship's closed-form motion in one regular wave (earth frame).
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedFormMotion {
    /// The wave.
    pub wave: RegularWave,
    /// The ship's responses to it (per the wave's amplitude).
    pub response: Response,
    /// Position of the ship's CG at t = 0 in the world (x, y), m.
    pub position: Vector2<f64>,
    /// Heading of the ship, rad (counter-clockwise from +x).
    pub heading: f64,
    /// Speed along the heading, m/s.
    pub speed: f64,
}

/// Heave (m), roll (rad, port up) and pitch (rad, bow down) with their first two derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotionState {
    /// [heave, roll, pitch].
    pub value: [f64; 3],
    /// Time derivatives.
    pub rate: [f64; 3],
    /// Second time derivatives.
    pub accel: [f64; 3],
}

impl ClosedFormMotion {
    /// World position of the CG at time t, m.
    pub fn position_at(&self, t: f64) -> Vector2<f64> {
        self.position + Vector2::new(self.heading.cos(), self.heading.sin()) * self.speed * t
    }

    /// Phase of the wave at the CG, ϑ(t), and its rate dϑ/dt (the encounter frequency).
    pub fn phase(&self, t: f64) -> (f64, f64) {
        let p = self.position_at(t);
        let th = self.wave.theta(p.x, p.y, t);
        let rate =
            self.wave.omega - self.wave.k * self.speed * (self.wave.heading - self.heading).cos();
        (th, rate)
    }

    /// Heave, roll and pitch at time t and their derivatives.
    pub fn at(&self, t: f64) -> MotionState {
        let (th, we) = self.phase(t);
        let e = Complex::from_polar(1.0, th);
        let mut s = MotionState::default();
        for (j, h) in [self.response.heave, self.response.roll, self.response.pitch]
            .iter()
            .enumerate()
        {
            let z = h * e;
            s.value[j] = z.re;
            s.rate[j] = (z * Complex::new(0.0, we)).re;
            s.accel[j] = -we * we * z.re;
        }
        s
    }
}
