//! Frequency-domain hydrodynamics of one body from a BEM solver: a [`HydroDatabase`], its
//! readers (Capytaine NetCDF in both flavours, WAMIT `.1 .3 .3fk .3sc .hst`) and the radiation
//! impulse response ([`irf`]).
//!
//! **Conventions, normalised on reading** (readers convert on the way in):
//! - Time: keel's, x(t) = Re[X e^{+iωt}] — the wave ζ = a cos(ωt − k·x − φ) is
//!   Re[a e^{−iφ} e^{−ik·x} e^{iωt}]. Capytaine writes Re[X e^{−iωt}], so its complex values are
//!   conjugated; WAMIT already uses e^{+iωt}.
//! - DOF order surge, sway, heave, roll, pitch, yaw; matrices are `[influenced][radiating]`
//!   (`[force or moment][motion]`); SI units (kg, kg·m, kg·m², N·s/m, …, N/m, N·m/rad).
//! - Excitation X(ω, β) is the force per metre of wave amplitude, phase-referenced to the
//!   incident wave's elevation at the database's origin (x = y = 0 of its frame), about the
//!   reference point; β is the direction the waves travel, from +x towards +y, in radians.
//! - Frequencies ω are the finite positive ones, increasing; A(0) and A(∞) are kept apart.
//! - The reference point (rotation centre) is in the database's frame, m.
//!
//! **Moving the reference point** from P to Q ([`HydroDatabase::about`]): with r = P − Q, the
//! motion of P is ξ_P = H ξ_Q with `H = [[I, −[r]×], [0, I]]`, and a force at P is the force
//! Hᵀ F at Q (the moment gains r × F), so A_Q = Hᵀ A_P H, B_Q = Hᵀ B_P H and X_Q = Hᵀ X_P. The
//! hydrostatic stiffness is not moved that way (it holds gravity terms of the mass
//! distribution): a database whose stiffness is used must have its reference point at the CG.

pub mod irf;
pub mod netcdf;
pub mod state_space;
pub mod wamit;

use std::path::Path;

use nalgebra::{Complex, Matrix3, Matrix6, Vector3};

use crate::error::{Error, Result, shown};

/// Largest magnitude of any coefficient accepted (SI units): beyond every real hull
/// (a 400 m ship's pitch added inertia is about 1e12 kg·m²).
pub const MAX_COEFFICIENT: f64 = 1e15;

/// Most finite frequencies accepted in a database.
pub const MAX_FREQUENCIES: usize = 2000;

/// Most headings accepted in a database.
pub const MAX_HEADINGS: usize = 720;

/// Names of the six degrees of freedom, in keel's order.
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// Complex excitation per DOF (N/m, N·m/m per metre of wave amplitude).
pub type Excitation6 = [Complex<f64>; 6];

/// Excitation forces on the (ω, β) grid: `[omega index][heading index]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationTable {
    /// Total excitation (Froude–Krylov plus diffraction).
    pub total: Vec<Vec<Excitation6>>,
    /// The Froude–Krylov part, where the file has it.
    pub froude_krylov: Option<Vec<Vec<Excitation6>>>,
    /// The diffraction (scattering) part, where the file has it.
    pub diffraction: Option<Vec<Vec<Excitation6>>>,
}

/// Hydrodynamic coefficients of one body, in keel's conventions (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct HydroDatabase {
    /// Where it was read from (for messages).
    pub source: String,
    /// Finite frequencies, rad/s, increasing.
    pub omega: Vec<f64>,
    /// Added mass A(ω) at each frequency.
    pub added_mass: Vec<Matrix6<f64>>,
    /// Radiation damping B(ω) at each frequency.
    pub damping: Vec<Matrix6<f64>>,
    /// A(0), where present.
    pub added_mass_zero: Option<Matrix6<f64>>,
    /// A(∞), where present.
    pub added_mass_infinite: Option<Matrix6<f64>>,
    /// Wave headings of the excitation, rad, increasing.
    pub headings: Vec<f64>,
    /// Excitation on the (ω, β) grid, where present.
    pub excitation: Option<ExcitationTable>,
    /// Hydrostatic stiffness C about the reference point, where given.
    pub stiffness: Option<Matrix6<f64>>,
    /// Inertia matrix about the reference point, where given.
    pub inertia: Option<Matrix6<f64>>,
    /// Water density, kg/m³.
    pub rho: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
    /// Water depth, m (`None`: deep water).
    pub depth: Option<f64>,
    /// Reference point (rotation centre) in the database's frame, m.
    pub reference_point: Vector3<f64>,
    /// What the reader took without the file saying it (each names the file), for the
    /// command or the run to report.
    pub warnings: Vec<String>,
}

/// Reads a database in any of the three forms and checks it: a NetCDF file (either flavour,
/// told apart from WAMIT text by its first bytes, `CDF` or `\x89HDF`), or a WAMIT set named by
/// its `.1` file or its stem (with `wamit` for what WAMIT files do not say).
pub fn load_with(path: &Path, wamit: &wamit::WamitOptions) -> Result<HydroDatabase> {
    let file = path.display().to_string();
    // Only regular files are opened (a FIFO or a device would block or never end).
    if let Ok(m) = std::fs::metadata(path)
        && !m.is_file()
    {
        return Err(Error::spec(&file, "file", "expected a regular file"));
    }
    let named_nc = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("nc"));
    if named_nc && !path.exists() {
        // (Not a WAMIT stem: it was reported as a missing `NAME.nc.1`.)
        return Err(Error::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    if named_nc && path.exists() && !is_netcdf(path) {
        return Err(Error::spec(
            &file,
            "file",
            "not a NetCDF file: expected the CDF (NetCDF-3) or HDF5 (NetCDF-4) signature",
        ));
    }
    let mut db = if is_netcdf(path) {
        netcdf::read(path)?
    } else {
        // Neither NetCDF nor a WAMIT file or stem (a spec given by mistake, say): said as such
        // rather than as a missing `NAME.json.1`.
        let wamit_named = path
            .extension()
            .and_then(|e| e.to_str())
            .is_none_or(|e| wamit::EXTENSIONS.contains(&e));
        if path.is_file() && !wamit_named {
            return Err(Error::spec(
                &file,
                "file",
                "expected a NetCDF database (.nc) or a WAMIT set (its .1 file or its stem)",
            ));
        }
        wamit::read_with(path, wamit)?
    };
    db.check()?;
    let doubtful = [db.asymmetry(), db.negative_added_mass()].concat();
    db.warnings.extend(doubtful);
    Ok(db)
}

/// [`load_with`] with WAMIT's defaults (ρ = 1025 kg/m³, g = 9.81 m/s², L = 1 m, reference point
/// at the origin).
pub fn load(path: &Path) -> Result<HydroDatabase> {
    load_with(path, &wamit::WamitOptions::default())
}

/// Whether a file starts as NetCDF-3 (`CDF`) or HDF5 (`\x89HDF`) does (it is opened and
/// read: call it on a regular file, not a FIFO).
pub fn is_netcdf(path: &Path) -> bool {
    use std::io::Read;
    let mut head = [0u8; 4];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && (head.starts_with(b"CDF") || head == *b"\x89HDF")
}

fn lerp6(a: &Excitation6, b: &Excitation6, f: f64) -> Excitation6 {
    std::array::from_fn(|j| a[j] + (b[j] - a[j]) * f)
}

/// Index i and fraction f with x between xs[i] and xs[i+1] (clamped to the ends).
fn bracket(xs: &[f64], x: f64) -> (usize, f64) {
    if xs.len() < 2 || x <= xs[0] {
        return (0, 0.0);
    }
    let n = xs.len();
    if x >= xs[n - 1] {
        return (n - 2, 1.0);
    }
    let i = xs.partition_point(|v| *v <= x).saturating_sub(1).min(n - 2);
    (i, (x - xs[i]) / (xs[i + 1] - xs[i]))
}

/// The skew matrix `[r]×` with `[r]× v = r × v`.
fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// The motion transfer H from point Q to P = Q + r: ξ_P = H ξ_Q.
pub fn transfer(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut h = Matrix6::identity();
    h.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(r)));
    h
}

/// A limit of the added mass (`which`, ω = 0 or ∞) if it is finite; one with a value that is
/// not a number (a solver's limit it could not evaluate) is dropped with a warning.
fn finite_limit(
    a: Option<Matrix6<f64>>,
    which: &str,
    file: &str,
    warnings: &mut Vec<String>,
) -> Option<Matrix6<f64>> {
    match a {
        Some(m) if m.iter().any(|v| v.is_nan()) => {
            warnings.push(format!(
                "{file}: the added mass at {which} is not a number (a limit the solver could not evaluate, as Capytaine cannot at ω = 0 in water of finite depth): not used"
            ));
            None
        }
        other => other,
    }
}

/// The six DOFs, for the checks of a whole matrix.
const ALL_DOFS: [usize; 6] = [0, 1, 2, 3, 4, 5];

/// The pairs (i, j), i < j, of `dofs`.
fn pairs_above_diagonal(dofs: &[usize]) -> impl Iterator<Item = (usize, usize)> + '_ {
    dofs.iter()
        .enumerate()
        .flat_map(move |(k, &i)| dofs[k + 1..].iter().map(move |&j| (i, j)))
}

/// How far `m[i][j]` and `m[j][i]` of a matrix in keel's DOF order may differ before it counts:
/// 5 % of √|m_ii m_jj|, and never less than 1e-8 of the matrix's own scale in those units (the
/// largest translational diagonal for a pair of translations, the largest rotational one for
/// rotations, their geometric mean for a mixed pair), below which a solver's values are noise
/// (a vertical cylinder's yaw terms come out near 1e-12).
fn significant(m: &Matrix6<f64>, i: usize, j: usize) -> f64 {
    let big = |r: std::ops::Range<usize>| r.map(|k| m[(k, k)].abs()).fold(0.0, f64::max);
    0.05 * (m[(i, i)] * m[(j, j)]).abs().sqrt() + NOISE * unit_scale(big(0..3), big(3..6), i, j)
}

/// Below this fraction of its units' scale ([`unit_scale`]) a BEM coefficient is the solver's
/// noise (a vertical cylinder's yaw terms are about 1e-18 of its pitch ones).
pub const NOISE: f64 = 1e-8;

/// The scale of coefficient (i, j) in its own units, from `t` and `r`, the largest
/// translational and rotational diagonal magnitudes: `t` for a pair of translations, `r` for
/// rotations, √(t r) for a mixed pair.
pub fn unit_scale(t: f64, r: f64, i: usize, j: usize) -> f64 {
    match (i < 3, j < 3) {
        (true, true) => t,
        (false, false) => r,
        _ => (t * r).sqrt(),
    }
}

impl HydroDatabase {
    /// Warnings of the matrices that are not symmetric to 5 % of √|M_ii M_jj| (and beyond the
    /// solver's noise, 1e-8 of the scale of their units), one per quantity with the worst
    /// pair: a BEM solver's couplings on a
    /// coarse mesh differ by several % (Capytaine's sway–roll damping of a box about its CG by
    /// 5–40 % of √(B22 B44), the roll damping being small: B24 and B42 a factor of 10 apart).
    /// They are used as given.
    pub fn asymmetry(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut look = |what: &str, ms: &mut dyn Iterator<Item = (String, &Matrix6<f64>)>| {
            // The matrices with a pair beyond the allowance, and the worst pair: its ratio to
            // the allowance, where, i, j, M_ij, M_ji, √|M_ii M_jj|.
            let mut count = 0;
            type Worst = (f64, String, usize, usize, f64, f64, f64);
            let mut worst: Option<Worst> = None;
            for (at, m) in ms {
                let mut here = false;
                for (i, j) in pairs_above_diagonal(&ALL_DOFS) {
                    let (a, b) = (m[(i, j)], m[(j, i)]);
                    let ratio = (a - b).abs() / significant(m, i, j);
                    if ratio > 1.0 {
                        here = true;
                        if worst.as_ref().is_none_or(|w| ratio > w.0) {
                            let bound = (m[(i, i)] * m[(j, j)]).abs().sqrt();
                            worst = Some((ratio, at.clone(), i, j, a, b, bound));
                        }
                    }
                }
                count += usize::from(here);
            }
            if let Some((_, at, i, j, a, b, bound)) = worst {
                out.push(format!(
                    "{}: {what}: not symmetric to 5 % of √|M_ii M_jj| in {count} matrix(es); the worst pair, at {at}: [{i}][{j}] = {a:.6e} and [{j}][{i}] = {b:.6e}, {:.1} % of √|M_ii M_jj| = {bound:.6e} apart: used as given (a BEM mesh's discretisation error: a coarse mesh's couplings differ so)",
                    self.source,
                    100.0 * (a - b).abs() / bound
                ));
            }
        };
        let omega = |i: usize| format!("omega={}", self.omega[i]);
        let mut a = self
            .added_mass
            .iter()
            .enumerate()
            .map(|(i, m)| (omega(i), m))
            .chain(
                self.added_mass_zero
                    .iter()
                    .map(|m| ("omega=0".to_string(), m)),
            )
            .chain(
                self.added_mass_infinite
                    .iter()
                    .map(|m| ("omega=inf".to_string(), m)),
            );
        look("added_mass", &mut a);
        let mut b = self.damping.iter().enumerate().map(|(i, m)| (omega(i), m));
        look("radiation_damping", &mut b);
        out
    }

    /// Warnings of diagonal added masses below zero (beyond the solver's noise), one per DOF:
    /// possible near the resonance of water trapped in a moonpool or a gap, more often a
    /// mesh's error, and a run's added mass then is what the database gives.
    pub fn negative_added_mass(&self) -> Vec<String> {
        let mut out = Vec::new();
        let big = |r: std::ops::Range<usize>| {
            self.added_mass
                .iter()
                .flat_map(|a| r.clone().map(move |k| a[(k, k)].abs()))
                .fold(0.0, f64::max)
        };
        let (t, r) = (big(0..3), big(3..6));
        for j in 0..6 {
            let scale = self
                .added_mass
                .iter()
                .map(|a| a[(j, j)].abs())
                .fold(0.0, f64::max);
            // Below its own scale, and beyond the solver's noise in its units (a cylinder's
            // yaw added mass is ±1e-12 of its pitch one).
            let floor = (1e-6 * scale).max(NOISE * unit_scale(t, r, j, j));
            let below: Vec<usize> = (0..self.omega.len())
                .filter(|&k| self.added_mass[k][(j, j)] < -floor)
                .collect();
            if let Some(&k) = below.iter().min_by(|&&a, &&b| {
                self.added_mass[a][(j, j)].total_cmp(&self.added_mass[b][(j, j)])
            }) {
                out.push(format!(
                    "{}: added_mass: the {} diagonal [{j}][{j}] is negative at {} of {} frequencies (the least {:.4e} at omega={}): possible near a resonance of water trapped in a moonpool or a gap, more often a mesh's error; used as given",
                    self.source,
                    DOF_NAMES[j],
                    below.len(),
                    self.omega.len(),
                    self.added_mass[k][(j, j)],
                    self.omega[k]
                ));
            }
        }
        out
    }

    /// Checks shapes, finiteness, increasing frequencies and headings, the symmetry of the
    /// matrices (a pair further apart than √|M_ii M_jj| is refused: see [`Self::asymmetry`]
    /// for the smaller differences of a coarse mesh), and ρ, g; errors
    /// name the source and the quantity.
    pub fn check(&self) -> Result<()> {
        let e = |what: &str, why: String| Error::spec(&self.source, what, why);
        if !(self.rho.is_finite() && (1.0..=1e5).contains(&self.rho)) {
            return Err(e(
                "rho",
                format!("expected 1 to 1e5 kg/m³, found {}", self.rho),
            ));
        }
        if !(self.g.is_finite() && (0.1..=100.0).contains(&self.g)) {
            return Err(e(
                "g",
                format!("expected 0.1 to 100 m/s², found {}", self.g),
            ));
        }
        // Bounds on the work an input can ask for: impulse responses cost frequencies × samples
        // per DOF pair, excitation frequencies × headings per wave component.
        if self.omega.len() > MAX_FREQUENCIES || self.headings.len() > MAX_HEADINGS {
            return Err(e(
                "omega",
                format!(
                    "{} frequencies and {} headings: at most {MAX_FREQUENCIES} and {MAX_HEADINGS}",
                    self.omega.len(),
                    self.headings.len()
                ),
            ));
        }
        if self.excitation.is_some() && self.headings.is_empty() {
            // (An empty WAMIT .3 file made one, and a run then failed on its first wave.)
            return Err(e(
                "headings",
                "excitation data without a heading: expected at least one".to_string(),
            ));
        }
        if self.omega.len() < 2 {
            return Err(e(
                "omega",
                format!(
                    "expected at least two finite frequencies, found {}",
                    self.omega.len()
                ),
            ));
        }
        for (i, w) in self.omega.windows(2).enumerate() {
            if !(w[0].is_finite() && w[1].is_finite() && w[0] > 0.0 && w[1] > w[0]) {
                return Err(e(
                    &format!("omega[{}]", i + 1),
                    format!(
                        "frequencies must be finite, positive and increasing: {} then {}",
                        w[0], w[1]
                    ),
                ));
            }
        }
        if self.added_mass.len() != self.omega.len() || self.damping.len() != self.omega.len() {
            return Err(e(
                "added_mass",
                format!(
                    "expected one matrix per frequency ({}), found {} added-mass and {} damping matrices",
                    self.omega.len(),
                    self.added_mass.len(),
                    self.damping.len()
                ),
            ));
        }
        let matrix = |name: &str, m: &Matrix6<f64>, dofs: &[usize]| -> Result<()> {
            if let Some(k) = m.iter().position(|v| !v.is_finite()) {
                return Err(e(
                    name,
                    format!("non-finite value at [{}][{}]", k % 6, k / 6),
                ));
            }
            if let Some(k) = m.iter().position(|v| v.abs() > MAX_COEFFICIENT) {
                return Err(e(
                    name,
                    format!(
                        "{:.3e} at [{}][{}] is beyond ±{MAX_COEFFICIENT:e} (SI units expected)",
                        m[(k % 6, k / 6)],
                        k % 6,
                        k / 6
                    ),
                ));
            }
            // A BEM solver's matrices are symmetric to its discretisation error: up to 40 % of
            // √|M_ii M_jj| for the couplings of a coarse mesh (warned of: see `asymmetry`). A
            // pair further apart than √|M_ii M_jj|, the most a coupling of a positive matrix
            // can be, is not that but data in error (its two DOF dimensions in another order
            // or sign, a value mistyped).
            for (i, j) in pairs_above_diagonal(dofs) {
                let (a, b) = (m[(i, j)], m[(j, i)]);
                let d = (a - b).abs();
                if d > significant(m, i, j) && d > (m[(i, i)] * m[(j, j)]).abs().sqrt() {
                    return Err(e(
                        name,
                        format!(
                            "not symmetric: [{i}][{j}] = {a:.6e} and [{j}][{i}] = {b:.6e} differ by more than √|[{i}][{i}]·[{j}][{j}]| = {:.6e} (a BEM solver's matrices are symmetric to its discretisation error, some 40 % of that at most): its two DOF dimensions may differ in order or in sign",
                            (m[(i, i)] * m[(j, j)]).abs().sqrt()
                        ),
                    ));
                }
            }
            Ok(())
        };
        let bscale = self
            .damping
            .iter()
            .flat_map(|b| (0..6).map(move |j| b[(j, j)].abs()))
            .fold(0.0, f64::max);
        for (i, (a, b)) in self.added_mass.iter().zip(&self.damping).enumerate() {
            matrix(
                &format!("added_mass[omega={}]", self.omega[i]),
                a,
                &ALL_DOFS,
            )?;
            matrix(
                &format!("radiation_damping[omega={}]", self.omega[i]),
                b,
                &ALL_DOFS,
            )?;
            // Radiation damping takes energy out: its diagonal cannot be negative (beyond
            // the solver's noise).
            if let Some(j) = (0..6).find(|&j| b[(j, j)] < -1e-6 * bscale) {
                return Err(e(
                    &format!("radiation_damping[omega={}]", self.omega[i]),
                    format!(
                        "[{j}][{j}] = {:.6e} is negative: radiation damping must take energy out",
                        b[(j, j)]
                    ),
                ));
            }
        }
        if let Some(a) = &self.added_mass_zero {
            matrix("added_mass[omega=0]", a, &ALL_DOFS)?;
        }
        if let Some(a) = &self.added_mass_infinite {
            matrix("added_mass[omega=inf]", a, &ALL_DOFS)?;
        }
        if let Some(c) = &self.stiffness {
            // Symmetric in heave, roll and pitch only: WAMIT's and Capytaine's stiffness also
            // hold gravity terms such as C46 = −ρ g ∇ x_B + m g x_G, with C64 = 0.
            matrix("hydrostatic_stiffness", c, &[2, 3, 4])?;
        }
        if let Some(m) = &self.inertia {
            matrix("inertia_matrix", m, &ALL_DOFS)?;
            // A body's mass and moments of inertia are positive.
            if let Some(j) = (0..6).find(|&j| m[(j, j)].is_nan() || m[(j, j)] <= 0.0) {
                return Err(e(
                    "inertia_matrix",
                    format!(
                        "expected a positive mass or moment of inertia on the diagonal, found {} at [{j}][{j}]",
                        m[(j, j)]
                    ),
                ));
            }
        }
        if let Some(x) = &self.excitation {
            if let Some(h) = self
                .headings
                .iter()
                .find(|h| !(h.is_finite() && h.abs() <= 2.0 * std::f64::consts::PI + 1e-9))
            {
                return Err(e(
                    "wave_direction",
                    format!(
                        "expected headings within ±2π rad (±360°), found {h} rad ({}°)",
                        shown(h.to_degrees())
                    ),
                ));
            }
            for (i, h) in self.headings.windows(2).enumerate() {
                if h[1].partial_cmp(&h[0]) != Some(std::cmp::Ordering::Greater) {
                    return Err(e(
                        &format!("wave_direction[{}]", i + 1),
                        "headings must be increasing".into(),
                    ));
                }
            }
            let tables = [
                Some(("excitation_force", &x.total)),
                x.froude_krylov.as_ref().map(|t| ("Froude_Krylov_force", t)),
                x.diffraction.as_ref().map(|t| ("diffraction_force", t)),
            ];
            for (name, t) in tables.into_iter().flatten() {
                if t.len() != self.omega.len()
                    || t.iter().any(|row| row.len() != self.headings.len())
                {
                    return Err(e(
                        name,
                        format!(
                            "expected {} frequencies × {} headings",
                            self.omega.len(),
                            self.headings.len()
                        ),
                    ));
                }
                for (i, row) in t.iter().enumerate() {
                    for (k, f) in row.iter().enumerate() {
                        if f.iter().any(|c| {
                            !(c.re.is_finite() && c.im.is_finite()) || c.norm() > MAX_COEFFICIENT
                        }) {
                            return Err(e(
                                name,
                                format!(
                                    "non-finite or out-of-range (beyond {MAX_COEFFICIENT:e}) value at omega = {} rad/s, heading {}°",
                                    self.omega[i],
                                    self.headings[k].to_degrees()
                                ),
                            ));
                        }
                    }
                }
            }
        }
        if !self.reference_point.iter().all(|v| v.is_finite()) {
            return Err(e("rotation_center", "non-finite reference point".into()));
        }
        if let Some(v) = self.reference_point.iter().find(|v| v.abs() > 1e5) {
            return Err(e(
                "rotation_center",
                format!(
                    "expected coordinates within ±100 km of the database's origin, found {v} m"
                ),
            ));
        }
        Ok(())
    }

    /// A(ω) and B(ω), linearly interpolated between grid points (held at the ends; below the
    /// first frequency A goes linearly to A(0) when it is given and B to 0).
    pub fn at(&self, omega: f64) -> (Matrix6<f64>, Matrix6<f64>) {
        let w0 = self.omega[0];
        if omega < w0 {
            let f = (omega / w0).max(0.0);
            let a = match &self.added_mass_zero {
                Some(a0) => a0 + (self.added_mass[0] - a0) * f,
                None => self.added_mass[0],
            };
            return (a, self.damping[0] * f);
        }
        let (i, f) = bracket(&self.omega, omega);
        (
            self.added_mass[i] + (self.added_mass[i + 1] - self.added_mass[i]) * f,
            self.damping[i] + (self.damping[i + 1] - self.damping[i]) * f,
        )
    }

    /// The excitation at frequency ω (rad/s) and heading β (rad), linearly interpolated in ω
    /// (held at the ends of the grid) and in β. A database whose headings span at most
    /// [0, π] is taken to be of a port–starboard symmetric hull: β in (π, 2π) is mirrored
    /// (β → 2π − β, with sway, roll and yaw changing sign). `None` without excitation data.
    pub fn excitation_at(&self, omega: f64, beta: f64) -> Option<Excitation6> {
        let x = self.excitation.as_ref()?;
        let tau = 2.0 * std::f64::consts::PI;
        let mut b = beta.rem_euclid(tau);
        let h = &self.headings;
        let (lo, hi) = (h[0], h[h.len() - 1]);
        let half = hi <= std::f64::consts::PI + 1e-9 && lo >= -1e-9;
        let mut mirror = false;
        if half && b > std::f64::consts::PI {
            b = tau - b;
            mirror = true;
        } else if !half && b < lo {
            b += tau;
        }
        let (iw, fw) = bracket(&self.omega, omega);
        let at_w = |k: usize| lerp6(&x.total[iw][k], &x.total[iw + 1][k], fw);
        let mut f = if h.len() == 1 {
            at_w(0)
        } else {
            let (ib, fb) = bracket(h, b);
            lerp6(&at_w(ib), &at_w(ib + 1), fb)
        };
        if mirror {
            for j in [1, 3, 5] {
                f[j] = -f[j];
            }
        }
        Some(f)
    }

    /// The database about another reference point `q` (database frame, m): A, B, A(0), A(∞)
    /// and the excitation are moved (see the module doc); the stiffness and inertia are
    /// dropped unless q is the reference point already.
    pub fn about(&self, q: &Vector3<f64>) -> HydroDatabase {
        let r = self.reference_point - q;
        if r.norm() == 0.0 {
            return self.clone();
        }
        let h = transfer(&r);
        let ht = h.transpose();
        let mv = |m: &Matrix6<f64>| ht * m * h;
        let mx = |t: &Vec<Vec<Excitation6>>| -> Vec<Vec<Excitation6>> {
            t.iter()
                .map(|row| {
                    row.iter()
                        .map(|f| std::array::from_fn(|i| (0..6).map(|j| f[j] * ht[(i, j)]).sum()))
                        .collect()
                })
                .collect()
        };
        HydroDatabase {
            source: self.source.clone(),
            omega: self.omega.clone(),
            added_mass: self.added_mass.iter().map(mv).collect(),
            damping: self.damping.iter().map(mv).collect(),
            added_mass_zero: self.added_mass_zero.as_ref().map(mv),
            added_mass_infinite: self.added_mass_infinite.as_ref().map(mv),
            headings: self.headings.clone(),
            excitation: self.excitation.as_ref().map(|x| ExcitationTable {
                total: mx(&x.total),
                froude_krylov: x.froude_krylov.as_ref().map(mx),
                diffraction: x.diffraction.as_ref().map(mx),
            }),
            stiffness: None,
            inertia: None,
            rho: self.rho,
            g: self.g,
            depth: self.depth,
            reference_point: *q,
            warnings: self.warnings.clone(),
        }
    }

    /// The same database with `other`'s stiffness and inertia (for a move of the reference
    /// point that is known to keep them: the stiffness was checked to be about the new point).
    pub fn with_stiffness_of(mut self, other: &HydroDatabase) -> HydroDatabase {
        if (self.reference_point - other.reference_point).norm() <= 0.01 {
            self.stiffness = other.stiffness;
            self.inertia = other.inertia;
        }
        self
    }

    /// A(∞): the file's, else the added mass at the highest frequency.
    pub fn a_infinite(&self) -> Matrix6<f64> {
        self.added_mass_infinite
            .unwrap_or_else(|| self.added_mass[self.added_mass.len() - 1])
    }

    /// Uncoupled natural periods (s) of heave, roll and pitch for a mass matrix `m` (about the
    /// reference point) and stiffness `c`: T = 2π/ω with ω² = C_jj/(M_jj + A_jj(ω)) solved by
    /// fixed-point iteration; `None` where C_jj ≤ 0.
    pub fn natural_periods(&self, m: &Matrix6<f64>, c: &Matrix6<f64>) -> [Option<f64>; 3] {
        [2, 3, 4].map(|j| {
            if c[(j, j)] <= 0.0 {
                return None;
            }
            let mut w = (c[(j, j)] / (m[(j, j)] + self.a_infinite()[(j, j)])).sqrt();
            for _ in 0..200 {
                let a = self.at(w).0[(j, j)];
                let next = (c[(j, j)] / (m[(j, j)] + a).max(f64::MIN_POSITIVE)).sqrt();
                if (next - w).abs() < 1e-12 * w {
                    w = next;
                    break;
                }
                w = 0.5 * (w + next);
            }
            Some(2.0 * std::f64::consts::PI / w)
        })
    }
}
