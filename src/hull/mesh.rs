//! A closed, outward-oriented triangle mesh of the hull, built from the offsets grid.
//!
//! Construction (model book §2.8, with keel's null rule of [`grid`](super::grid)):
//! each cell of the (optionally refined) grid is split into four triangles fanned around its
//! bilinear centre, which makes the volume under every cell equal to the bilinear patch volume;
//! transom, bow, bottom and top are closed with half-strips from the centreplane whose edges
//! coincide with side edges, so there are no T-junctions. Vertices within 1e-9 m are welded and
//! zero-area triangles dropped. Coordinates are in the ship frame S, metres.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};

use super::grid::OffsetGrid;

/// A triangle mesh in the ship frame (m). Triangles are counter-clockwise seen from outside.
#[derive(Debug, Clone)]
pub struct HullMesh {
    /// Vertex positions, m.
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles as vertex indices, outward-oriented.
    pub triangles: Vec<[u32; 3]>,
}

/// Volume properties of a closed mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VolumeProperties {
    /// Enclosed volume, m³.
    pub volume: f64,
    /// Centroid of the enclosed volume, m.
    pub centroid: Vector3<f64>,
}

struct Welder {
    map: rustc_hash::FxHashMap<[i64; 3], u32>,
    vertices: Vec<Vector3<f64>>,
}

impl Welder {
    fn index(&mut self, p: Vector3<f64>) -> u32 {
        let key = [
            (p.x * 1e9).round() as i64,
            (p.y * 1e9).round() as i64,
            (p.z * 1e9).round() as i64,
        ];
        let n = self.vertices.len() as u32;
        *self.map.entry(key).or_insert_with(|| {
            self.vertices.push(p);
            n
        })
    }
}

impl HullMesh {
    /// Builds the mesh; `refinement` ≥ 1 subdivides every cell into refinement² bilinear sub-cells.
    pub fn from_grid(grid: &OffsetGrid, refinement: usize) -> HullMesh {
        let r = refinement.max(1);
        let (xs, zs, hs) = refine(grid, r);
        let nx = xs.len();
        let nz = zs.len();
        let mut w = Welder {
            map: rustc_hash::FxHashMap::default(),
            vertices: Vec::new(),
        };
        let mut tris: Vec<[u32; 3]> = Vec::new();
        let p = |i: usize, j: usize, s: f64| Vector3::new(xs[i], s * hs[j][i], zs[j]);
        let c = |i: usize, j: usize| Vector3::new(xs[i], 0.0, zs[j]);
        let mut push = |w: &mut Welder, a: Vector3<f64>, b: Vector3<f64>, cc: Vector3<f64>| {
            // Triangles lying in the centreplane pair up port/starboard and enclose nothing.
            if a.y == 0.0 && b.y == 0.0 && cc.y == 0.0 {
                return;
            }
            if (b - a).cross(&(cc - a)).norm() < 1e-12 {
                return;
            }
            let (ia, ib, ic) = (w.index(a), w.index(b), w.index(cc));
            if ia == ib || ib == ic || ia == ic {
                return;
            }
            tris.push([ia, ib, ic]);
        };
        // Sides: four-triangle fan per cell.
        for j in 0..nz - 1 {
            for i in 0..nx - 1 {
                for s in [1.0, -1.0] {
                    let a = p(i, j, s);
                    let b = p(i + 1, j, s);
                    let cc = p(i + 1, j + 1, s);
                    let d = p(i, j + 1, s);
                    let m = (a + b + cc + d) / 4.0;
                    if s > 0.0 {
                        push(&mut w, a, d, m);
                        push(&mut w, d, cc, m);
                        push(&mut w, cc, b, m);
                        push(&mut w, b, a, m);
                    } else {
                        push(&mut w, a, m, d);
                        push(&mut w, d, m, cc);
                        push(&mut w, cc, m, b);
                        push(&mut w, b, m, a);
                    }
                }
            }
        }
        // Caps: half-strips from the centreplane, oriented by their required outward normal.
        let mut cap = |w: &mut Welder, q: [Vector3<f64>; 4], outward: Vector3<f64>| {
            for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
                if n.dot(&outward) >= 0.0 {
                    push(w, t[0], t[1], t[2]);
                } else {
                    push(w, t[0], t[2], t[1]);
                }
            }
        };
        for s in [1.0, -1.0] {
            for j in 0..nz - 1 {
                for (i, dir) in [(0, -1.0), (nx - 1, 1.0)] {
                    cap(
                        &mut w,
                        [c(i, j), c(i, j + 1), p(i, j + 1, s), p(i, j, s)],
                        Vector3::new(dir, 0.0, 0.0),
                    );
                }
            }
            for i in 0..nx - 1 {
                for (j, dir) in [(0, -1.0), (nz - 1, 1.0)] {
                    cap(
                        &mut w,
                        [c(i, j), c(i + 1, j), p(i + 1, j, s), p(i, j, s)],
                        Vector3::new(0.0, 0.0, dir),
                    );
                }
            }
        }
        HullMesh {
            vertices: w.vertices,
            triangles: tris,
        }
    }

    /// The three corners of triangle `t`, m.
    pub fn corners(&self, t: usize) -> [Vector3<f64>; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Number of directed edges without a matching opposite edge (0 for a closed, consistently
    /// oriented mesh).
    pub fn unmatched_edges(&self) -> usize {
        let mut count: HashMap<(u32, u32), i64> = HashMap::new();
        for t in &self.triangles {
            for k in 0..3 {
                let (u, v) = (t[k], t[(k + 1) % 3]);
                *count.entry((u, v)).or_default() += 1;
            }
        }
        count
            .iter()
            .map(|(&(u, v), &n)| {
                let back = count.get(&(v, u)).copied().unwrap_or(0);
                (n - back).max(0) as usize
            })
            .sum()
    }

    /// Enclosed volume and its centroid (divergence theorem, signed tetrahedra to the origin).
    pub fn volume_properties(&self) -> VolumeProperties {
        let mut v = 0.0;
        let mut m = Vector3::zeros();
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t);
            let dv = a.dot(&b.cross(&c)) / 6.0;
            v += dv;
            m += dv * (a + b + c) / 4.0;
        }
        VolumeProperties {
            volume: v,
            centroid: if v != 0.0 { m / v } else { m },
        }
    }

    /// Total surface area, m².
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                0.5 * (b - a).cross(&(c - a)).norm()
            })
            .sum()
    }

    /// Area (m²), area centroid (m) and second moment ∫ r rᵀ dA about the origin (m⁴) of the
    /// surface, for the inertia of a thin shell.
    pub fn shell_moments(&self) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let mut area = 0.0;
        let mut first = Vector3::zeros();
        let mut second = Matrix3::zeros();
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t);
            let da = 0.5 * (b - a).cross(&(c - a)).norm();
            let s = a + b + c;
            area += da;
            first += da * s / 3.0;
            // ∫_T r rᵀ dA = A/12 (Σ v vᵀ + s sᵀ), exact for a flat triangle.
            second += da / 12.0
                * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
        }
        let centroid = if area > 0.0 { first / area } else { first };
        (area, centroid, second)
    }
}

/// Refines the grid: every station interval and every waterline interval is cut into `r` parts,
/// with half-breadths from the bilinear surface.
/// An upper bound on the triangles of [`HullMesh::from_grid`] at `refinement`, from the
/// grid's size alone (nothing is built): four per refined cell on each side, and the strips of
/// the ends, the bottom and the deck.
pub fn triangle_bound(grid: &OffsetGrid, refinement: usize) -> usize {
    let r = refinement.max(1);
    let nx = grid.x.len().saturating_sub(1).saturating_mul(r) + 1;
    let nz = grid.z.len().saturating_sub(1).saturating_mul(r) + 1;
    (nx - 1)
        .saturating_mul(nz - 1)
        .saturating_mul(8)
        .saturating_add(nx.saturating_add(nz).saturating_mul(8))
}

fn refine(grid: &OffsetGrid, r: usize) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let n = grid.x.len();
    let m = grid.z.len();
    // Sub-rows as (cell row, parameter).
    let mut rows: Vec<(usize, f64)> = Vec::new();
    for j in 0..m - 1 {
        // A horizontal step (repeated waterline) stays one strip: subdividing it across the
        // breadth would leave T-junctions against the end caps.
        let rj = if grid.z[j + 1] > grid.z[j] { r } else { 1 };
        for k in 0..rj {
            rows.push((j, k as f64 / rj as f64));
        }
    }
    rows.push((m - 2, 1.0));
    let mut cols: Vec<(usize, f64)> = Vec::new();
    for i in 0..n - 1 {
        for k in 0..r {
            cols.push((i, k as f64 / r as f64));
        }
    }
    cols.push((n - 2, 1.0));
    let xs = cols
        .iter()
        .map(|&(i, s)| grid.x[i] + s * (grid.x[i + 1] - grid.x[i]))
        .collect();
    let zs = rows
        .iter()
        .map(|&(j, t)| grid.z[j] + t * (grid.z[j + 1] - grid.z[j]))
        .collect();
    let hs = rows
        .iter()
        .map(|&(j, t)| {
            cols.iter()
                .map(|&(i, s)| {
                    let h00 = grid.h[j][i];
                    let h10 = grid.h[j][i + 1];
                    let h01 = grid.h[j + 1][i];
                    let h11 = grid.h[j + 1][i + 1];
                    (1.0 - s) * (1.0 - t) * h00
                        + s * (1.0 - t) * h10
                        + (1.0 - s) * t * h01
                        + s * t * h11
                })
                .collect()
        })
        .collect();
    (xs, zs, hs)
}
