//! Dormand–Prince 5(4) with FSAL, two step-size controllers and dense output (model book §9).
//!
//! * [`Controller::NumericJs`] reproduces numeric.js's `dopri` (the one Vessel.js uses): absolute
//!   ∞-norm error, exponent 1/4, ×0.2 on rejection, growth ≤ 4, first step (t1 − t0)/10.
//! * [`Controller::Standard`] is the Hairer–Nørsett–Wanner controller: mixed tolerance, RMS norm,
//!   exponent 1/5, safety 0.9, factors in [0.2, 5].
//!
//! Dense output uses the quartic Hermite interpolant through the step ends and the midpoint
//! estimate of Shampine's coefficients. Running out of steps is an error (numeric.js silently
//! extrapolates, bug 34).

use crate::error::{Error, Result};

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights (propagated).
const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// Error weights b* − b.
const E: [f64; 7] = [
    -71.0 / 57600.0,
    0.0,
    71.0 / 16695.0,
    -71.0 / 1920.0,
    17253.0 / 339200.0,
    -22.0 / 525.0,
    1.0 / 40.0,
];
/// Midpoint dense-output weights (×½ applied below).
const BM: [f64; 7] = [
    6025192743.0 / 30085553152.0,
    0.0,
    51252292925.0 / 65400821598.0,
    -2691868925.0 / 45128329728.0,
    187940372067.0 / 1594534317056.0,
    -1776094331.0 / 19743644256.0,
    11237099.0 / 235043384.0,
];

/// Step-size control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Controller {
    /// numeric.js parity: absolute tolerance on the ∞-norm.
    NumericJs {
        /// Absolute tolerance.
        tol: f64,
    },
    /// Hairer–Nørsett–Wanner mixed tolerance.
    Standard {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

/// Integration options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The controller.
    pub controller: Controller,
    /// Maximum number of attempted steps.
    pub max_steps: usize,
    /// Largest step, s (∞ by default).
    pub h_max: f64,
}

impl Options {
    /// numeric.js defaults: tol 1e-6, 1000 iterations.
    pub fn numeric_js(tol: f64, max_steps: usize) -> Self {
        Options {
            controller: Controller::NumericJs { tol },
            max_steps,
            h_max: f64::INFINITY,
        }
    }

    /// Standard controller with the given tolerances and 1e6 steps.
    pub fn standard(rtol: f64, atol: f64) -> Self {
        Options {
            controller: Controller::Standard { rtol, atol },
            max_steps: 1_000_000,
            h_max: f64::INFINITY,
        }
    }
}

/// One accepted step with what dense output needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Step<const N: usize> {
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t1: f64,
    /// State at t0.
    pub y0: [f64; N],
    /// State at t1.
    pub y1: [f64; N],
    /// Derivative at t0.
    pub f0: [f64; N],
    /// Derivative at t1.
    pub f1: [f64; N],
    /// Midpoint estimate.
    pub ymid: [f64; N],
}

/// The result of an integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<const N: usize> {
    /// Accepted steps in order.
    pub steps: Vec<Step<N>>,
    /// Attempted steps (accepted + rejected).
    pub iterations: usize,
    /// Rejected steps.
    pub rejected: usize,
}

impl<const N: usize> Solution<N> {
    /// Final state.
    pub fn last(&self) -> [f64; N] {
        self.steps.last().map_or([0.0; N], |s| s.y1)
    }

    /// Dense output at t within the integrated range (clamped to it).
    pub fn at(&self, t: f64) -> [f64; N] {
        let i = self
            .steps
            .partition_point(|s| s.t1 < t)
            .min(self.steps.len() - 1);
        let s = &self.steps[i];
        let (x0, x1) = (s.t0, s.t1);
        let x = t.clamp(x0, x1);
        if x == x1 {
            return s.y1;
        }
        let xh = 0.5 * (x0 + x1);
        let w0 = (x - x1).powi(2) * (x - xh) / ((x0 - x1).powi(2) * (x0 - xh));
        let w1 = (x - x0).powi(2) * (x - x1).powi(2) / ((x0 - xh).powi(2) * (x1 - xh).powi(2));
        let w2 = (x - x0).powi(2) * (x - xh) / ((x1 - x0).powi(2) * (x1 - xh));
        let w3 = (x - x0) * (x - x1).powi(2) * (x - xh) / ((x0 - x1).powi(2) * (x0 - xh));
        let w4 = (x - x1) * (x - x0).powi(2) * (x - xh) / ((x0 - x1).powi(2) * (x1 - xh));
        let mut y = [0.0; N];
        for (k, yk) in y.iter_mut().enumerate() {
            let p = s.f0[k] - s.y0[k] * (1.0 / (x0 - xh) + 2.0 / (x0 - x1));
            let q = s.f1[k] - s.y1[k] * (1.0 / (x1 - xh) + 2.0 / (x1 - x0));
            *yk = w0 * s.y0[k] + w1 * s.ymid[k] + w2 * s.y1[k] + w3 * p + w4 * q;
        }
        y
    }
}

/// Integrates y' = f(t, y) from t0 to t1.
pub fn integrate<const N: usize, F>(
    mut f: F,
    t0: f64,
    t1: f64,
    y0: [f64; N],
    opts: &Options,
) -> Result<Solution<N>>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    if t1.is_nan() || t0.is_nan() || t1 <= t0 || !y0.iter().all(|v| v.is_finite()) {
        return Err(Error::input(
            "dopri",
            "need t1 > t0 and a finite initial state",
        ));
    }
    let mut t = t0;
    let mut y = y0;
    let mut h = ((t1 - t0) / 10.0).min(opts.h_max);
    let mut k = [[0.0; N]; 7];
    k[0] = f(t, &y);
    let mut sol = Solution {
        steps: Vec::new(),
        iterations: 0,
        rejected: 0,
    };
    while t < t1 {
        if sol.iterations >= opts.max_steps {
            return Err(Error::Simulation(format!(
                "Dormand–Prince: {} steps used before reaching t = {t1} (at t = {t})",
                opts.max_steps
            )));
        }
        sol.iterations += 1;
        if t + h > t1 {
            h = t1 - t;
        }
        for s in 1..7 {
            let mut ys = y;
            for (j, kj) in k.iter().enumerate().take(s) {
                let a = A[s][j];
                if a != 0.0 {
                    for i in 0..N {
                        ys[i] += h * a * kj[i];
                    }
                }
            }
            k[s] = f(t + C[s] * h, &ys);
        }
        let mut y1 = y;
        let mut err = [0.0; N];
        for i in 0..N {
            let mut acc = 0.0;
            let mut e = 0.0;
            for s in 0..7 {
                acc += B[s] * k[s][i];
                e += E[s] * k[s][i];
            }
            y1[i] += h * acc;
            err[i] = h * e;
        }
        // Error measure and step factor.
        let (accept, factor) = match opts.controller {
            Controller::NumericJs { tol } => {
                let e = err.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if e > tol {
                    (false, 0.2 * (tol / e).powf(0.25))
                } else if e == 0.0 {
                    (true, 4.0)
                } else {
                    (true, (0.8 * (tol / e).powf(0.25)).min(4.0))
                }
            }
            Controller::Standard { rtol, atol } => {
                let mut s2 = 0.0;
                for i in 0..N {
                    let sc = atol + rtol * y[i].abs().max(y1[i].abs());
                    s2 += (err[i] / sc).powi(2);
                }
                let e = (s2 / N as f64).sqrt();
                let fac = if e == 0.0 {
                    5.0
                } else {
                    (0.9 * e.powf(-0.2)).clamp(0.2, 5.0)
                };
                (e <= 1.0, fac)
            }
        };
        if !y1.iter().all(|v| v.is_finite()) {
            return Err(Error::Simulation(format!(
                "Dormand–Prince: non-finite state at t = {t}"
            )));
        }
        if !accept {
            sol.rejected += 1;
            h *= factor;
            if t + h == t {
                return Err(Error::Simulation(format!(
                    "Dormand–Prince: step size became too small at t = {t}"
                )));
            }
            continue;
        }
        let mut ymid = y;
        for i in 0..N {
            let mut acc = 0.0;
            for s in 0..7 {
                acc += 0.5 * BM[s] * k[s][i];
            }
            ymid[i] += h * acc;
        }
        let t_new = if t + h >= t1 { t1 } else { t + h };
        sol.steps.push(Step {
            t0: t,
            t1: t_new,
            y0: y,
            y1,
            f0: k[0],
            f1: k[6],
            ymid,
        });
        t = t_new;
        y = y1;
        k[0] = k[6];
        h = (h * factor).min(opts.h_max);
    }
    Ok(sol)
}
