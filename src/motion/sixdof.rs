//! Fossen's 6-DOF equations of motion for a free-floating hull (model book §8, corrected):
//! (M_RB + M_A) ν̇ + C_RB(ν) ν + C_A(ν) ν + D ν + D_q |ν| ν + C (η − η_eq) = 0,  η̇ = J(η) ν.
//!
//! Body frame at the CG, axes as the ship frame (x forward, y port, z up); η = (x, y, z, φ, θ,
//! ψ) in the world with ZYX Euler angles (roll port-up, pitch bow-down, yaw bow-to-port
//! positive). C_RB and C_A are in Kirchhoff form (skew-symmetric); restoring is linear about the
//! equilibrium with C33 = ρ g Awp, C44 = ρ g ∇ GMt, C55 = ρ g ∇ GMl and C35 = C53 = −ρ g Awp
//! (x_F − x_G).
//!
//! Box-barge added mass, the set keel uses by default (state it in outputs): surge 0.1 m (MSS);
//! sway ½ ρ C_A π T² L with the DNV 2-D rectangle coefficient for a = T, b = B/2; heave ρ B T L
//! (Jensen's assumption: added mass equal to the displaced mass, ω₃ = sqrt(g/2T)); roll 0.15 I44
//! (Vessel.js); pitch A33 L²/12 and yaw A22 L²/12 (strip theory).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::dopri::{Options, Solution, integrate};
use crate::error::Result;

/// DNV-RP-H103 2-D added-mass coefficient of a rectangle, interpolated linearly in a/b.
pub fn dnv_rectangle_ca(a_over_b: f64) -> f64 {
    const T: [(f64, f64); 7] = [
        (0.1, 2.23),
        (0.2, 1.98),
        (0.5, 1.70),
        (1.0, 1.51),
        (2.0, 1.36),
        (5.0, 1.21),
        (10.0, 1.14),
    ];
    let r = a_over_b.clamp(T[0].0, T[6].0);
    for w in T.windows(2) {
        if r <= w[1].0 {
            return w[0].1 + (w[1].1 - w[0].1) * (r - w[0].0) / (w[1].0 - w[0].0);
        }
    }
    T[6].1
}

/// Diagonal added mass (kg and kg·m²) of a box barge L × B × T with roll inertia `i44`.
pub fn box_barge_added_mass(l: f64, b: f64, t: f64, rho: f64, i44: f64) -> [f64; 6] {
    let m = rho * l * b * t;
    let a22_2d = 0.5 * rho * dnv_rectangle_ca(t / (b / 2.0)) * std::f64::consts::PI * t * t;
    let a33 = rho * b * t * l;
    [
        0.1 * m,
        a22_2d * l,
        a33,
        0.15 * i44,
        a33 * l * l / 12.0,
        a22_2d * l * l * l / 12.0,
    ]
}

/// The linear model's data.
#[derive(Debug, Clone, PartialEq)]
pub struct SixDof {
    /// Rigid-body mass, kg.
    pub mass: f64,
    /// Inertia about the CG, body axes, kg·m².
    pub inertia: Matrix3<f64>,
    /// Added mass matrix, body frame at the CG.
    pub added_mass: Matrix6<f64>,
    /// Linear damping matrix.
    pub damping: Matrix6<f64>,
    /// Quadratic damping coefficients per DOF (force = d_q |ν| ν).
    pub quadratic_damping: Vector6<f64>,
    /// Restoring matrix about the equilibrium.
    pub restoring: Matrix6<f64>,
}

/// S(a) b = a × b.
fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Kirchhoff Coriolis–centripetal matrix of a 6×6 inertia M at velocity ν.
fn coriolis(m: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let p = m * nu;
    let a1 = Vector3::new(p[0], p[1], p[2]);
    let a2 = Vector3::new(p[3], p[4], p[5]);
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(&a1)));
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-skew(&a1)));
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-skew(&a2)));
    c
}

/// Euler-angle kinematics J(η) (ZYX).
fn kinematics(phi: f64, theta: f64, psi: f64) -> Matrix6<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let j1 = Matrix3::new(
        cp * ct,
        -sp * cf + cp * st * sf,
        sp * sf + cp * cf * st,
        sp * ct,
        cp * cf + sf * st * sp,
        -cp * sf + st * sp * cf,
        -st,
        ct * sf,
        ct * cf,
    );
    let tt = st / ct;
    let j2 = Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf / ct, cf / ct);
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&j1);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&j2);
    j
}

impl SixDof {
    /// Rigid-body inertia matrix at the CG.
    pub fn m_rb(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        for i in 0..3 {
            m[(i, i)] = self.mass;
        }
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia);
        m
    }

    /// Uncoupled natural periods T_j = 2π sqrt((M_jj + A_jj)/C_jj), s (None without restoring).
    pub fn natural_periods(&self) -> [Option<f64>; 6] {
        let m = self.m_rb() + self.added_mass;
        std::array::from_fn(|j| {
            let c = self.restoring[(j, j)];
            (c > 0.0).then(|| 2.0 * std::f64::consts::PI * (m[(j, j)] / c).sqrt())
        })
    }

    /// Uncoupled damping ratios ζ_j = B_jj / (2 sqrt(C_jj (M_jj + A_jj))).
    pub fn damping_ratios(&self) -> [Option<f64>; 6] {
        let m = self.m_rb() + self.added_mass;
        std::array::from_fn(|j| {
            let c = self.restoring[(j, j)];
            (c > 0.0).then(|| self.damping[(j, j)] / (2.0 * (c * m[(j, j)]).sqrt()))
        })
    }

    /// State derivative for [η − η_eq (6), ν (6)].
    pub fn rhs(&self, y: &[f64; 12]) -> [f64; 12] {
        let eta = Vector6::from_column_slice(&y[0..6]);
        let nu = Vector6::from_column_slice(&y[6..12]);
        let m = self.m_rb() + self.added_mass;
        let quad = self
            .quadratic_damping
            .component_mul(&nu.abs())
            .component_mul(&nu);
        let force = -(coriolis(&self.m_rb(), &nu) + coriolis(&self.added_mass, &nu)) * nu
            - self.damping * nu
            - quad
            - self.restoring * eta;
        let nu_dot = m.lu().solve(&force).unwrap_or_else(Vector6::zeros);
        let eta_dot = kinematics(y[3], y[4], y[5]) * nu;
        let mut out = [0.0; 12];
        out[..6].copy_from_slice(eta_dot.as_slice());
        out[6..].copy_from_slice(nu_dot.as_slice());
        out
    }

    /// Free decay from an initial offset η₀ − η_eq at rest, integrated to `duration` (s).
    pub fn free_decay(
        &self,
        eta0: [f64; 6],
        duration: f64,
        opts: &Options,
    ) -> Result<Solution<12>> {
        let mut y0 = [0.0; 12];
        y0[..6].copy_from_slice(&eta0);
        integrate(|_, y| self.rhs(y), 0.0, duration, y0, opts)
    }
}
