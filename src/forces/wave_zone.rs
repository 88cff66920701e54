//! Forces on a lifted load crossing the free surface (issue 11, the first part), after the
//! simplified method of DNV-RP-N103 for lifting through the wave zone: buoyancy of the
//! submerged part, quadratic drag per axis on the velocity relative to the water, and the
//! Froude–Krylov plus added-mass inertia of the wave acceleration (Morison form). The added
//! mass's reaction to the load's own acceleration, −C_a ρ V a, belongs in the load's mass.
//! Pure functions; the engine calls them per step.
//!
//! Default coefficients (when a scene gives none): drag C_d = 1.0 for a box and 0.5 for a
//! sphere on the projected area; added mass C_a = 0.5 for a sphere, and for a box, per axis of
//! motion, DNV-RP-H103 (2011) Table A-2's square prism (C_a on the volume a² b for a length b
//! along the motion over a square face of side a: 0.68, 0.36, 0.24, 0.19, 0.15, 0.13, 0.11,
//! 0.08 at b/a = 1, 2, 3, 4, 5, 6, 7, 10, linear between), taken with a = √(face area); a body
//! flatter than a cube along the motion (b/a < 1) tends to the square plate of Table A-1
//! (0.579 ρ (π/4) a³, i.e. C_a = 0.4547 a/b on a² b), joined to the cube's 0.68 at b/a = 1.

use nalgebra::Vector3;

/// The shape of a load, for its submerged volume.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadShape {
    /// A vertical prism (a box): the submerged volume grows linearly with the immersion.
    Prism,
    /// A sphere: the submerged volume is a spherical cap.
    Sphere,
}

/// What the water sees of a load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadHydro {
    /// Shape (how the submerged fraction grows with the immersion).
    pub shape: LoadShape,
    /// Displaced volume when fully submerged, m³ (buoyancy and Froude–Krylov inertia).
    pub volume_m3: f64,
    /// Reference volume of the added-mass coefficients, m³ (the envelope of the shape, which
    /// may displace less: an open frame), so the added mass is C_a ρ V_ref.
    pub added_mass_volume_m3: f64,
    /// Vertical extent, m (the submerged fraction grows linearly over it: a prism).
    pub height_m: f64,
    /// Drag coefficients per world axis.
    pub drag_coefficient: [f64; 3],
    /// Projected areas per world axis, m².
    pub area_m2: [f64; 3],
    /// Added-mass coefficients per world axis (added mass C_a ρ V).
    pub added_mass_coefficient: [f64; 3],
}

/// DNV-RP-H103 Table A-2, square prism: (b/a, C_a on a² b).
const SQUARE_PRISM: [(f64, f64); 8] = [
    (1.0, 0.68),
    (2.0, 0.36),
    (3.0, 0.24),
    (4.0, 0.19),
    (5.0, 0.15),
    (6.0, 0.13),
    (7.0, 0.11),
    (10.0, 0.08),
];

/// The added-mass coefficient (on the box's volume) of a box moving along a side of length
/// `along` (m) with the face normal to the motion `face_a` × `face_b` (m): see the module doc.
pub fn box_added_mass_coefficient(along: f64, face_a: f64, face_b: f64) -> f64 {
    let a = (face_a * face_b).sqrt();
    let r = along / a;
    if r <= 1.0 {
        // The square plate's 0.4547/r, shifted to meet the cube's 0.68 at r = 1.
        return 0.68 + 0.4547 * (1.0 / r - 1.0);
    }
    for w in SQUARE_PRISM.windows(2) {
        if r <= w[1].0 {
            return w[0].1 + (w[1].1 - w[0].1) * (r - w[0].0) / (w[1].0 - w[0].0);
        }
    }
    // Slender beyond the table: C_a falls as 1/r (0.08 at r = 10).
    0.8 / r
}

impl LoadHydro {
    /// A box of sides `size` (x, y, z: length, breadth, height, m) with drag coefficient
    /// `cd` and the default added mass of the module doc.
    pub fn for_box(size: [f64; 3], cd: f64) -> LoadHydro {
        let [l, b, h] = size;
        LoadHydro {
            shape: LoadShape::Prism,
            volume_m3: l * b * h,
            added_mass_volume_m3: l * b * h,
            height_m: h,
            drag_coefficient: [cd; 3],
            area_m2: [b * h, l * h, l * b],
            added_mass_coefficient: [
                box_added_mass_coefficient(l, b, h),
                box_added_mass_coefficient(b, l, h),
                box_added_mass_coefficient(h, l, b),
            ],
        }
    }

    /// A sphere of radius `r` (m) with drag coefficient `cd` and C_a = 0.5.
    pub fn for_sphere(r: f64, cd: f64) -> LoadHydro {
        let area = std::f64::consts::PI * r * r;
        LoadHydro {
            shape: LoadShape::Sphere,
            volume_m3: 4.0 / 3.0 * area * r,
            added_mass_volume_m3: 4.0 / 3.0 * area * r,
            height_m: 2.0 * r,
            drag_coefficient: [cd; 3],
            area_m2: [area; 3],
            added_mass_coefficient: [0.5; 3],
        }
    }

    /// The horizontal added mass beyond the vertical that the engine applies explicitly, as a
    /// fraction of the load's mass `mass` (kg) with its vertical added mass, fully submerged
    /// in water of density `rho`: the explicit correction is stable while it stays below 1
    /// (the engine refuses it beyond `EngineParams::added_mass_bound`).
    pub fn explicit_added_mass_ratio(&self, mass: f64, rho: f64) -> f64 {
        let vol = rho * self.added_mass_volume_m3;
        let ca = self.added_mass_coefficient;
        let total = mass + ca[2] * vol;
        (0..2)
            .map(|k| ((ca[k] - ca[2]) * vol).abs() / total)
            .fold(0.0, f64::max)
    }

    /// The submerged fraction of the load centred at height `z_center` (m) under a free
    /// surface at `eta` (m), in [0, 1].
    pub fn fraction(&self, z_center: f64, eta: f64) -> f64 {
        match self.shape {
            LoadShape::Prism => submerged_fraction(z_center, self.height_m, eta),
            LoadShape::Sphere => {
                let r = 0.5 * self.height_m;
                if r <= 0.0 {
                    return if z_center < eta { 1.0 } else { 0.0 };
                }
                // A cap of depth h: π h² (3r − h)/3 over 4π r³/3.
                let h = (eta - (z_center - r)).clamp(0.0, 2.0 * r);
                h * h * (3.0 * r - h) / (4.0 * r * r * r)
            }
        }
    }

    /// The height (m) of the centroid of the submerged part, for the load centred at `z_center`
    /// under a surface at `eta` (the prism's; close enough for the kinematics of a sphere).
    pub fn wet_centroid(&self, z_center: f64, eta: f64) -> f64 {
        let bottom = z_center - 0.5 * self.height_m;
        let top = (z_center + 0.5 * self.height_m).min(eta);
        0.5 * (bottom + top.max(bottom))
    }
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
/// axis on u_r = u − v, and (ρ V + C_a ρ V_ref) f a per axis (Froude–Krylov and added-mass
/// inertia).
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
    let added = h.added_mass_volume_m3 * f;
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
        out[k] += rho * (vol + h.added_mass_coefficient[k] * added) * a[k];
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
