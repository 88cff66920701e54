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
use crate::polygon::{EdgeSums, clip_triangle};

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
    submerged_parts(mesh, plane, true)
}

/// [`submerged`] without the wetted area (left at zero: it costs a square root per wet
/// triangle and the equilibrium iterations do not need it).
pub(crate) fn submerged_without_area(mesh: &HullMesh, plane: &Waterplane) -> Submerged {
    submerged_parts(mesh, plane, false)
}

fn submerged_parts(mesh: &HullMesh, plane: &Waterplane, area: bool) -> Submerged {
    let n = plane.normal;
    let o = n * plane.offset;
    let (el, et) = plane.axes();
    let mut vol6 = 0.0;
    let mut mom = Vector3::zeros();
    let mut wet = 0.0;
    // Waterplane polygon integrals over lid edges in (u, v) = ((p−o)·e_l, (p−o)·e_t).
    let mut lid = EdgeSums::default();
    for t in 0..mesh.triangles.len() {
        let p = mesh.corners(t);
        let h = [
            n.dot(&p[0]) - plane.offset,
            n.dot(&p[1]) - plane.offset,
            n.dot(&p[2]) - plane.offset,
        ];
        clip_triangle(
            p,
            h,
            |a, b, c| {
                let (ra, rb, rc) = (a - o, b - o, c - o);
                let v = ra.dot(&rb.cross(&rc));
                vol6 += v;
                mom += v * (ra + rb + rc);
                if area {
                    wet += 0.5 * (b - a).cross(&(c - a)).norm();
                }
            },
            |p, q| {
                lid.add(
                    (p - o).dot(&el),
                    (p - o).dot(&et),
                    (q - o).dot(&el),
                    (q - o).dot(&et),
                )
            },
        );
    }
    let volume = vol6 / 6.0;
    let centroid = if vol6 != 0.0 {
        o + mom / (4.0 * vol6)
    } else {
        o
    };
    let wp = lid.properties();
    Submerged {
        volume,
        centroid,
        wetted_area: wet,
        awp: wp.area,
        flotation: o + el * wp.cu + et * wp.cv,
        i_t: wp.ivv,
        i_l: wp.iuu,
    }
}
