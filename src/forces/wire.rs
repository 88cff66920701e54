//! The elastic lift wire (issue 11, the first part): the axial tension of a steel wire rope
//! between a hanging point and a load, zero when slack, with a linear axial dashpot.
//!
//! Default wire for a load of weight W in air (when a scene gives no EA): a steel wire rope
//! whose minimum breaking load is 5 W (a lifting safety factor of 5), of grade 1770 MPa with a
//! spinning efficiency of 0.8 on its metallic area A_m (MBL = 0.8 · 1770 MPa · A_m), and an
//! effective rope modulus of 100 GPa (stranded rope, below steel's 210 GPa): EA = 1e11 · 5 W /
//! 1.416e9 ≈ 353 W. For a load of mass m on a length L this gives an axial period
//! 2π √(m L/EA) = 2π √(L/(353 g)), independent of the mass: 0.21 s at L = 4 m.

/// An elastic wire with an axial dashpot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticWire {
    /// Axial stiffness EA, N.
    pub ea_n: f64,
    /// Axial damping coefficient, N·s/m (on the rate of change of the stretch).
    pub damping_n_s_m: f64,
    /// Mass per metre, kg/m (lumped into the load by the engine).
    pub mass_kg_m: f64,
}

/// EA of the default wire per newton of load weight (see the module doc).
pub const DEFAULT_EA_PER_WEIGHT: f64 = 1e11 * 5.0 / (0.8 * 1770e6);

impl ElasticWire {
    /// The default wire for a load of weight `weight_n` (N) in air, undamped and massless.
    pub fn for_load(weight_n: f64) -> ElasticWire {
        ElasticWire {
            ea_n: DEFAULT_EA_PER_WEIGHT * weight_n,
            damping_n_s_m: 0.0,
            mass_kg_m: 0.0,
        }
    }

    /// The axial stiffness of an unstretched length `length` (m), N/m.
    pub fn stiffness(&self, length: f64) -> f64 {
        self.ea_n / length.max(f64::MIN_POSITIVE)
    }

    /// The same wire with the damping coefficient of a damping ratio `zeta` of the axial mode of
    /// a load of mass `mass` (kg) on a length `length` (m): c = 2 ζ √(k m).
    pub fn with_damping_ratio(mut self, zeta: f64, mass: f64, length: f64) -> ElasticWire {
        self.damping_n_s_m = 2.0 * zeta * (self.stiffness(length) * mass).sqrt();
        self
    }

    /// Tension (N) at a distance `distance` (m) between hanging point and load for an
    /// unstretched length `length` (m), with the stretch changing at `rate` (m/s: the rate of
    /// the distance less the winch's line speed): EA·s/L + c·rate while the stretch s is
    /// positive, never negative (a wire does not push), zero when slack.
    pub fn tension(&self, length: f64, distance: f64, rate: f64) -> f64 {
        let stretch = distance - length;
        if stretch <= 0.0 {
            return 0.0;
        }
        (self.stiffness(length) * stretch + self.damping_n_s_m * rate).max(0.0)
    }

    /// The period of the axial (bouncing) mode of a load of mass `mass` (kg) on a length
    /// `length` (m), s: 2π √(m/k).
    pub fn axial_period(&self, mass: f64, length: f64) -> f64 {
        2.0 * std::f64::consts::PI * (mass / self.stiffness(length)).sqrt()
    }
}
