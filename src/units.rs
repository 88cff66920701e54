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
