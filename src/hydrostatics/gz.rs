//! The GZ curve: righting arm against heel at constant displacement with free trim, from the
//! clipped hull mesh; with the angle of maximum GZ, the angle of vanishing stability and the
//! areas under the curve (dynamic stability) to 30° and 40°.
//!
//! Heel is applied towards the side G lies on (starboard when TCG ≤ 0), the conservative side;
//! GZ is positive when the buoyancy moment about G rights the ship.

use nalgebra::Vector3;

use super::clip::Clipper;
use super::equilibrium::{levers, offset_through};
use crate::error::{Error, Result};
use crate::hull::HullMesh;

/// One point of the GZ curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GzPoint {
    /// Heel angle magnitude, rad.
    pub heel: f64,
    /// Righting arm, m.
    pub gz: f64,
    /// Equilibrium trim angle at that heel, rad (positive bow down).
    pub trim: f64,
}

/// A GZ curve and its stability criteria.
#[derive(Debug, Clone, PartialEq)]
pub struct GzCurve {
    /// Points from 0 to the last angle.
    pub points: Vec<GzPoint>,
    /// `+1` heeling to starboard, `-1` to port.
    pub side: f64,
    /// Maximum GZ, m.
    pub gz_max: f64,
    /// Angle of maximum GZ, rad.
    pub angle_gz_max: f64,
    /// Angle of vanishing stability, rad (None if GZ stays positive to the last angle).
    pub angle_vanishing: Option<f64>,
    /// Area under the curve from 0 to 30°, m·rad (None when the curve ends before 30°).
    pub area_30: Option<f64>,
    /// Area under the curve from 0 to 40° (or to the vanishing angle if smaller), m·rad (None
    /// when the curve ends before that angle).
    pub area_40: Option<f64>,
}

/// Computes GZ at `n` + 1 equally spaced heels from 0 to `max_heel` (rad) for a displaced
/// volume `volume` (m³) and centre of gravity `cog` (ship frame, m).
pub fn gz_curve(
    mesh: &HullMesh,
    cog: &Vector3<f64>,
    volume: f64,
    max_heel: f64,
    n: usize,
) -> Result<GzCurve> {
    let side = if cog.y > 0.0 { -1.0 } else { 1.0 };
    let clipper = Clipper::new(mesh);
    let mut points: Vec<GzPoint> = Vec::with_capacity(n + 1);
    // The previous angles' trims and waterplane offsets (extrapolated for the next guess) and
    // the trim slope of the longitudinal lever (carried from angle to angle: a secant method
    // whose first step already has a good slope).
    let mut offsets: Vec<f64> = Vec::with_capacity(n + 1);
    let mut slope = f64::NAN;
    for k in 0..=n {
        let heel = max_heel * k as f64 / n as f64;
        let phi = side * heel;
        // The next value from the last ones: by a parabola (error O(h³)) where the curve is
        // smooth, by a line where the parabola departs from the line by more than the last
        // change (a kink, e.g. the deck edge entering the water: the line is right again one step
        // after it, and a wild start could reach another trim branch).
        let extrapolate = |v: &dyn Fn(usize) -> f64| match k {
            0 => None,
            1 => Some(v(0)),
            2 => Some(2.0 * v(k - 1) - v(k - 2)),
            _ => {
                let line = 2.0 * v(k - 1) - v(k - 2);
                let parabola = 3.0 * v(k - 1) - 3.0 * v(k - 2) + v(k - 3);
                let last = (v(k - 1) - v(k - 2)).abs();
                Some(if (parabola - line).abs() <= last {
                    parabola
                } else {
                    line
                })
            }
        };
        let mut trim = extrapolate(&|j| points[j].trim).unwrap_or(0.0);
        let d = extrapolate(&|j| offsets[j]).unwrap_or(f64::NAN);
        let no_plane = || {
            Error::Physics(format!(
                "GZ: no waterplane at heel {:.1}°",
                heel.to_degrees()
            ))
        };
        let (mut r, mut d, mut s) =
            levers(&clipper, cog, volume, (phi, trim), d).ok_or_else(no_plane)?;
        let mut ok = false;
        for _ in 0..50 {
            if r.y.abs() < 1e-10 {
                ok = true;
                break;
            }
            if !(slope.is_finite() && slope != 0.0) {
                let eps = 1e-7;
                let g = offset_through(&s.flotation, (phi, trim + eps));
                let (r2, _, _) = levers(&clipper, cog, volume, (phi, trim + eps), g)
                    .ok_or_else(|| Error::Physics("GZ: trim derivative failed".into()))?;
                slope = (r2.y - r.y) / eps;
            }
            let step = (-r.y / slope).clamp(-0.1, 0.1);
            if !step.is_finite() {
                break;
            }
            let g = offset_through(&s.flotation, (phi, trim + step));
            let (r1, d1, s1) =
                levers(&clipper, cog, volume, (phi, trim + step), g).ok_or_else(no_plane)?;
            // The secant through the last two points is the next slope; a step that does not
            // reduce the lever gets a fresh derivative.
            let secant = (r1.y - r.y) / step;
            slope = if r1.y.abs() < r.y.abs() && secant.is_finite() {
                secant
            } else {
                f64::NAN
            };
            trim += step;
            (r, d, s) = (r1, d1, s1);
        }
        if !ok {
            return Err(Error::Physics(format!(
                "GZ: no free-trim equilibrium at heel {:.1}°",
                heel.to_degrees()
            )));
        }
        offsets.push(d);
        points.push(GzPoint {
            heel,
            gz: -side * r.x,
            trim,
        });
    }
    let (mut gz_max, mut angle_gz_max) = (f64::NEG_INFINITY, 0.0);
    for p in &points {
        if p.gz > gz_max {
            gz_max = p.gz;
            angle_gz_max = p.heel;
        }
    }
    let mut angle_vanishing = None;
    for w in points.windows(2) {
        if w[0].heel >= angle_gz_max && w[0].gz > 0.0 && w[1].gz <= 0.0 {
            angle_vanishing =
                Some(w[0].heel + (w[1].heel - w[0].heel) * w[0].gz / (w[0].gz - w[1].gz));
            break;
        }
    }
    // An area to an angle the curve does not reach is not known (it was the area to the last
    // angle); 1e-9 rad is round-off in the last heel.
    let last = points.last().map_or(0.0, |p| p.heel);
    let area_to = |limit: f64| -> Option<f64> {
        if last < limit - 1e-9 {
            return None;
        }
        let mut a = 0.0;
        for w in points.windows(2) {
            let (h0, h1) = (w[0].heel, w[1].heel.min(limit));
            if h1 <= h0 {
                break;
            }
            let g1 = w[0].gz + (w[1].gz - w[0].gz) * (h1 - h0) / (w[1].heel - w[0].heel);
            a += 0.5 * (w[0].gz + g1) * (h1 - h0);
        }
        Some(a)
    };
    let a40_limit = angle_vanishing.map_or(40f64.to_radians(), |v| v.min(40f64.to_radians()));
    Ok(GzCurve {
        area_30: area_to(30f64.to_radians()),
        area_40: area_to(a40_limit),
        points,
        side,
        gz_max,
        angle_gz_max,
        angle_vanishing,
    })
}
