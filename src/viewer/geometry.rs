//! Meshes for the viewer: the sea grid, the hull split at its equilibrium waterline, decks and
//! compartments (boxes, or the STL files the spec names, stretched to their boxes).

use std::path::PathBuf;

use kiss3d::prelude::*;
use nalgebra::{UnitQuaternion, Vector3};

use crate::convert::vec_to_glam;
use crate::ship::Ship;
use crate::vessel::VesselModel;
use crate::weights::WeightSummary;

/// A mesh part: vertices, triangles, colour.
pub type Part = (Vec<Vec3>, Vec<[u32; 3]>, Color);

/// A grid's vertices, triangles and the (x, y) of each vertex.
pub type Grid = (Vec<Vec3>, Vec<[u32; 3]>, Vec<(f32, f32)>);

/// An n × n grid over [x0, x1] × [y0, y1] at z = 0, with the (x, y) of each vertex.
pub fn sea_grid(x0: f64, x1: f64, y0: f64, y1: f64, n: usize) -> Grid {
    let mut v = Vec::new();
    let mut xy = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let x = (x0 + (x1 - x0) * i as f64 / n as f64) as f32;
            let y = (y0 + (y1 - y0) * j as f64 / n as f64) as f32;
            v.push(Vec3::new(x, y, 0.0));
            xy.push((x, y));
        }
    }
    let mut f = Vec::new();
    let w = (n + 1) as u32;
    for j in 0..n as u32 {
        for i in 0..n as u32 {
            let a = j * w + i;
            f.push([a, a + 1, a + w + 1]);
            f.push([a, a + w + 1, a + w]);
        }
    }
    (v, f, xy)
}

fn push_tri(part: &mut Part, a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) {
    let n = part.0.len() as u32;
    part.0
        .extend([vec_to_glam(&a), vec_to_glam(&b), vec_to_glam(&c)]);
    part.1.push([n, n + 1, n + 2]);
}

/// Splits a triangle by the plane n·r = d into the parts below and above.
fn split(p: [Vector3<f64>; 3], n: &Vector3<f64>, d: f64, below: &mut Part, above: &mut Part) {
    let h: Vec<f64> = p.iter().map(|v| n.dot(v) - d).collect();
    let under = h.iter().filter(|x| **x <= 0.0).count();
    if under == 3 {
        return push_tri(below, p[0], p[1], p[2]);
    }
    if under == 0 {
        return push_tri(above, p[0], p[1], p[2]);
    }
    // Rotate so that vertex 0 is the lone one on its side.
    let lone_below = under == 1;
    let k = (0..3)
        .find(|&k| (h[k] <= 0.0) == lone_below)
        .expect("a lone vertex");
    let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
    let (ha, hb, hc) = (h[k], h[(k + 1) % 3], h[(k + 2) % 3]);
    let pab = a + (b - a) * (ha / (ha - hb));
    let pac = a + (c - a) * (ha / (ha - hc));
    let (lone, pair) = if lone_below {
        (below, above)
    } else {
        (above, below)
    };
    push_tri(lone, a, pab, pac);
    push_tri(pair, pab, b, c);
    push_tri(pair, pab, c, pac);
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

/// The parts of a vessel in its body frame (origin at the CG): hull above and below the
/// equilibrium waterline, decks, and compartments.
pub fn vessel_meshes(
    m: &VesselModel,
    ship: &Ship,
    w: &WeightSummary,
    stl_dirs: &[PathBuf],
) -> Vec<Part> {
    let mut upper: Part = (Vec::new(), Vec::new(), Color::new(0.85, 0.85, 0.82, 0.55));
    let mut lower: Part = (Vec::new(), Vec::new(), Color::new(0.72, 0.16, 0.14, 1.0));
    // The still-water plane in the body frame at equilibrium: world z = 0.
    let tilt: UnitQuaternion<f64> = m.tilt_eq;
    let n = tilt.inverse() * Vector3::z();
    let d = -m.z_eq;
    for t in &m.mesh.triangles {
        let p = [
            m.mesh.vertices[t[0] as usize],
            m.mesh.vertices[t[1] as usize],
            m.mesh.vertices[t[2] as usize],
        ];
        split(p, &n, d, &mut lower, &mut upper);
    }
    let mut decks: Part = (Vec::new(), Vec::new(), Color::new(0.55, 0.55, 0.6, 1.0));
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
            &mut decks,
            centre,
            Vector3::new(dk.x_fwd - dk.x_aft, breadth, dk.thickness.max(0.05)),
        );
    }
    let mut boxes: Part = (Vec::new(), Vec::new(), Color::new(0.9, 0.72, 0.45, 1.0));
    for o in &ship.objects {
        let (Some(size), true) = (o.box_dims, o.design_state.exists) else {
            continue;
        };
        let p = o.design_state.position;
        let centre = Vector3::new(p.x, p.y, p.z + size.z / 2.0) - w.cg;
        let found = o.file_3d.as_ref().is_some_and(|f| {
            stl_dirs
                .iter()
                .any(|dir| stl(&mut boxes, &dir.join(f), centre, size))
        });
        if !found {
            cube(&mut boxes, centre, size);
        }
    }
    vec![lower, upper, decks, boxes]
}
