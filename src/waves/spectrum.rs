//! Wave spectra (Pierson–Moskowitz and JONSWAP, in the form of DNV-RP-C205 §3.5.5) and their
//! realisation as a sum of regular components with seeded random phases and optional cos-2s
//! directional spreading.
//!
//! S_PM(ω) = 5/16 Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ωp/ω)⁴);
//! S_J(ω) = A_γ S_PM(ω) γ^exp(−(ω − ωp)²/(2 σ² ωp²)), σ = 0.07 (ω ≤ ωp) or 0.09, with A_γ the exact
//! normalisation (∫ S_J dω = Hs²/16 for every γ > 0, integrated once per γ) rather than DNV's fit
//! 1 − 0.287 ln γ, which is within 1 % for 1 ≤ γ ≤ 7 but falls to zero at γ ≈ 32.6 and below.
//! Spreading: D(θ) ∝ cos^{2s}((θ − θ₀)/2) for |θ − θ₀| ≤ π.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{RegularWave, wave_number};

/// A one-sided wave spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// Pierson–Moskowitz with significant height `hs` (m) and peak period `tp` (s).
    PiersonMoskowitz {
        /// Significant wave height, m.
        hs: f64,
        /// Peak period, s.
        tp: f64,
    },
    /// JONSWAP with peak enhancement γ.
    Jonswap {
        /// Significant wave height, m.
        hs: f64,
        /// Peak period, s.
        tp: f64,
        /// Peak enhancement factor (1 gives Pierson–Moskowitz; 3.3 is the North Sea mean).
        gamma: f64,
    },
}

impl Spectrum {
    /// Peak angular frequency, rad/s.
    pub fn omega_peak(&self) -> f64 {
        let tp = match self {
            Spectrum::PiersonMoskowitz { tp, .. } | Spectrum::Jonswap { tp, .. } => *tp,
        };
        2.0 * std::f64::consts::PI / tp
    }

    /// Spectral density S(ω), m²·s/rad.
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let wp = self.omega_peak();
        let (hs, gamma) = match self {
            Spectrum::PiersonMoskowitz { hs, .. } => (*hs, 1.0),
            Spectrum::Jonswap { hs, gamma, .. } => (*hs, *gamma),
        };
        let pm = 5.0 / 16.0
            * hs
            * hs
            * wp.powi(4)
            * omega.powi(-5)
            * (-1.25 * (wp / omega).powi(4)).exp();
        if gamma == 1.0 {
            return pm;
        }
        jonswap_normalisation(gamma) * pm * peak_enhancement(omega / wp, gamma)
    }

    /// Spectral moment m_n = ∫ ωⁿ S(ω) dω over [lo, hi] (rad/s), by the composite Simpson rule.
    pub fn moment(&self, n: i32, lo: f64, hi: f64) -> f64 {
        self.moment_with(n, lo, hi, 20_000)
    }

    /// [`Spectrum::moment`] with `m` (even) Simpson intervals.
    pub fn moment_with(&self, n: i32, lo: f64, hi: f64, m: usize) -> f64 {
        let h = (hi - lo) / m as f64;
        let f = |w: f64| w.powi(n) * self.density(w);
        let mut s = f(lo) + f(hi);
        for i in 1..m {
            s += f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }
}

/// γ^exp(−(x − 1)²/(2σ²)) at x = ω/ωp.
fn peak_enhancement(x: f64, gamma: f64) -> f64 {
    let sigma = if x <= 1.0 { 0.07 } else { 0.09 };
    gamma.powf((-(x - 1.0).powi(2) / (2.0 * sigma * sigma)).exp())
}

/// A_γ such that the JONSWAP spectrum has ∫ S dω = Hs²/16: the Pierson–Moskowitz shape
/// x⁻⁵ exp(−5/4 x⁻⁴) integrates to 1/5, so A_γ = (1/5) / ∫ x⁻⁵ exp(−5/4 x⁻⁴) γ^r(x) dx
/// (Simpson on [0.3, 12], where the shape has all but 1e-9 of its area; cached per γ).
pub fn jonswap_normalisation(gamma: f64) -> f64 {
    use std::cell::RefCell;
    use std::collections::HashMap;
    thread_local! {
        static CACHE: RefCell<HashMap<u64, f64>> = RefCell::new(HashMap::new());
    }
    if gamma == 1.0 {
        return 1.0;
    }
    if let Some(v) = CACHE.with(|c| c.borrow().get(&gamma.to_bits()).copied()) {
        return v;
    }
    let (lo, hi, n) = (0.3_f64, 12.0_f64, 8000);
    let h = (hi - lo) / n as f64;
    let f = |x: f64| x.powi(-5) * (-1.25 * x.powi(-4)).exp() * peak_enhancement(x, gamma);
    let mut sum = f(lo) + f(hi);
    for i in 1..n {
        sum += f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    let a = 0.2 / (sum * h / 3.0);
    CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if c.len() > 64 {
            c.clear();
        }
        c.insert(gamma.to_bits(), a);
    });
    a
}

/// The band of frequencies an irregular sea is realised over, as multiples of ωp.
pub const DEFAULT_BAND: (f64, f64) = (0.5, 4.0);

/// How to realise a spectrum as regular components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrregularSeaParams {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// Mean direction of propagation, rad (counter-clockwise from +x).
    pub heading: f64,
    /// Spreading exponent s of cos-2s (`None` = long-crested).
    pub spreading: Option<f64>,
    /// Number of components.
    pub components: usize,
    /// Seed of the random phases (and directions and frequency jitter).
    pub seed: u64,
    /// Lowest and highest frequency as multiples of ωp.
    pub band: (f64, f64),
    /// Water depth, m (`None` = deep).
    pub depth: Option<f64>,
}

impl IrregularSeaParams {
    /// Long-crested, 200 components over [0.5 ωp, 4 ωp], deep water.
    pub fn new(spectrum: Spectrum, heading: f64, seed: u64) -> Self {
        IrregularSeaParams {
            spectrum,
            heading,
            spreading: None,
            components: 200,
            seed,
            band: DEFAULT_BAND,
            depth: None,
        }
    }

    /// The components: equal bands of Δω, one frequency drawn uniformly in each band (so the
    /// record does not repeat), amplitude sqrt(2 E) with E = ∫ S dω over the band (so the
    /// realised variance Σ a²/2 is the spectrum's over [lo, hi] whatever the draws: with
    /// sqrt(2 S(ω) Δω) at the drawn ω, 30 components realised Hs 5 % low for one seed and
    /// ±5 % over seeds), uniform random phase, and with spreading a direction drawn from D(θ)
    /// by inverse sampling.
    pub fn realise(&self, g: f64) -> Vec<RegularWave> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let wp = self.spectrum.omega_peak();
        let (lo, hi) = (self.band.0 * wp, self.band.1 * wp);
        let n = self.components.max(1);
        let dw = (hi - lo) / n as f64;
        let cdf = self.spreading.map(spreading_cdf);
        // Simpson intervals per band: at least 32, and none wider than ωp/1000 (the peak
        // enhancement's width is 0.07 ωp, and its curvature jumps at ωp).
        let m = 2 * ((500.0 * dw / wp).ceil() as usize).clamp(16, 1_000_000);
        (0..n)
            .map(|i| {
                let (a, b) = (lo + i as f64 * dw, lo + (i + 1) as f64 * dw);
                let energy = self.spectrum.moment_with(0, a, b, m);
                let omega = lo + (i as f64 + rng.random::<f64>()) * dw;
                let phase = rng.random::<f64>() * 2.0 * std::f64::consts::PI;
                let heading = match &cdf {
                    None => self.heading,
                    Some(c) => self.heading + sample(c, rng.random::<f64>()),
                };
                RegularWave::from_parts(
                    (2.0 * energy).sqrt(),
                    omega,
                    wave_number(omega, self.depth, g),
                    heading,
                    phase,
                    self.depth,
                )
            })
            .collect()
    }
}

/// Tabulated CDF of cos^{2s}(θ/2) on [−π, π].
fn spreading_cdf(s: f64) -> Vec<(f64, f64)> {
    let m = 720;
    let mut out = Vec::with_capacity(m + 1);
    let mut acc = 0.0;
    let dth = 2.0 * std::f64::consts::PI / m as f64;
    let d = |th: f64| (th / 2.0).cos().abs().powf(2.0 * s);
    out.push((-std::f64::consts::PI, 0.0));
    for i in 1..=m {
        let th = -std::f64::consts::PI + i as f64 * dth;
        acc += 0.5 * (d(th - dth) + d(th)) * dth;
        out.push((th, acc));
    }
    let total = acc;
    out.iter().map(|&(t, c)| (t, c / total)).collect()
}

fn sample(cdf: &[(f64, f64)], u: f64) -> f64 {
    let i = cdf.partition_point(|p| p.1 < u).clamp(1, cdf.len() - 1);
    let ((t0, c0), (t1, c1)) = (cdf[i - 1], cdf[i]);
    if c1 > c0 {
        t0 + (t1 - t0) * (u - c0) / (c1 - c0)
    } else {
        t0
    }
}
