//! Wave fields in the world frame (z up, still water at z = 0): linear (Airy) regular waves with
//! deep- or finite-depth dispersion, and irregular seas as sums of regular components.
//!
//! Elevation (model book §6.1): ζ(x, y, t) = Σ A_i cos(ω_i t − k_i (x cos θ_i + y sin θ_i) − φ_i),
//! θ the direction of propagation, counter-clockwise from +x. Kinematics and dynamic pressure are
//! first-order (§6.3, with w = ∂ζ/∂t at the surface: the book's signs of w and a_h are those of
//! the opposite phase convention and are corrected here); above the still-water level they are held at their z = 0 values (constant
//! extrapolation), which keeps them bounded in the crest.

pub mod spectrum;

use nalgebra::Vector3;

pub use spectrum::{DEFAULT_BAND, IrregularSeaParams, Spectrum};

/// The steepest regular wave, H/λ: the breaking limit 1/7 (Michell's limit, 0.142, rounded).
pub const BREAKING_STEEPNESS: f64 = 1.0 / 7.0;

/// The highest wave in water of depth d, H/d: the depth-limited breaking index 0.78
/// (McCowan's solitary-wave limit, used for shoaling waves).
pub const BREAKING_DEPTH_RATIO: f64 = 0.78;

/// Why a regular wave of amplitude `amplitude` (m) breaks in water of depth `depth` (m), if it
/// does (its height above [`BREAKING_DEPTH_RATIO`] of the depth).
pub fn breaks_in_depth(amplitude: f64, depth: f64) -> Option<String> {
    (2.0 * amplitude > BREAKING_DEPTH_RATIO * depth).then(|| {
        format!(
            "a wave height of {} m breaks in {depth} m of water (H/d above {BREAKING_DEPTH_RATIO})",
            2.0 * amplitude
        )
    })
}

/// Why a regular wave of amplitude `amplitude` (m) and period `period` (s) in water of depth
/// `depth` (m; `None` deep) under gravity `g` is steeper than it can be, if it is (H/λ above
/// [`BREAKING_STEEPNESS`]).
pub fn too_steep(amplitude: f64, period: f64, depth: Option<f64>, g: f64) -> Option<String> {
    let k = wave_number(2.0 * std::f64::consts::PI / period, depth, g);
    let steep = 2.0 * amplitude * k / (2.0 * std::f64::consts::PI);
    (steep > BREAKING_STEEPNESS).then(|| {
        format!(
            "H/λ = {steep:.3} is beyond the breaking limit 1/7 (λ = {:.1} m): use an amplitude of at most {:.3} m",
            2.0 * std::f64::consts::PI / k,
            BREAKING_STEEPNESS * std::f64::consts::PI / k
        )
    })
}

/// [`breaks_in_depth`] (where the depth is finite) or [`too_steep`]: why a regular wave cannot
/// be, if it cannot.
pub fn regular_wave_breaks(
    amplitude: f64,
    period: f64,
    depth: Option<f64>,
    g: f64,
) -> Option<String> {
    depth
        .and_then(|d| breaks_in_depth(amplitude, d))
        .or_else(|| too_steep(amplitude, period, depth, g))
}

/// Wave number for angular frequency ω (rad/s) in water of depth `depth` (m; `None` = deep):
/// the root of ω² = g k tanh(k h); deep water k = ω²/g. Solved for x = k h in
/// x tanh x = y, y = ω² h / g, inside the bracket [max(y, √y), y + √y] (x tanh x lies between
/// x²/(1 + x) and min(x, x²)) by safeguarded Newton steps, at most 200 of them, so it returns
/// for every finite positive input (shallow-water limit ω/√(g h) where y underflows).
pub fn wave_number(omega: f64, depth: Option<f64>, g: f64) -> f64 {
    let k_deep = omega * omega / g;
    let h = match depth {
        None => return k_deep,
        Some(h) => h,
    };
    if k_deep * h > 20.0 || !(k_deep * h).is_finite() {
        return k_deep; // tanh(kh) = 1 to 1e-17.
    }
    let y = k_deep * h;
    if y < 1e-12 {
        return omega / (g.sqrt() * h.sqrt()); // x ≈ √y, relative error y/6.
    }
    let f = |x: f64| x * x.tanh() - y;
    let (mut lo, mut hi) = (y.max(y.sqrt()), y + y.sqrt());
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let fx = f(x);
        if fx.abs() <= 1e-15 * y {
            break;
        }
        if fx > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let th = x.tanh();
        let df = th + x * (1.0 - th * th);
        let mut next = x - fx / df;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - x).abs() <= 1e-16 * x || hi - lo <= 1e-16 * x {
            x = next;
            break;
        }
        x = next;
    }
    x / h
}

/// One linear regular wave component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularWave {
    /// Amplitude, m.
    pub amplitude: f64,
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Wave number, rad/m.
    pub k: f64,
    /// Direction of propagation, rad, counter-clockwise from +x.
    pub heading: f64,
    /// Phase φ, rad.
    pub phase: f64,
    /// Water depth, m (`None` = deep water).
    pub depth: Option<f64>,
    /// (cos θ, sin θ), kept with the heading so that evaluation needs one cosine per point.
    dir: (f64, f64),
}

impl RegularWave {
    /// A component from its parts (ω and k must satisfy the dispersion relation of the depth).
    pub fn from_parts(
        amplitude: f64,
        omega: f64,
        k: f64,
        heading: f64,
        phase: f64,
        depth: Option<f64>,
    ) -> Self {
        RegularWave {
            amplitude,
            omega,
            k,
            heading,
            phase,
            depth,
            dir: (heading.cos(), heading.sin()),
        }
    }

    /// A wave of amplitude `a` (m), period `period` (s), heading (rad) and phase (rad), with the
    /// dispersion relation of the depth.
    pub fn new(a: f64, period: f64, heading: f64, phase: f64, depth: Option<f64>, g: f64) -> Self {
        let omega = 2.0 * std::f64::consts::PI / period;
        RegularWave::from_parts(
            a,
            omega,
            wave_number(omega, depth, g),
            heading,
            phase,
            depth,
        )
    }

    /// Wave length, m.
    pub fn length(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.k
    }

    /// Phase speed ω/k, m/s.
    pub fn celerity(&self) -> f64 {
        self.omega / self.k
    }

    /// The phase ϑ = ω t − k (x cos θ + y sin θ) − φ at (x, y), rad.
    pub fn theta(&self, x: f64, y: f64, t: f64) -> f64 {
        self.omega * t - self.k * (x * self.dir.0 + y * self.dir.1) - self.phase
    }

    /// Depth attenuation of horizontal velocity and pressure (cosh-type) and of vertical
    /// velocity (sinh-type) at z ≤ 0; z > 0 is taken as z = 0.
    fn decay(&self, z: f64) -> (f64, f64, f64) {
        let z = z.min(0.0);
        match self.depth {
            Some(h) if self.k * h < 20.0 => {
                let kh = self.k * h;
                let zz = (z + h).max(0.0);
                let (s, c) = (kh.sinh(), kh.cosh());
                (
                    (self.k * zz).cosh() / s,
                    (self.k * zz).sinh() / s,
                    (self.k * zz).cosh() / c,
                )
            }
            _ => {
                let e = (self.k * z).exp();
                (e, e, e)
            }
        }
    }

    /// Elevation at (x, y), m.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        self.amplitude * self.theta(x, y, t).cos()
    }

    /// Particle velocity at p, m/s.
    pub fn velocity(&self, p: &Vector3<f64>, t: f64) -> Vector3<f64> {
        let th = self.theta(p.x, p.y, t);
        let (ch, sh, _) = self.decay(p.z);
        let u = self.omega * self.amplitude * ch * th.cos();
        Vector3::new(
            u * self.dir.0,
            u * self.dir.1,
            -self.omega * self.amplitude * sh * th.sin(),
        )
    }

    /// Particle acceleration at p, m/s².
    pub fn acceleration(&self, p: &Vector3<f64>, t: f64) -> Vector3<f64> {
        let th = self.theta(p.x, p.y, t);
        let (ch, sh, _) = self.decay(p.z);
        let w2a = self.omega * self.omega * self.amplitude;
        let ah = -w2a * ch * th.sin();
        Vector3::new(
            ah * self.heading.cos(),
            ah * self.heading.sin(),
            -w2a * sh * th.cos(),
        )
    }

    /// Complex amplitude P of the dynamic pressure at p (z ≤ 0), Pa: p_d = Re(P e^{iωt}),
    /// P = ρ g a D(z) e^{−i(k (x cos θ + y sin θ) + φ)}.
    pub fn pressure_phasor(&self, p: &Vector3<f64>, rho: f64, g: f64) -> nalgebra::Complex<f64> {
        let (_, _, cp) = self.decay(p.z);
        let th = -self.k * (p.x * self.dir.0 + p.y * self.dir.1) - self.phase;
        nalgebra::Complex::from_polar(rho * g * self.amplitude * cp, th)
    }

    /// Direction of propagation (cos θ, sin θ).
    pub fn direction(&self) -> (f64, f64) {
        self.dir
    }

    /// Incident dynamic pressure at p, Pa (hydrostatic part excluded).
    pub fn dynamic_pressure(&self, p: &Vector3<f64>, t: f64, rho: f64, g: f64) -> f64 {
        let (_, _, cp) = self.decay(p.z);
        rho * g * self.amplitude * cp * self.theta(p.x, p.y, t).cos()
    }
}

/// A sea state: calm (no components), one regular wave, or an irregular sea; one interface for
/// the engine, the viewer and the closed-form models.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sea {
    /// The components.
    pub components: Vec<RegularWave>,
    /// Duration of the start-up ramp, s: every wave quantity is scaled by
    /// ½ (1 − cos(π t / ramp_s)) for t < ramp_s (0: no ramp).
    pub ramp_s: f64,
}

impl Sea {
    /// Still water.
    pub fn calm() -> Self {
        Sea::default()
    }

    /// A single regular wave.
    pub fn regular(w: RegularWave) -> Self {
        Sea {
            components: vec![w],
            ramp_s: 0.0,
        }
    }

    /// An irregular sea of the given components, with no ramp.
    pub fn of(components: Vec<RegularWave>) -> Self {
        Sea {
            components,
            ramp_s: 0.0,
        }
    }

    /// The start-up ramp factor at time t, in [0, 1] (1 after the ramp).
    pub fn ramp(&self, t: f64) -> f64 {
        if self.ramp_s <= 0.0 || t >= self.ramp_s {
            1.0
        } else if t <= 0.0 {
            0.0
        } else {
            0.5 * (1.0 - (std::f64::consts::PI * t / self.ramp_s).cos())
        }
    }

    /// Surface elevation at (x, y), m.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        self.ramp(t)
            * self
                .components
                .iter()
                .map(|w| w.elevation(x, y, t))
                .sum::<f64>()
    }

    /// Particle velocity at p, m/s.
    pub fn velocity(&self, p: &Vector3<f64>, t: f64) -> Vector3<f64> {
        self.ramp(t)
            * self
                .components
                .iter()
                .map(|w| w.velocity(p, t))
                .sum::<Vector3<f64>>()
    }

    /// Particle acceleration at p, m/s².
    pub fn acceleration(&self, p: &Vector3<f64>, t: f64) -> Vector3<f64> {
        self.ramp(t)
            * self
                .components
                .iter()
                .map(|w| w.acceleration(p, t))
                .sum::<Vector3<f64>>()
    }

    /// Dynamic pressure at p, Pa.
    pub fn dynamic_pressure(&self, p: &Vector3<f64>, t: f64, rho: f64, g: f64) -> f64 {
        self.ramp(t)
            * self
                .components
                .iter()
                .map(|w| w.dynamic_pressure(p, t, rho, g))
                .sum::<f64>()
    }
}
