//! Radiation impulse response functions K(t) = (2/π) ∫₀^∞ B(ω) cos(ωt) dω of a database, and
//! Ogilvie's relations back to the frequency domain.
//!
//! What is done, and why: BEM grids are coarse and non-uniform and stop before B(ω) has
//! decayed, so a cosine transform sampled on the grid aliases (period 2π/Δω) and misses the
//! tail. Here B(ω) is the piecewise-linear interpolant of the grid, from B(0) = 0 through
//! every finite frequency, continued beyond the last frequency ω_N by a power-law tail
//! B_N (ω_N/ω)^p (p fitted to the last three points when they decay, else 2, clamped to
//! [2, 8]) laid out on a geometric grid (ratio 1.05) until it falls below 1e-4 of B_N. The
//! transform of each linear segment is integrated exactly
//! (∫ (a + s ω) cos ωt dω = [(a + s ω) sin ωt / t + s cos ωt / t²]), so there is no aliasing
//! at any t. K is sampled at the engine's time step up to the memory length and tapered to
//! zero over its last quarter (a half-cosine), so that truncation does not ring.
//! [`ogilvie`] is the judge: A(ω) = A(∞) − (1/ω) ∫ K(t) sin ωt dt and
//! B(ω) = ∫ K(t) cos ωt dt must give the database back.

use nalgebra::Matrix6;

use super::HydroDatabase;

/// Sampled radiation impulse responses of one body.
#[derive(Debug, Clone, PartialEq)]
pub struct Irf {
    /// Sample interval, s.
    pub dt: f64,
    /// K(n dt), n = 0 … N (tapered), N·s/m², N·s/m, N·m·s per rad and s as by DOF pair.
    pub k: Vec<Matrix6<f64>>,
    /// The DOF pairs (influenced, radiating) with a non-negligible damping.
    pub pairs: Vec<(usize, usize)>,
    /// Tail exponent p used per pair (same order as `pairs`).
    pub tail_exponents: Vec<f64>,
}

/// Piecewise-linear nodes (ω, B) of one DOF pair, with the tail appended.
fn nodes(db: &HydroDatabase, i: usize, j: usize) -> (Vec<(f64, f64)>, f64) {
    let mut n: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    n.extend(
        db.omega
            .iter()
            .zip(&db.damping)
            .map(|(w, b)| (*w, b[(i, j)])),
    );
    let len = n.len();
    let (wn, bn) = n[len - 1];
    // Fit p on the last three points when they have one sign and decay.
    let mut p = 2.0;
    if len >= 4 {
        let (w1, b1) = n[len - 3];
        if b1 != 0.0 && bn != 0.0 && b1.signum() == bn.signum() && bn.abs() < b1.abs() {
            p = -((bn / b1).abs().ln()) / (wn / w1).ln();
        }
    }
    let p = p.clamp(2.0, 8.0);
    if bn != 0.0 {
        let mut w = wn;
        loop {
            w *= 1.05;
            let b = bn * (wn / w).powf(p);
            n.push((w, b));
            if b.abs() < 1e-4 * bn.abs() {
                break;
            }
        }
        // The last node goes to zero.
        let w_end = w * 1.05;
        n.push((w_end, 0.0));
    }
    (n, p)
}

/// (2/π) ∫ B(ω) cos(ωt) dω of a piecewise-linear B, exactly.
fn cosine_transform(nodes: &[(f64, f64)], t: f64) -> f64 {
    let mut sum = 0.0;
    for s in nodes.windows(2) {
        let ((a, ba), (b, bb)) = (s[0], s[1]);
        if b <= a {
            continue;
        }
        if t == 0.0 {
            sum += 0.5 * (ba + bb) * (b - a);
        } else {
            let slope = (bb - ba) / (b - a);
            let f = |w: f64, bw: f64| bw * (w * t).sin() / t + slope * (w * t).cos() / (t * t);
            sum += f(b, bb) - f(a, ba);
        }
    }
    2.0 / std::f64::consts::PI * sum
}

/// The impulse responses of a database sampled every `dt` (s) up to `memory` (s).
pub fn radiation_irf(db: &HydroDatabase, dt: f64, memory: f64) -> Irf {
    let n = (memory / dt).round().max(1.0) as usize;
    let peak = |i: usize, j: usize| {
        db.damping
            .iter()
            .map(|b| b[(i, j)].abs())
            .fold(0.0, f64::max)
    };
    let mut pairs = Vec::new();
    let mut tails = Vec::new();
    let mut node_sets = Vec::new();
    let big = |r: std::ops::Range<usize>| r.map(|k| peak(k, k)).fold(0.0, f64::max);
    let (t, r) = (big(0..3), big(3..6));
    for i in 0..6 {
        for j in 0..6 {
            // Negligible against its own DOFs' damping, or noise in its units (a cylinder's
            // yaw damping, 1e-12 N·m·s, whose impulse response would be fitted as if it were
            // a real one).
            let scale = (peak(i, i) * peak(j, j)).sqrt();
            if peak(i, j) > 1e-6 * scale
                && peak(i, j) > super::NOISE * super::unit_scale(t, r, i, j)
                && peak(i, j) > 0.0
            {
                let (nd, p) = nodes(db, i, j);
                pairs.push((i, j));
                tails.push(p);
                node_sets.push(nd);
            }
        }
    }
    let taper_start = 0.75 * n as f64;
    let k = (0..=n)
        .map(|s| {
            let t = s as f64 * dt;
            let w = if (s as f64) <= taper_start {
                1.0
            } else {
                let x = (s as f64 - taper_start) / (n as f64 - taper_start);
                0.5 * (1.0 + (std::f64::consts::PI * x).cos())
            };
            let mut m = Matrix6::zeros();
            for (&(i, j), nd) in pairs.iter().zip(&node_sets) {
                m[(i, j)] = w * cosine_transform(nd, t);
            }
            m
        })
        .collect();
    Irf {
        dt,
        k,
        pairs,
        tail_exponents: tails,
    }
}

/// Ogilvie's relations: A(ω) = A∞ − (1/ω) ∫ K sin ωt dt and B(ω) = ∫ K cos ωt dt over the
/// sampled (trapezoidal) K, at ω > 0.
pub fn ogilvie(irf: &Irf, a_inf: &Matrix6<f64>, omega: f64) -> (Matrix6<f64>, Matrix6<f64>) {
    let mut s = Matrix6::zeros();
    let mut c = Matrix6::zeros();
    let n = irf.k.len();
    for (m, k) in irf.k.iter().enumerate() {
        let t = m as f64 * irf.dt;
        let w = if m == 0 || m == n - 1 { 0.5 } else { 1.0 } * irf.dt;
        s += k * ((omega * t).sin() * w);
        c += k * ((omega * t).cos() * w);
    }
    (a_inf - s / omega, c)
}
