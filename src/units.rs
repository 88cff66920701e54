//! Physical constants and the few unit conversions allowed at the JSON and CLI boundary.

/// One knot in m/s (1852 m per hour).
pub const KNOT: f64 = 1852.0 / 3600.0;

/// Sea-water density used by Vessel.js and keel's defaults, kg/m³.
pub const RHO_SEA: f64 = 1025.0;

/// Gravitational acceleration used by Vessel.js and keel's defaults, m/s².
pub const G: f64 = 9.81;

/// Degrees to radians.
pub fn deg(v: f64) -> f64 {
    v.to_radians()
}

/// `x` (s) rounded to 1e-9 s: a grid value as it was asked for (`3 + 23 × 0.1` is
/// 5.300000000000001 in binary).
pub fn on_ns_grid(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// An angle on a grid of degrees (rad in, deg out), rounded to 1e-9°: 30°, not the
/// 29.999999999999996 that 30° in radians gives back.
pub fn grid_degrees(rad: f64) -> f64 {
    on_ns_grid(rad.to_degrees())
}
