//! Plane polygons: area, centroid and second moments (shoelace / Green's theorem), clipping to
//! an axis-aligned rectangle (Sutherland–Hodgman, valid for any simple subject polygon), and
//! the clipping of a triangle at a surface shared by the hydrostatics and the force models.

use nalgebra::Vector3;

/// Area properties of a plane polygon, coordinates (u, v) in m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AreaProperties {
    /// Area, m² (positive for counter-clockwise vertices).
    pub area: f64,
    /// Centroid u, m.
    pub cu: f64,
    /// Centroid v, m.
    pub cv: f64,
    /// ∫ (u − cu)² dA, m⁴.
    pub iuu: f64,
    /// ∫ (v − cv)² dA, m⁴.
    pub ivv: f64,
}

/// Green's-theorem sums over oriented boundary edges. Edges may come in any order and from
/// several loops: each edge's contribution is independent, so a boundary need not be assembled.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EdgeSums {
    a2: f64,
    su: f64,
    sv: f64,
    suu: f64,
    svv: f64,
}

impl EdgeSums {
    /// Adds the edge (u0, v0) → (u1, v1).
    pub fn add(&mut self, u0: f64, v0: f64, u1: f64, v1: f64) {
        let cr = u0 * v1 - u1 * v0;
        self.a2 += cr;
        self.su += (u0 + u1) * cr;
        self.sv += (v0 + v1) * cr;
        self.suu += (u0 * u0 + u0 * u1 + u1 * u1) * cr;
        self.svv += (v0 * v0 + v0 * v1 + v1 * v1) * cr;
    }

    /// Area, centroid and central second moments of the enclosed region.
    pub fn properties(&self) -> AreaProperties {
        if self.a2 == 0.0 {
            return AreaProperties::default();
        }
        let area = self.a2 / 2.0;
        let cu = self.su / (3.0 * self.a2);
        let cv = self.sv / (3.0 * self.a2);
        AreaProperties {
            area,
            cu,
            cv,
            iuu: self.suu / 12.0 - area * cu * cu,
            ivv: self.svv / 12.0 - area * cv * cv,
        }
    }
}

/// Area properties of a closed polygon (last vertex joins the first).
pub fn area_properties(p: &[[f64; 2]]) -> AreaProperties {
    let n = p.len();
    if n < 3 {
        return AreaProperties::default();
    }
    let mut sums = EdgeSums::default();
    for k in 0..n {
        let [u0, v0] = p[k];
        let [u1, v1] = p[(k + 1) % n];
        sums.add(u0, v0, u1, v1);
    }
    sums.properties()
}

/// Splits a triangle with signed heights `h` above a surface into its wet part (h ≤ 0), keeping
/// the orientation: `wet` gets one or two sub-triangles, `cut` the cut edge in the direction
/// that closes the wet part's lid (outward normal up), when the surface crosses the triangle.
#[inline]
pub fn clip_triangle(
    p: [Vector3<f64>; 3],
    h: [f64; 3],
    mut wet: impl FnMut(Vector3<f64>, Vector3<f64>, Vector3<f64>),
    mut cut: impl FnMut(Vector3<f64>, Vector3<f64>),
) {
    match h.iter().filter(|&&v| v <= 0.0).count() {
        0 => {}
        3 => wet(p[0], p[1], p[2]),
        1 => {
            let k = (0..3).find(|&k| h[k] <= 0.0).expect("one wet vertex");
            let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            let (ha, hb, hc) = (h[k], h[(k + 1) % 3], h[(k + 2) % 3]);
            let pab = a + (b - a) * (ha / (ha - hb));
            let pac = a + (c - a) * (ha / (ha - hc));
            wet(a, pab, pac);
            cut(pac, pab);
        }
        _ => {
            // (A height that is not a number counts as dry, as in the count of wet ones.)
            let k = (0..3)
                .find(|&k| h[k] > 0.0 || h[k].is_nan())
                .expect("one dry vertex");
            let (o, a, b) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            let (ho, ha, hb) = (h[k], h[(k + 1) % 3], h[(k + 2) % 3]);
            let pbo = b + (o - b) * (hb / (hb - ho));
            let poa = o + (a - o) * (ho / (ho - ha));
            wet(a, b, pbo);
            wet(a, pbo, poa);
            cut(poa, pbo);
        }
    }
}

/// Whether two simple polygons (vertices in order, either sense) overlap in area: an edge of one
/// crosses an edge of the other, or a vertex or the centroid of one lies inside the other (the
/// centroid catches two equal polygons, whose edges only touch). Polygons that merely touch
/// along an edge or at a vertex may count either way.
pub fn polygons_overlap(a: &[[f64; 2]], b: &[[f64; 2]]) -> bool {
    if a.len() < 3 || b.len() < 3 {
        return false;
    }
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    fn edges(p: &[[f64; 2]]) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
        let n = p.len();
        (0..n).map(move |k| (p[k], p[(k + 1) % n]))
    }
    // Proper crossings: each segment's ends strictly on either side of the other.
    for (p0, p1) in edges(a) {
        for (q0, q1) in edges(b) {
            if orient(p0, p1, q0) * orient(p0, p1, q1) < 0.0
                && orient(q0, q1, p0) * orient(q0, q1, p1) < 0.0
            {
                return true;
            }
        }
    }
    // Even–odd rule (a horizontal ray towards +u).
    let inside = |pt: [f64; 2], poly: &[[f64; 2]]| {
        let mut odd = false;
        for (p0, p1) in edges(poly) {
            if (p0[1] > pt[1]) != (p1[1] > pt[1]) {
                let u = p0[0] + (pt[1] - p0[1]) / (p1[1] - p0[1]) * (p1[0] - p0[0]);
                if pt[0] < u {
                    odd = !odd;
                }
            }
        }
        odd
    };
    let centroid = |p: &[[f64; 2]]| {
        let c = area_properties(p);
        [c.cu, c.cv]
    };
    a.iter().any(|&v| inside(v, b))
        || b.iter().any(|&v| inside(v, a))
        || inside(centroid(a), b)
        || inside(centroid(b), a)
}

/// Clips a polygon to the rectangle [u0, u1] × [v0, v1].
pub fn clip_rect(p: &[[f64; 2]], u0: f64, u1: f64, v0: f64, v1: f64) -> Vec<[f64; 2]> {
    let mut out = p.to_vec();
    // Each edge of the window as (axis, bound, keep-greater).
    for (axis, bound, greater) in [(0, u0, true), (0, u1, false), (1, v0, true), (1, v1, false)] {
        if out.is_empty() {
            break;
        }
        let inside = |q: &[f64; 2]| {
            if greater {
                q[axis] >= bound
            } else {
                q[axis] <= bound
            }
        };
        let input = std::mem::take(&mut out);
        let n = input.len();
        for k in 0..n {
            let cur = input[k];
            let prev = input[(k + n - 1) % n];
            let (ci, pi) = (inside(&cur), inside(&prev));
            if ci != pi {
                let t = (bound - prev[axis]) / (cur[axis] - prev[axis]);
                out.push([
                    prev[0] + t * (cur[0] - prev[0]),
                    prev[1] + t * (cur[1] - prev[1]),
                ]);
            }
            if ci {
                out.push(cur);
            }
        }
    }
    out
}
