//! Forces on a lifted load crossing the free surface (issue 11, the first part), after the
//! simplified method of DNV-RP-N103 for lifting through the wave zone: buoyancy of the
//! submerged part, quadratic drag per axis on the velocity relative to the water, and the
//! Froude–Krylov plus added-mass inertia of the wave acceleration (Morison form). The added
//! mass's reaction to the load's own acceleration, −C_a ρ V a, belongs in the load's mass.
//! Pure functions; the engine calls them per step.

use nalgebra::Vector3;

/// What the water sees of a load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadHydro {
    /// Displaced volume when fully submerged, m³.
    pub volume_m3: f64,
    /// Vertical extent, m (the submerged fraction grows linearly over it: a prism).
    pub height_m: f64,
    /// Drag coefficients per world axis.
    pub drag_coefficient: [f64; 3],
    /// Projected areas per world axis, m².
    pub area_m2: [f64; 3],
    /// Added-mass coefficients per world axis (added mass C_a ρ V).
    pub added_mass_coefficient: [f64; 3],
}

/// The submerged fraction of a load whose vertical extent spans `z_center` ± height/2, under a
/// free surface at `eta` (m), in [0, 1].
pub fn submerged_fraction(z_center: f64, height: f64, eta: f64) -> f64 {
    if height <= 0.0 {
        return if z_center < eta { 1.0 } else { 0.0 };
    }
    ((eta - (z_center - 0.5 * height)) / height).clamp(0.0, 1.0)
}

/// The wave-zone force (world frame, N) on a load with submerged fraction `f`, velocity `v`
/// (m/s), in water of density `rho` moving at `u` with acceleration `a` (the incident wave at
/// the load's centre), under gravity `g`: buoyancy ρ g V f upwards, drag ½ ρ C_d A |u_r| u_r per
/// axis on u_r = u − v, and (1 + C_a) ρ V f a per axis.
pub fn wave_zone_force(
    h: &LoadHydro,
    f: f64,
    rho: f64,
    g: f64,
    u: &Vector3<f64>,
    a: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    if f <= 0.0 {
        return Vector3::zeros();
    }
    let vol = h.volume_m3 * f;
    let ur = u - v;
    let mut out = Vector3::new(0.0, 0.0, rho * g * vol);
    for k in 0..3 {
        // The wetted share of the projected area: all of it sideways in proportion to the
        // immersion, the whole face vertically once the bottom is wet.
        let area = if k == 2 {
            h.area_m2[k]
        } else {
            h.area_m2[k] * f
        };
        out[k] += 0.5 * rho * h.drag_coefficient[k] * area * ur[k].abs() * ur[k];
        out[k] += (1.0 + h.added_mass_coefficient[k]) * rho * vol * a[k];
    }
    out
}

/// The terminal sinking speed (m/s) of a fully submerged load of mass `mass` (kg) in still
/// water: drag balancing the weight less buoyancy, √(2 (m − ρV) g / (ρ C_d A_z)); 0 for a
/// load that floats.
pub fn terminal_velocity(h: &LoadHydro, mass: f64, rho: f64, g: f64) -> f64 {
    let net = (mass - rho * h.volume_m3) * g;
    if net <= 0.0 {
        return 0.0;
    }
    (2.0 * net / (rho * h.drag_coefficient[2] * h.area_m2[2])).sqrt()
}
