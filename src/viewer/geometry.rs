//! Meshes for the viewer: the sea grid, the hull with its outline edges, the superstructure,
//! decks and compartments (boxes, or the STL files the spec names, stretched to their boxes).

use std::path::PathBuf;

use kiss3d::prelude::*;
use nalgebra::Vector3;

use crate::convert::vec_to_glam;
use crate::ship::Ship;
use crate::vessel::VesselModel;
use crate::weights::WeightSummary;

/// A mesh part: vertices, triangles, colour.
pub type Part = (Vec<Vec3>, Vec<[u32; 3]>, Color);

/// A grid's vertices and triangles.
pub type Grid = (Vec<Vec3>, Vec<[u32; 3]>);

/// A (2n + 1) × (2n + 1) grid at z = 0 centred on (cx, cy) and reaching `radius` metres along x
/// and y, its cells growing quadratically away from the centre: about 0.15 `radius / n` metres
/// there, so that waves near the vessels are resolved and the sea still reaches the horizon.
/// The viewer's shader displaces the vertices by the wave field.
pub fn sea_grid(cx: f64, cy: f64, radius: f64, n: usize) -> Grid {
    let m = 2 * n + 1;
    // Near the centre a linear part keeps the cells from vanishing.
    let coord = |i: usize| {
        let s = (i as f64 - n as f64) / n as f64;
        radius * s * (0.15 + 0.85 * s.abs())
    };
    let mut v = Vec::with_capacity(m * m);
    for j in 0..m {
        for i in 0..m {
            v.push(Vec3::new(
                (cx + coord(i)) as f32,
                (cy + coord(j)) as f32,
                0.0,
            ));
        }
    }
    let mut f = Vec::with_capacity(2 * (m - 1) * (m - 1));
    let w = m as u32;
    for j in 0..w - 1 {
        for i in 0..w - 1 {
            let a = j * w + i;
            f.push([a, a + 1, a + w + 1]);
            f.push([a, a + w + 1, a + w]);
        }
    }
    (v, f)
}

fn push_tri(part: &mut Part, a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) {
    let n = part.0.len() as u32;
    part.0
        .extend([vec_to_glam(&a), vec_to_glam(&b), vec_to_glam(&c)]);
    part.1.push([n, n + 1, n + 2]);
}

fn cube(part: &mut Part, centre: Vector3<f64>, size: Vector3<f64>) {
    let h = size / 2.0;
    let corner = |i: usize| {
        centre
            + Vector3::new(
                if i & 1 == 0 { -h.x } else { h.x },
                if i & 2 == 0 { -h.y } else { h.y },
                if i & 4 == 0 { -h.z } else { h.z },
            )
    };
    for q in [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ] {
        push_tri(part, corner(q[0]), corner(q[1]), corner(q[2]));
        push_tri(part, corner(q[0]), corner(q[2]), corner(q[3]));
    }
}

/// Reads an STL file and maps its bounding box onto `size` around `centre`.
fn stl(part: &mut Part, file: &std::path::Path, centre: Vector3<f64>, size: Vector3<f64>) -> bool {
    let Ok(mut f) = std::fs::File::open(file) else {
        return false;
    };
    let Ok(mesh) = stl_io::read_stl(&mut f) else {
        return false;
    };
    let pts: Vec<Vector3<f64>> = mesh
        .vertices
        .iter()
        .map(|v| Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64))
        .collect();
    if pts.is_empty() {
        return false;
    }
    let (mut lo, mut hi) = (pts[0], pts[0]);
    for p in &pts {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let ext = hi - lo;
    let map = |p: &Vector3<f64>| {
        let mut q = Vector3::zeros();
        for k in 0..3 {
            let s = if ext[k] > 0.0 {
                (p[k] - lo[k]) / ext[k] - 0.5
            } else {
                0.0
            };
            q[k] = centre[k] + s * size[k];
        }
        q
    };
    for t in &mesh.faces {
        push_tri(
            part,
            map(&pts[t.vertices[0]]),
            map(&pts[t.vertices[1]]),
            map(&pts[t.vertices[2]]),
        );
    }
    true
}

/// The parts of a vessel in its body frame (origin at the CG), m.
pub struct VesselParts {
    /// The hull shell (the viewer's shader splits it at the instantaneous surface).
    pub hull: Part,
    /// Objects above the hull's depth (deckhouses, cranes): always shown.
    pub superstructure: Part,
    /// Decks and the objects within the hull: shown on request.
    pub compartments: Part,
    /// Sharp edges of the hull (dihedral angle above 35° or open), drawn as outlines.
    pub edges: Vec<(Vec3, Vec3)>,
    /// Number of objects the spec places (those that exist).
    pub objects: usize,
}

/// Dry hull (topsides, charcoal: neither sky nor sea).
pub const HULL_DRY: Color = Color::new(0.24, 0.25, 0.27, 1.0);
/// Wetted hull (antifouling red).
pub const HULL_WET: [f32; 3] = [0.62, 0.1, 0.08];
const SUPERSTRUCTURE: Color = Color::new(0.97, 0.97, 0.95, 1.0);
const COMPARTMENTS: Color = Color::new(0.9, 0.72, 0.45, 1.0);

/// The hull's sharp and open edges, body frame.
fn sharp_edges(m: &VesselModel) -> Vec<(Vec3, Vec3)> {
    use std::collections::HashMap;
    let v = &m.mesh.vertices;
    let mut faces: HashMap<(u32, u32), Vec<Vector3<f64>>> = HashMap::new();
    for t in &m.mesh.triangles {
        let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
        let n = (b - a).cross(&(c - a));
        let n = if n.norm() > 0.0 { n.normalize() } else { n };
        for (p, q) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            faces.entry((p.min(q), p.max(q))).or_default().push(n);
        }
    }
    let cos_limit = 35f64.to_radians().cos();
    let mut out: Vec<(Vec3, Vec3)> = faces
        .iter()
        .filter(|(_, ns)| ns.len() != 2 || ns[0].dot(&ns[1]) < cos_limit)
        .map(|((p, q), _)| (vec_to_glam(&v[*p as usize]), vec_to_glam(&v[*q as usize])))
        .collect();
    // A stable order, so that frames do not depend on the hash map's.
    out.sort_by(|a, b| {
        (a.0.x, a.0.y, a.0.z, a.1.x)
            .partial_cmp(&(b.0.x, b.0.y, b.0.z, b.1.x))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    out
}

/// The parts of a vessel in its body frame (origin at the CG): hull, superstructure,
/// compartments (decks and the objects within the hull) and the hull's outline edges.
pub fn vessel_meshes(
    m: &VesselModel,
    ship: &Ship,
    w: &WeightSummary,
    stl_dirs: &[PathBuf],
) -> VesselParts {
    let mut hull: Part = (Vec::new(), Vec::new(), HULL_DRY);
    for t in &m.mesh.triangles {
        push_tri(
            &mut hull,
            m.mesh.vertices[t[0] as usize],
            m.mesh.vertices[t[1] as usize],
            m.mesh.vertices[t[2] as usize],
        );
    }
    let mut compartments: Part = (Vec::new(), Vec::new(), COMPARTMENTS);
    let g = ship.grid();
    for dk in &ship.decks {
        let b = g
            .waterline_extended(dk.z_floor)
            .iter()
            .cloned()
            .fold(0.0, f64::max)
            * 2.0;
        let breadth = dk.breadth.min(b);
        let centre = Vector3::new(
            0.5 * (dk.x_aft + dk.x_fwd),
            dk.y_centre,
            dk.z_floor + dk.thickness / 2.0,
        ) - w.cg;
        cube(
            &mut compartments,
            centre,
            Vector3::new(dk.x_fwd - dk.x_aft, breadth, dk.thickness.max(0.05)),
        );
    }
    let mut superstructure: Part = (Vec::new(), Vec::new(), SUPERSTRUCTURE);
    let mut objects = 0;
    for o in &ship.objects {
        let (Some(size), true) = (o.box_dims, o.design_state.exists) else {
            continue;
        };
        objects += 1;
        let p = o.design_state.position;
        // Objects standing on or above the hull's depth are superstructure.
        let part = if p.z >= ship.dims.depth - 0.05 {
            &mut superstructure
        } else {
            &mut compartments
        };
        let centre = Vector3::new(p.x, p.y, p.z + size.z / 2.0) - w.cg;
        let found = o.file_3d.as_deref().is_some_and(|f| {
            stl_dirs
                .iter()
                .any(|dir| stl(part, &dir.join(f), centre, size))
        });
        if !found {
            cube(part, centre, size);
        }
    }
    VesselParts {
        hull,
        superstructure,
        compartments,
        edges: sharp_edges(m),
        objects,
    }
}
