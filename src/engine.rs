//! The engine's parameters: the thresholds and constants of the time-domain engine in one
//! value, with documented defaults. A scene sets any of them in `simulation.engine`
//! (`scenes/README.md`); the ranges accepted are in [`EngineParams::check`].

use serde::Deserialize;

/// Thresholds and constants of the engine (SI; the unit is in each name).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EngineParams {
    /// A vessel moving faster than this has diverged, m/s (default 100: no ship or barge
    /// moves at 200 knots).
    pub max_speed_m_s: f64,
    /// A vessel turning faster than this has diverged, rad/s (default 10: 570°/s).
    pub max_angular_speed_rad_s: f64,
    /// A load moving faster than this has diverged, m/s (default 200: above free fall from
    /// 2 km).
    pub max_load_speed_m_s: f64,
    /// A rope counts as taut (and its tension is recorded) while the load is within this of
    /// the rope's length from its hanging point, m (default 0.05).
    pub rope_slack_m: f64,
    /// The explicit surge and sway added-mass correction is stable while
    /// |A_jj − A33| < m + A33; scenes beyond this fraction of it are refused (default 0.9).
    pub added_mass_bound: f64,
    /// In still water with no loads, a run whose mechanical energy grows beyond this factor of
    /// its initial energy is stopped as unstable (default 1.5).
    pub energy_growth_factor: f64,
    /// Time constant of the low-frequency pose filter that first-order wave loads follow, s
    /// (default 30: wave-frequency motions are filtered out, slow drift and turning followed).
    pub low_frequency_time_s: f64,
    /// Change of the low-frequency yaw after which the first-order wave-load phasors are
    /// rebuilt, deg (default 0.2: a phase error below k L/2 · 0.0035, 0.1 % of the load for
    /// λ ≥ L).
    pub fk_rebuild_yaw_deg: f64,
    /// Time between evaluations of the nonlinear Froude–Krylov wrench on the wetted mesh in
    /// waves, s (default: none, every step). Between evaluations the vertical force and the
    /// roll and pitch moments are the linear restoring at the step's own pose plus the rest of
    /// the last evaluations (wave loads, the nonlinear part of the restoring), extrapolated in
    /// time by the quadratic through the last three; the stiff feedback of the hull's own
    /// motion is never delayed. The extrapolation's error is at most (ω Δ)³ of a component of
    /// frequency ω, wave or the hull's own heave, roll or pitch (the nonlinear restoring
    /// moves with them); a scene is refused beyond ω Δ = [`MAX_FK_OMEGA_DT`] for the fastest.
    /// An evaluation is taken at the first step at least Δ after the last (less
    /// half a step), so at every step when Δ is at most the step.
    pub froude_krylov_dt_s: Option<f64>,
}

/// An interval `d` (s) as the steps of `dt` (s) give it: the whole number of steps at least
/// `d` less half a step (the nearest, a tie to the fewer), at least one.
pub fn interval_in_steps(d: f64, dt: f64) -> f64 {
    (d / dt - 0.5 - 1e-9).ceil().max(1.0) * dt
}

/// The largest ω Δ accepted for [`EngineParams::froude_krylov_dt_s`] (ω the sea's frequency
/// or a hull's natural frequency, rad/s; Δ the interval, s): the quadratic extrapolation's
/// error bound (ω Δ)³ is then 0.8 % of what varies at ω.
pub const MAX_FK_OMEGA_DT: f64 = 0.2;

impl Default for EngineParams {
    fn default() -> Self {
        EngineParams {
            max_speed_m_s: 100.0,
            max_angular_speed_rad_s: 10.0,
            max_load_speed_m_s: 200.0,
            rope_slack_m: 0.05,
            added_mass_bound: 0.9,
            energy_growth_factor: 1.5,
            low_frequency_time_s: 30.0,
            fk_rebuild_yaw_deg: 0.2,
            froude_krylov_dt_s: None,
        }
    }
}

impl EngineParams {
    /// Checks every range; on failure returns the field's name and what was expected.
    pub fn check(&self) -> std::result::Result<(), (&'static str, String)> {
        let ranges: [(&'static str, f64, f64, f64); 8] = [
            ("max_speed_m_s", self.max_speed_m_s, 1e-3, 1e4),
            (
                "max_angular_speed_rad_s",
                self.max_angular_speed_rad_s,
                1e-3,
                1e3,
            ),
            ("max_load_speed_m_s", self.max_load_speed_m_s, 1e-3, 1e4),
            ("rope_slack_m", self.rope_slack_m, 0.0, 10.0),
            // Beyond 0.95 the explicit correction is too close to its stability limit.
            ("added_mass_bound", self.added_mass_bound, 0.0, 0.95),
            ("energy_growth_factor", self.energy_growth_factor, 1.0, 1e3),
            ("low_frequency_time_s", self.low_frequency_time_s, 1.0, 1e4),
            ("fk_rebuild_yaw_deg", self.fk_rebuild_yaw_deg, 1e-3, 10.0),
        ];
        if let Some(d) = self.froude_krylov_dt_s
            && !(d.is_finite() && d > 0.0 && d <= 100.0)
        {
            return Err((
                "froude_krylov_dt_s",
                format!(
                    "expected a time above 0 and at most 100 s (or null: every step), found {}",
                    crate::error::shown(d)
                ),
            ));
        }
        for (name, v, lo, hi) in ranges {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err((
                    name,
                    format!("expected {lo} to {hi}, found {}", crate::error::shown(v)),
                ));
            }
        }
        Ok(())
    }

    /// The interval between evaluations [`EngineParams::froude_krylov_dt_s`] gives at time
    /// steps of `dt` (s): the whole number of steps at least the interval less half a step, at
    /// least one (`None`: every step).
    pub fn fk_interval(&self, dt: f64) -> Option<f64> {
        Some(interval_in_steps(self.froude_krylov_dt_s?, dt))
    }

    /// Why [`EngineParams::froude_krylov_dt_s`] is too long, at time steps of `dt` (s), for
    /// the fastest of `rates`: (frequency, rad/s; what it is, e.g. "the wave of 9 s" or
    /// "vessel psv's roll, 2.15 s"), if it is.
    pub fn fk_interval_problem(
        &self,
        rates: impl IntoIterator<Item = (f64, String)>,
        dt: f64,
    ) -> Option<String> {
        let d = self.fk_interval(dt)?;
        let (omega, what) = rates
            .into_iter()
            .filter(|(w, _)| w.is_finite())
            .fold((0.0, String::new()), |a, b| if b.0 > a.0 { b } else { a });
        if omega * d <= MAX_FK_OMEGA_DT {
            return None;
        }
        let steps = (MAX_FK_OMEGA_DT / omega / dt).floor();
        let hint = if steps >= 2.0 {
            format!("use at most {:.6} s ({steps} steps)", steps * dt)
        } else {
            "use null (every step)".to_string()
        };
        let off = 100.0 * (omega * d).powi(3);
        let off = if off > 100.0 {
            "more than 100 %".to_string()
        } else {
            format!("{off:.1} %")
        };
        Some(format!(
            "{} s ({} steps of {dt} s) is too long for {what} at {omega:.3} rad/s: ω Δ = {:.3} is beyond {MAX_FK_OMEGA_DT}, where the wave load and the nonlinear restoring extrapolated between evaluations may be off by (ω Δ)³, {off}; {hint}",
            self.froude_krylov_dt_s.unwrap_or(d),
            (d / dt).round(),
            omega * d,
        ))
    }

    /// [`EngineParams::fk_rebuild_yaw_deg`] in rad.
    pub fn fk_rebuild_yaw(&self) -> f64 {
        self.fk_rebuild_yaw_deg.to_radians()
    }
}
