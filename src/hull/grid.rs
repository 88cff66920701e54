//! The table of offsets as a clean grid in metres, and the piecewise-bilinear hull surface on it.
//!
//! Ship frame S: x forward from the aft end of the table, y to port, z up from the baseline.
//! The port side is the surface y = h(x, z) ≥ 0, bilinear in every cell of stations × waterlines
//! (model book §2.1); starboard is its mirror.
//!
//! **Null rule (one rule, used by hydrostatics, weights and the mesh alike):** a `null` entry
//! means "no hull at this grid point", i.e. a half-breadth of 0. Below the first value of a
//! station this is Vessel.js's hydrostatic knife-edge keel/stem; above the last value the side
//! closes onto the centreplane over the next waterline interval. Vessel.js instead extends the
//! last value vertically in its hydrostatics and collapses vertices in its 3D mesh (model book
//! §2.2, bug 7); keel uses one surface so that mesh and integrals agree exactly.

/// The offsets in metres after the null rule.
#[derive(Debug, Clone, PartialEq)]
pub struct OffsetGrid {
    /// Station positions x_i, m, strictly increasing.
    pub x: Vec<f64>,
    /// Waterline heights z_j, m, non-decreasing (a repeated value is a horizontal step).
    pub z: Vec<f64>,
    /// `h[j][i]`: port half-breadth at waterline j and station i, m, ≥ 0.
    pub h: Vec<Vec<f64>>,
    /// Per station, the index of the highest waterline with a value in the spec (not null):
    /// the sheer. Used only for deck footprints above the sheer.
    pub top_valid: Vec<usize>,
}

impl OffsetGrid {
    /// Number of stations.
    pub fn n_stations(&self) -> usize {
        self.x.len()
    }

    /// Number of waterlines.
    pub fn n_waterlines(&self) -> usize {
        self.z.len()
    }

    /// Lowest waterline z, m (the flat bottom of the table).
    pub fn z_bottom(&self) -> f64 {
        self.z[0]
    }

    /// Highest waterline z, m (the top of the table).
    pub fn z_top(&self) -> f64 {
        *self.z.last().expect("a grid has at least two waterlines")
    }

    /// Index j of the cell row containing z: the last j with z_j ≤ z, limited so that j+1 exists.
    /// Returns `None` below the bottom.
    fn row_below(&self, z: f64) -> Option<usize> {
        if z < self.z[0] {
            return None;
        }
        let m = self.z.len();
        let j = self.z.partition_point(|&zj| zj <= z).saturating_sub(1);
        Some(j.min(m - 2))
    }

    /// Half-breadths at every station of the waterline at height z, m (0 below the table bottom;
    /// the top row above the table top). Linear in z between waterlines, which is exact for the
    /// bilinear surface. At a repeated waterline value the upper row is used.
    pub fn waterline(&self, z: f64) -> Vec<f64> {
        let n = self.x.len();
        match self.row_below(z) {
            None => vec![0.0; n],
            Some(j) => {
                let (z0, z1) = (self.z[j], self.z[j + 1]);
                if z >= z1 {
                    return self.h[j + 1].clone();
                }
                let mu = if z1 > z0 { (z - z0) / (z1 - z0) } else { 1.0 };
                (0..n)
                    .map(|i| self.h[j][i] + mu * (self.h[j + 1][i] - self.h[j][i]))
                    .collect()
            }
        }
    }

    /// Half-breadths at height z where every station's side continues vertically above its
    /// highest valid entry (the sheer), m. This is the footprint of a deck above the hull sides
    /// (superstructure decks), as Vessel.js takes it; the hull surface itself closes above the
    /// sheer (see the module's null rule).
    pub fn waterline_extended(&self, z: f64) -> Vec<f64> {
        (0..self.x.len())
            .map(|i| {
                let jt = self.top_valid[i];
                let zc = z.min(self.z[jt]);
                if zc < self.z[0] {
                    return 0.0;
                }
                // Linear in z along the station column, rows 0..=jt.
                let j = self.z[..=jt]
                    .partition_point(|&zj| zj <= zc)
                    .saturating_sub(1);
                if j >= jt {
                    return self.h[jt][i];
                }
                let (z0, z1) = (self.z[j], self.z[j + 1]);
                let mu = if z1 > z0 { (zc - z0) / (z1 - z0) } else { 1.0 };
                self.h[j][i] + mu * (self.h[j + 1][i] - self.h[j][i])
            })
            .collect()
    }

    /// Half-breadths at every waterline of the section at x (linear between stations), m.
    /// x outside the table gives zeros.
    pub fn section(&self, x: f64) -> Vec<f64> {
        let m = self.z.len();
        let n = self.x.len();
        if x < self.x[0] || x > self.x[n - 1] {
            return vec![0.0; m];
        }
        let i = self
            .x
            .partition_point(|&xi| xi <= x)
            .saturating_sub(1)
            .min(n - 2);
        let mu = (x - self.x[i]) / (self.x[i + 1] - self.x[i]);
        (0..m)
            .map(|j| self.h[j][i] + mu * (self.h[j][i + 1] - self.h[j][i]))
            .collect()
    }

    /// Half-breadth h(x, z) of the bilinear surface, m.
    pub fn half_breadth(&self, x: f64, z: f64) -> f64 {
        let n = self.x.len();
        if x < self.x[0] || x > self.x[n - 1] || z < self.z[0] || z > self.z_top() {
            return 0.0;
        }
        let row = self.waterline(z);
        let i = self
            .x
            .partition_point(|&xi| xi <= x)
            .saturating_sub(1)
            .min(n - 2);
        let mu = (x - self.x[i]) / (self.x[i + 1] - self.x[i]);
        row[i] + mu * (row[i + 1] - row[i])
    }

    /// Area (m²) and vertical centroid (m) of the section at x from the bottom up to `z_max`.
    pub fn section_area(&self, x: f64, z_max: f64) -> (f64, f64) {
        let col = self.section(x);
        column_area(&self.z, &col, z_max)
    }

    /// Scales the grid by factors along x, y and z.
    pub fn scaled(&self, sx: f64, sy: f64, sz: f64) -> OffsetGrid {
        OffsetGrid {
            x: self.x.iter().map(|v| v * sx).collect(),
            z: self.z.iter().map(|v| v * sz).collect(),
            h: self
                .h
                .iter()
                .map(|r| r.iter().map(|v| v * sy).collect())
                .collect(),
            top_valid: self.top_valid.clone(),
        }
    }
}

/// Area (both sides, m²) and centroid height (m) of a section with half-breadths `h` at heights
/// `z`, piecewise linear in z, cut at `z_max`. Exact for the linear column.
pub fn column_area(z: &[f64], h: &[f64], z_max: f64) -> (f64, f64) {
    let mut area = 0.0;
    let mut moment = 0.0;
    for j in 0..z.len() - 1 {
        let (za, zb) = (z[j], z[j + 1]);
        if zb <= za || za >= z_max {
            continue;
        }
        let (ha, mut hb) = (h[j], h[j + 1]);
        let top = zb.min(z_max);
        if top < zb {
            hb = ha + (hb - ha) * (top - za) / (zb - za);
        }
        let dz = top - za;
        // ∫ 2h dz and ∫ 2h z dz for h linear from ha to hb over [za, top].
        area += dz * (ha + hb);
        moment += dz * (ha * (2.0 * za + top) + hb * (za + 2.0 * top)) / 3.0;
    }
    let zc = if area > 0.0 { moment / area } else { 0.0 };
    (area, zc)
}
