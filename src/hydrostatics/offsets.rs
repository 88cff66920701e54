//! Even-keel hydrostatics from the offsets: exact integrals of the bilinear hull surface.
//!
//! Volume, LCB and KB use the closed forms of the bilinear patch (model book §2.4), summed from
//! the lowest waterline up (not from z = 0: no invented wedge, bug 8b). The waterplane uses the
//! exact piecewise-linear integrals of §2.3 (corrected form) (not Vessel.js's mirrored strip centroids and
//! left-end I_T). The wetted surface adds the bottom flat and each end cap once (§2.5 (corrected form)).
//!
//! Form coefficients use the submerged bounding box: L_bb and B_bb are the length and breadth of
//! the box enclosing the underwater hull (Vessel.js's definition, with its box anchored correctly,
//! bug 9), T is the draft above the baseline. Cb = ∇/(L_bb B_bb T); Cm = A_M/(B_bb T) with A_M the
//! section area at the middle of L_bb; Cp = ∇/(A_M L_bb), so Cb = Cm·Cp; Cwp = Awp/(LWL BWL).

use crate::hull::OffsetGrid;

/// Gauss–Legendre nodes and weights on [0, 1] (4 points) for the wetted-area integrand.
const GAUSS4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_9, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

/// Hydrostatic properties at an even-keel draft, ship frame S, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatics {
    /// Draft above the baseline, m.
    pub draft: f64,
    /// Displaced volume ∇, m³.
    pub volume: f64,
    /// Vertical centre of buoyancy above the baseline, m.
    pub kb: f64,
    /// Longitudinal centre of buoyancy, m from the aft end of the table.
    pub lcb: f64,
    /// Waterplane area, m².
    pub awp: f64,
    /// Longitudinal centre of flotation, m.
    pub lcf: f64,
    /// Transverse second moment of the waterplane about the centreline, m⁴.
    pub i_t: f64,
    /// Longitudinal second moment of the waterplane about the LCF, m⁴.
    pub i_l: f64,
    /// Transverse metacentric radius I_T/∇, m.
    pub bmt: f64,
    /// Longitudinal metacentric radius I_L/∇, m.
    pub bml: f64,
    /// Length of the waterline, m.
    pub lwl: f64,
    /// Breadth of the waterline, m.
    pub bwl: f64,
    /// Aft end of the waterline, m.
    pub x_wl_aft: f64,
    /// Fore end of the waterline, m.
    pub x_wl_fwd: f64,
    /// Wetted surface, m².
    pub wetted_area: f64,
    /// Length of the submerged bounding box, m.
    pub l_box: f64,
    /// Breadth of the submerged bounding box, m.
    pub b_box: f64,
    /// Section area at the middle of the submerged box, m².
    pub midship_area: f64,
    /// Block coefficient on the submerged box.
    pub cb: f64,
    /// Prismatic coefficient.
    pub cp: f64,
    /// Midship-section coefficient.
    pub cm: f64,
    /// Waterplane-area coefficient.
    pub cwp: f64,
}

/// Cumulative integrals from the bottom of the table up to a data waterline (one side).
#[derive(Debug, Clone, Copy, Default)]
struct Level {
    volume: f64,
    moment_x: f64,
    moment_z: f64,
    side_area: f64,
}

/// The offsets with cumulative integrals at every data waterline, for fast hydrostatics.
#[derive(Debug, Clone)]
pub struct OffsetHydrostatics {
    grid: OffsetGrid,
    levels: Vec<Level>,
}

/// Integrals of one bilinear cell (one side) cut at height `top` (≥ z0).
fn cell(grid: &OffsetGrid, i: usize, j: usize, top: f64) -> Level {
    let (x1, x2) = (grid.x[i], grid.x[i + 1]);
    let (z1, z2) = (grid.z[j], grid.z[j + 1]);
    let (h00, h10) = (grid.h[j][i], grid.h[j][i + 1]);
    let (mut h01, mut h11) = (grid.h[j + 1][i], grid.h[j + 1][i + 1]);
    if z2 <= z1 {
        // A horizontal step: no volume; its flat area is ∫ |Δh| dx.
        return Level {
            side_area: step_area(x2 - x1, h01 - h00, h11 - h10),
            ..Level::default()
        };
    }
    let t = ((top - z1) / (z2 - z1)).clamp(0.0, 1.0);
    h01 = h00 + t * (h01 - h00);
    h11 = h10 + t * (h11 - h10);
    let xx = x2 - x1;
    let zz = t * (z2 - z1);
    let hbar = (h00 + h01 + h10 + h11) / 4.0;
    let v = xx * zz * hbar;
    let mx = v * x1 + xx * xx * zz * (h00 / 12.0 + h10 / 6.0 + h01 / 12.0 + h11 / 6.0);
    let mz = v * z1 + xx * zz * zz * (h00 / 12.0 + h10 / 12.0 + h01 / 6.0 + h11 / 6.0);
    // Surface area of the bilinear graph y = h(x, z) by 4×4 Gauss–Legendre.
    let mut area = 0.0;
    if zz > 0.0 {
        for &(s, ws) in &GAUSS4 {
            for &(q, wq) in &GAUSS4 {
                let hx = ((h10 - h00) * (1.0 - q) + (h11 - h01) * q) / xx;
                let hz = ((h01 - h00) * (1.0 - s) + (h11 - h10) * s) / zz;
                area += ws * wq * (1.0 + hx * hx + hz * hz).sqrt();
            }
        }
        area *= xx * zz;
    }
    Level {
        volume: v,
        moment_x: mx,
        moment_z: mz,
        side_area: area,
    }
}

/// ∫₀ˣ |d0 + (d1 − d0) s/X| ds for a linear function, exact across a sign change.
fn step_area(xx: f64, d0: f64, d1: f64) -> f64 {
    if d0 * d1 >= 0.0 {
        0.5 * xx * (d0.abs() + d1.abs())
    } else {
        let s = d0.abs() / (d0.abs() + d1.abs());
        0.5 * xx * (s * d0.abs() + (1.0 - s) * d1.abs())
    }
}

/// Waterplane properties of half-breadths `b` at stations `x` (exact for piecewise-linear b):
/// (Awp, LCF, I_T, I_L, x_aft, x_fwd, BWL).
pub fn waterplane(x: &[f64], b: &[f64]) -> (f64, f64, f64, f64, f64, f64, f64) {
    let mut awp = 0.0;
    let mut mx = 0.0;
    let mut it = 0.0;
    let mut ixx0 = 0.0;
    let mut x_aft = f64::INFINITY;
    let mut x_fwd = f64::NEG_INFINITY;
    let mut bmax: f64 = 0.0;
    for i in 0..x.len() - 1 {
        let (xi, h) = (x[i], x[i + 1] - x[i]);
        let (b0, b1) = (b[i], b[i + 1]);
        let db = b1 - b0;
        awp += h * (b0 + b1);
        mx += 2.0 * h * (b0 * xi + (b0 * h + db * xi) / 2.0 + db * h / 3.0);
        it += h * (b0 + b1) * (b0 * b0 + b1 * b1) / 6.0;
        ixx0 += 2.0
            * h
            * (b0 * (xi * xi + xi * h + h * h / 3.0)
                + db * (xi * xi / 2.0 + 2.0 * xi * h / 3.0 + h * h / 4.0));
        if b0 + b1 > 0.0 {
            x_aft = x_aft.min(xi);
            x_fwd = x_fwd.max(x[i + 1]);
        }
        bmax = bmax.max(b0).max(b1);
    }
    if awp <= 0.0 {
        return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    }
    let lcf = mx / awp;
    let il = ixx0 - awp * lcf * lcf;
    (awp, lcf, it, il, x_aft, x_fwd, 2.0 * bmax)
}

impl OffsetHydrostatics {
    /// Precomputes the cumulative integrals of the grid.
    pub fn new(grid: OffsetGrid) -> Self {
        let n = grid.x.len();
        let m = grid.z.len();
        let mut levels = vec![Level::default(); m];
        for j in 0..m - 1 {
            let mut acc = levels[j];
            for i in 0..n - 1 {
                let c = cell(&grid, i, j, grid.z[j + 1]);
                acc.volume += c.volume;
                acc.moment_x += c.moment_x;
                acc.moment_z += c.moment_z;
                acc.side_area += c.side_area;
            }
            levels[j + 1] = acc;
        }
        OffsetHydrostatics { grid, levels }
    }

    /// The grid these integrals belong to.
    pub fn grid(&self) -> &OffsetGrid {
        &self.grid
    }

    /// One side's cumulative integrals from the bottom up to z.
    fn below(&self, z: f64) -> Level {
        let g = &self.grid;
        let m = g.z.len();
        if z <= g.z[0] {
            return Level::default();
        }
        if z >= g.z_top() {
            return self.levels[m - 1];
        }
        let j = g.z.partition_point(|&zj| zj <= z) - 1;
        let mut acc = self.levels[j];
        for i in 0..g.x.len() - 1 {
            let c = cell(g, i, j, z);
            acc.volume += c.volume;
            acc.moment_x += c.moment_x;
            acc.moment_z += c.moment_z;
            acc.side_area += c.side_area;
        }
        acc
    }

    /// Displaced volume (both sides) below an even-keel waterline at z, m³.
    pub fn volume(&self, z: f64) -> f64 {
        2.0 * self.below(z).volume
    }

    /// Full hydrostatics at an even-keel draft T (m above the baseline). The caller keeps T
    /// within (bottom, top] of the table; outside it the values are those of the nearest end.
    pub fn at_draft(&self, t: f64) -> Hydrostatics {
        let g = &self.grid;
        let lv = self.below(t);
        let volume = 2.0 * lv.volume;
        let (lcb, kb) = if lv.volume > 0.0 {
            (lv.moment_x / lv.volume, lv.moment_z / lv.volume)
        } else {
            (0.0, 0.0)
        };
        let b = g.waterline(t);
        let (awp, lcf, i_t, i_l, x_wl_aft, x_wl_fwd, bwl) = waterplane(&g.x, &b);
        let lwl = (x_wl_fwd - x_wl_aft).max(0.0);
        // Submerged bounding box over the data waterlines below T and the waterline at T.
        let mut xa = f64::INFINITY;
        let mut xf = f64::NEG_INFINITY;
        let mut hmax: f64 = 0.0;
        let mut scan = |row: &[f64]| {
            for i in 0..row.len() - 1 {
                if row[i] + row[i + 1] > 0.0 {
                    xa = xa.min(g.x[i]);
                    xf = xf.max(g.x[i + 1]);
                }
                hmax = hmax.max(row[i]).max(row[i + 1]);
            }
        };
        for j in 0..g.z.len() {
            if g.z[j] < t {
                scan(&g.h[j]);
            }
        }
        scan(&b);
        let l_box = if xf > xa { xf - xa } else { 0.0 };
        let b_box = 2.0 * hmax;
        let (midship_area, _) = if l_box > 0.0 {
            g.section_area(0.5 * (xa + xf), t)
        } else {
            (0.0, 0.0)
        };
        // Wetted surface: sides, bottom flat, end caps once each.
        let n = g.x.len();
        let bottom = if t > g.z[0] {
            waterplane(&g.x, &g.h[0]).0
        } else {
            0.0
        };
        let cap_aft = g.section_area(g.x[0], t).0;
        let cap_fwd = g.section_area(g.x[n - 1], t).0;
        let wetted_area = 2.0 * lv.side_area + bottom + cap_aft + cap_fwd;
        let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
        let cb = ratio(volume, l_box * b_box * t);
        let cm = ratio(midship_area, b_box * t);
        let cp = ratio(volume, midship_area * l_box);
        Hydrostatics {
            draft: t,
            volume,
            kb,
            lcb,
            awp,
            lcf,
            i_t,
            i_l,
            bmt: ratio(i_t, volume),
            bml: ratio(i_l, volume),
            lwl,
            bwl,
            x_wl_aft: if lwl > 0.0 { x_wl_aft } else { 0.0 },
            x_wl_fwd: if lwl > 0.0 { x_wl_fwd } else { 0.0 },
            wetted_area,
            l_box,
            b_box,
            midship_area,
            cb,
            cp,
            cm,
            cwp: ratio(awp, lwl * bwl),
        }
    }

    /// Waterplane area at an even-keel waterline z, m² (= dV/dz).
    pub fn waterplane_area(&self, z: f64) -> f64 {
        let b = self.grid.waterline(z);
        let x = &self.grid.x;
        (0..x.len() - 1)
            .map(|i| (x[i + 1] - x[i]) * (b[i] + b[i + 1]))
            .sum()
    }

    /// Even-keel draft whose displaced volume is `target` (m³): Newton on the monotone V(T) with
    /// dV/dT = Awp, safeguarded by a bisection bracket. `None` if the hull cannot displace that
    /// much (or `target` ≤ 0).
    pub fn draft_for_volume(&self, target: f64) -> Option<f64> {
        let g = &self.grid;
        let (mut lo, mut hi) = (g.z[0], g.z_top());
        if target.is_nan() || target <= 0.0 || target > self.volume(hi) {
            return None;
        }
        let mut t = 0.5 * (lo + hi);
        for _ in 0..100 {
            let f = self.volume(t) - target;
            if f.abs() <= 1e-13 * target {
                return Some(t);
            }
            if f > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let slope = self.waterplane_area(t);
            let mut next = if slope > 0.0 { t - f / slope } else { f64::NAN };
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - t).abs() < 1e-13 * (1.0 + t.abs()) {
                return Some(next);
            }
            t = next;
        }
        Some(t)
    }
}
