//! Plane polygons: area, centroid and second moments (shoelace / Green's theorem), and clipping
//! to an axis-aligned rectangle (Sutherland–Hodgman, valid for any simple subject polygon).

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

/// Area properties of a closed polygon (last vertex joins the first).
pub fn area_properties(p: &[[f64; 2]]) -> AreaProperties {
    let n = p.len();
    if n < 3 {
        return AreaProperties::default();
    }
    let (mut a2, mut su, mut sv, mut suu, mut svv) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let [u0, v0] = p[k];
        let [u1, v1] = p[(k + 1) % n];
        let cr = u0 * v1 - u1 * v0;
        a2 += cr;
        su += (u0 + u1) * cr;
        sv += (v0 + v1) * cr;
        suu += (u0 * u0 + u0 * u1 + u1 * u1) * cr;
        svv += (v0 * v0 + v0 * v1 + v1 * v1) * cr;
    }
    if a2 == 0.0 {
        return AreaProperties::default();
    }
    let area = a2 / 2.0;
    let cu = su / (3.0 * a2);
    let cv = sv / (3.0 * a2);
    AreaProperties {
        area,
        cu,
        cv,
        iuu: suu / 12.0 - area * cu * cu,
        ivv: svv / 12.0 - area * cv * cv,
    }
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
