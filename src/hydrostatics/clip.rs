//! The hull mesh clipped at an inclined waterplane: submerged volume, centre of buoyancy,
//! wetted area and the waterplane's area and second moments, at any pose.
//!
//! The waterplane is given in the ship frame S by its upward unit normal n (world up seen from
//! the ship) and offset d: water is where n·r < d. Volume and centroid come from signed
//! tetrahedra with their apex on the waterplane, so the lid needs no triangles (model book
//! §10.2). The waterplane polygon's properties come from Green's theorem over the cut edges,
//! each taken with the orientation of the lid (outward normal +n); no loop assembly is needed.

use nalgebra::Vector3;

use crate::hull::HullMesh;

/// A waterplane in the ship frame: n·r = d with n the unit upward normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waterplane {
    /// Unit upward normal (world +z expressed in the ship frame).
    pub normal: Vector3<f64>,
    /// Offset along the normal, m.
    pub offset: f64,
}

impl Waterplane {
    /// The still-water plane of a ship at heel φ (about +x, positive lowers starboard), trim θ
    /// (about +y, positive bow down) and offset d. World from ship is R = Ry(θ)·Rx(φ), so
    /// n = Rᵀ e_z = (−sin θ, sin φ cos θ, cos φ cos θ).
    pub fn from_angles(heel: f64, trim: f64, offset: f64) -> Self {
        Waterplane {
            normal: Vector3::new(
                -trim.sin(),
                heel.sin() * trim.cos(),
                heel.cos() * trim.cos(),
            ),
            offset,
        }
    }

    /// In-plane unit axes (longitudinal e_l, transverse e_t) with e_l × e_t = n.
    pub fn axes(&self) -> (Vector3<f64>, Vector3<f64>) {
        let n = self.normal;
        let el = (Vector3::x() - n * n.x).normalize();
        let et = n.cross(&el);
        (el, et)
    }

    /// Height of the waterplane above the baseline, measured along ship z, at (x, y), m.
    pub fn z_at(&self, x: f64, y: f64) -> f64 {
        (self.offset - self.normal.x * x - self.normal.y * y) / self.normal.z
    }
}

/// What lies below a waterplane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Submerged {
    /// Submerged volume, m³.
    pub volume: f64,
    /// Centre of buoyancy in the ship frame, m.
    pub centroid: Vector3<f64>,
    /// Wetted hull area, m².
    pub wetted_area: f64,
    /// Waterplane area, m².
    pub awp: f64,
    /// Centroid of the waterplane (centre of flotation), ship frame, m.
    pub flotation: Vector3<f64>,
    /// Second moment of the waterplane about its longitudinal axis e_l through the centre of
    /// flotation, m⁴ (transverse stability).
    pub i_t: f64,
    /// Second moment about the transverse axis e_t through the centre of flotation, m⁴.
    pub i_l: f64,
}

/// Clips the mesh at the waterplane and integrates.
pub fn submerged(mesh: &HullMesh, plane: &Waterplane) -> Submerged {
    let n = plane.normal;
    let o = n * plane.offset;
    let (el, et) = plane.axes();
    let mut vol6 = 0.0;
    let mut mom = Vector3::zeros();
    let mut wet = 0.0;
    // Waterplane polygon integrals over lid edges in (u, v) = ((p−o)·e_l, (p−o)·e_t).
    let (mut a2, mut su, mut sv, mut suu, mut svv) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut lid_edge = |p: Vector3<f64>, q: Vector3<f64>| {
        let (u0, v0) = ((p - o).dot(&el), (p - o).dot(&et));
        let (u1, v1) = ((q - o).dot(&el), (q - o).dot(&et));
        let cr = u0 * v1 - u1 * v0;
        a2 += cr;
        su += (u0 + u1) * cr;
        sv += (v0 + v1) * cr;
        suu += (u0 * u0 + u0 * u1 + u1 * u1) * cr;
        svv += (v0 * v0 + v0 * v1 + v1 * v1) * cr;
    };
    let mut add_tri = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>| {
        let (ra, rb, rc) = (a - o, b - o, c - o);
        let v = ra.dot(&rb.cross(&rc));
        vol6 += v;
        mom += v * (ra + rb + rc);
        wet += 0.5 * (b - a).cross(&(c - a)).norm();
    };
    for t in 0..mesh.triangles.len() {
        let p = mesh.corners(t);
        let h = [
            n.dot(&p[0]) - plane.offset,
            n.dot(&p[1]) - plane.offset,
            n.dot(&p[2]) - plane.offset,
        ];
        let wet_count = h.iter().filter(|&&v| v <= 0.0).count();
        match wet_count {
            0 => {}
            3 => add_tri(p[0], p[1], p[2]),
            1 => {
                let k = (0..3).find(|&k| h[k] <= 0.0).expect("one wet vertex");
                let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                let (ha, hb, hc) = (h[k], h[(k + 1) % 3], h[(k + 2) % 3]);
                let pab = a + (b - a) * (ha / (ha - hb));
                let pac = a + (c - a) * (ha / (ha - hc));
                add_tri(a, pab, pac);
                lid_edge(pac, pab);
            }
            _ => {
                let k = (0..3).find(|&k| h[k] > 0.0).expect("one dry vertex");
                let (dry, a, b) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                let (hd, ha, hb) = (h[k], h[(k + 1) % 3], h[(k + 2) % 3]);
                let pbo = b + (dry - b) * (hb / (hb - hd));
                let poa = dry + (a - dry) * (hd / (hd - ha));
                add_tri(a, b, pbo);
                add_tri(a, pbo, poa);
                lid_edge(poa, pbo);
            }
        }
    }
    let volume = vol6 / 6.0;
    let centroid = if vol6 != 0.0 {
        o + mom / (4.0 * vol6)
    } else {
        o
    };
    let awp = 0.5 * a2;
    let (ubar, vbar) = if a2 != 0.0 {
        (su / (3.0 * a2), sv / (3.0 * a2))
    } else {
        (0.0, 0.0)
    };
    let i_uu = suu / 12.0; // ∫ u² dA
    let i_vv = svv / 12.0; // ∫ v² dA
    Submerged {
        volume,
        centroid,
        wetted_area: wet,
        awp,
        flotation: o + el * ubar + et * vbar,
        i_t: i_vv - awp * vbar * vbar,
        i_l: i_uu - awp * ubar * ubar,
    }
}
