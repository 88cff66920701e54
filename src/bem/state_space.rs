//! A state-space radiation model: each DOF pair's impulse response fitted by a sum of damped
//! complex exponentials, K_ij(t) ≈ Re Σ_r c_r e^{λ_r t}, so that the radiation force costs
//! O(modes) per step whatever the memory length.
//!
//! The fit is Prony's method on the sampled K (see [`super::irf`]): a linear prediction of
//! order p by least squares on samples every 0.05 s up to where K has decayed to 1e-3 of its
//! peak (before the taper), the roots of its characteristic polynomial (eigenvalues of the
//! companion matrix), unstable roots reflected inside the unit circle, and the residues c_r by
//! complex least squares with the area under the fit, Re Σ −c_r/λ_r, held to the sampled K's
//! (the damping at low frequency, B(0), which the drift of a moored or free hull feels). Orders 2 to 16 are tried and the lowest whose relative RMS error is
//! below 1 % is kept (else the best); the error is reported per pair.
//!
//! Time stepping: each mode's state s(t) = ∫₀ᵗ e^{λ(t−τ)} v(τ) dτ is advanced exactly for a
//! velocity linear over the step, s_{n+1} = e^{λΔt} s_n + φ₁ v_n + φ₂ v_{n+1}, with
//! φ₂ = ((e^{λΔt} − 1)/λ² − Δt/λ)/Δt and φ₁ = (e^{λΔt} − 1)/λ − φ₂: the trapezoidal accuracy
//! of the convolution.

use nalgebra::{Complex, DMatrix, DVector};

use super::irf::Irf;

/// One fitted DOF pair.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSystem {
    /// Influenced DOF.
    pub i: usize,
    /// Radiating DOF.
    pub j: usize,
    /// Poles λ_r, 1/s.
    pub poles: Vec<Complex<f64>>,
    /// Residues c_r.
    pub residues: Vec<Complex<f64>>,
    /// Relative RMS error of the fit over the fitted samples.
    pub error: f64,
}

/// The fitted radiation system of one body.
#[derive(Debug, Clone, PartialEq)]
pub struct RadiationSystem {
    /// Per pair.
    pub pairs: Vec<PairSystem>,
    /// The engine's step the discretisation is for, s.
    pub dt: f64,
}

impl RadiationSystem {
    /// Fits every pair of an impulse response.
    pub fn fit(irf: &Irf) -> RadiationSystem {
        let pairs = irf
            .pairs
            .iter()
            .map(|&(i, j)| {
                let k: Vec<f64> = irf.k.iter().map(|m| m[(i, j)]).collect();
                let (poles, residues, error) = fit_pair(&k, irf.dt);
                PairSystem {
                    i,
                    j,
                    poles,
                    residues,
                    error,
                }
            })
            .collect();
        RadiationSystem { pairs, dt: irf.dt }
    }

    /// The largest fit error over the pairs.
    pub fn worst_error(&self) -> f64 {
        self.pairs.iter().map(|p| p.error).fold(0.0, f64::max)
    }

    /// The fitted K_ij(t).
    pub fn kernel(&self, i: usize, j: usize, t: f64) -> f64 {
        self.pairs
            .iter()
            .filter(|p| p.i == i && p.j == j)
            .map(|p| {
                p.poles
                    .iter()
                    .zip(&p.residues)
                    .map(|(l, c)| (c * (l * t).exp()).re)
                    .sum::<f64>()
            })
            .sum()
    }
}

/// Poles, residues and the relative RMS error of a fit.
type PronyFit = (Vec<Complex<f64>>, Vec<Complex<f64>>, f64);

/// Samples of K (every `dt`) → poles, residues and the relative RMS error.
fn fit_pair(k: &[f64], dt: f64) -> PronyFit {
    let peak = k.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if peak == 0.0 {
        return (Vec::new(), Vec::new(), 0.0);
    }
    // Samples every ~0.05 s, up to the last one above 1e-3 of the peak and before the taper.
    let q = ((0.05 / dt).round() as usize).max(1);
    let h = q as f64 * dt;
    let usable = (0.75 * k.len() as f64) as usize;
    let last = k[..usable.max(2)]
        .iter()
        .rposition(|v| v.abs() > 1e-3 * peak)
        .unwrap_or(1);
    let y: Vec<f64> = k[..=last.max(q * 8).min(k.len() - 1)]
        .iter()
        .step_by(q)
        .copied()
        .collect();
    // The fit keeps the area under K, ∫K dt = B(0) (zero for a body in deep water, whose
    // radiation damping vanishes at low frequency): unconstrained, Prony's residues left the
    // area at several % of the peak times a second, a damping at low frequency of either sign
    // (a 60 × 12 m box's yaw got −2.1e7 N·m·s, cancelling most of the drift damping, and
    // yawed 7° in oblique waves).
    let area: f64 = k.windows(2).map(|w| 0.5 * (w[0] + w[1]) * dt).sum();
    let mut best: Option<PronyFit> = None;
    for p in (2..=16).step_by(2) {
        if y.len() < 3 * p {
            break;
        }
        let Some(fit) = prony(&y, p, h, area) else {
            continue;
        };
        let better = best.as_ref().is_none_or(|b| fit.2 < b.2);
        let done = fit.2 < 0.01;
        if better {
            best = Some(fit);
        }
        if done {
            break;
        }
    }
    best.unwrap_or((Vec::new(), Vec::new(), 1.0))
}

/// Prony's method of order p on samples y every h (s), its residues constrained to the area
/// `area` under the fitted K (∫₀^∞ Re Σ c e^{λt} dt = Re Σ −c/λ).
fn prony(y: &[f64], p: usize, h: f64, area: f64) -> Option<PronyFit> {
    let n = y.len();
    // Linear prediction y[k] = −Σ a_m y[k − m], k = p … n − 1.
    let rows = n - p;
    let a = DMatrix::from_fn(rows, p, |r, c| y[r + p - 1 - c]);
    let b = DVector::from_fn(rows, |r, _| -y[r + p]);
    let coef = a.svd(true, true).solve(&b, 1e-12).ok()?;
    // Companion matrix of z^p + a1 z^{p−1} + … + ap.
    let mut comp = DMatrix::<f64>::zeros(p, p);
    for c in 0..p {
        comp[(0, c)] = -coef[c];
    }
    for r in 1..p {
        comp[(r, r - 1)] = 1.0;
    }
    let roots = comp.complex_eigenvalues();
    let z: Vec<Complex<f64>> = roots
        .iter()
        .map(|r| {
            let m = r.norm();
            // An unstable or marginal root is reflected inside the unit circle.
            if m >= 0.999 { r / (m * m) * 0.999 } else { *r }
        })
        .filter(|r| r.norm() > 1e-8)
        .collect();
    if z.is_empty() {
        return None;
    }
    // Residues by complex least squares: y[k] ≈ Σ c_r z_r^k, written as a real system, and a
    // last row, weighted to hold, for the area: Re Σ −c_r/λ_r = −Σ (cr λr + ci λi)/|λ|².
    let m = z.len();
    let poles: Vec<Complex<f64>> = z.iter().map(|zr| zr.ln() / h).collect();
    let mut big = DMatrix::<f64>::zeros(2 * n + 1, 2 * m);
    let mut rhs = DVector::<f64>::zeros(2 * n + 1);
    for k in 0..n {
        for (r, zr) in z.iter().enumerate() {
            let w = zr.powu(k as u32);
            // Re(c w) = cr wr − ci wi; Im(c w) = cr wi + ci wr (the imaginary part must vanish).
            big[(k, 2 * r)] = w.re;
            big[(k, 2 * r + 1)] = -w.im;
            big[(n + k, 2 * r)] = w.im;
            big[(n + k, 2 * r + 1)] = w.re;
        }
        rhs[k] = y[k];
    }
    // (The row in samples' units: the area over h, weighted by 10 √n so that it holds to
    // about 1e-3 of the samples' misfit.)
    let weight = 10.0 * (n as f64).sqrt() / h;
    for (r, l) in poles.iter().enumerate() {
        let l2 = l.norm_sqr();
        big[(2 * n, 2 * r)] = -weight * l.re / l2;
        big[(2 * n, 2 * r + 1)] = -weight * l.im / l2;
    }
    rhs[2 * n] = weight * area;
    let sol = big.svd(true, true).solve(&rhs, 1e-12).ok()?;
    let residues: Vec<Complex<f64>> = (0..m)
        .map(|r| Complex::new(sol[2 * r], sol[2 * r + 1]))
        .collect();
    let (mut e2, mut y2) = (0.0, 0.0);
    for (k, yk) in y.iter().enumerate() {
        let t = k as f64 * h;
        let f: f64 = poles
            .iter()
            .zip(&residues)
            .map(|(l, c)| (c * (l * t).exp()).re)
            .sum();
        e2 += (f - yk).powi(2);
        y2 += yk * yk;
    }
    if !e2.is_finite() {
        return None;
    }
    Some((poles, residues, (e2 / y2.max(f64::MIN_POSITIVE)).sqrt()))
}

/// The discrete step of one mode: (e^{λΔt}, φ₁, φ₂).
pub fn mode_step(lambda: Complex<f64>, dt: f64) -> (Complex<f64>, Complex<f64>, Complex<f64>) {
    let e = (lambda * dt).exp();
    let x = lambda * dt;
    if x.norm() < 1e-6 {
        // Small λΔt: the series of the integrals.
        return (e, Complex::new(0.5 * dt, 0.0), Complex::new(0.5 * dt, 0.0));
    }
    let phi2 = ((e - 1.0) / (lambda * lambda) - dt / lambda) / dt;
    let phi1 = (e - 1.0) / lambda - phi2;
    (e, phi1, phi2)
}
