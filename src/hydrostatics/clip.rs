//! The hull mesh clipped at an inclined waterplane: submerged volume, centre of buoyancy,
//! wetted area and the waterplane's area and second moments, at any pose.
//!
//! The waterplane is given in the ship frame S by its upward unit normal n (world up seen from
//! the ship) and offset d: water is where n·r < d. Volume and centroid come from signed
//! tetrahedra with their apex on the waterplane, so the lid needs no triangles (model book
//! §10.2). The waterplane polygon's properties come from Green's theorem over the cut edges,
//! each taken with the orientation of the lid (outward normal +n); no loop assembly is needed.

use nalgebra::Vector3;
use wide::f64x4;

use crate::lanes::Quad;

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

fn submerged_parts(mesh: &HullMesh, plane: &Waterplane, area: bool) -> Submerged {
    let mut sums = Sums::new(plane);
    sums.triangles(Tris::of(mesh), 0..mesh.triangles.len(), area, true);
    sums.finish()
}

/// The running integrals of a clip.
struct Sums {
    n: Vector3<f64>,
    offset: f64,
    o: Vector3<f64>,
    el: Vector3<f64>,
    et: Vector3<f64>,
    vol6: f64,
    mom: Vector3<f64>,
    wet: f64,
    /// Waterplane polygon integrals over lid edges in (u, v) = ((p−o)·e_l, (p−o)·e_t).
    lid: EdgeSums,
}

impl Sums {
    fn new(plane: &Waterplane) -> Self {
        debug_assert!(
            (plane.normal.norm() - 1.0).abs() < 1e-9,
            "a waterplane's normal is a unit vector: {:?}",
            plane.normal
        );
        let (el, et) = plane.axes();
        Sums {
            n: plane.normal,
            offset: plane.offset,
            o: plane.normal * plane.offset,
            el,
            et,
            vol6: 0.0,
            mom: Vector3::zeros(),
            wet: 0.0,
            lid: EdgeSums::default(),
        }
    }

    /// Clips and integrates triangles `range` of the mesh: volume and moment, the wetted
    /// area if `area`, the waterplane if `lid_too`.
    fn triangles(
        &mut self,
        mesh: Tris,
        range: impl Iterator<Item = usize>,
        area: bool,
        lid_too: bool,
    ) {
        let (n, o, el, et) = (self.n, self.o, self.el, self.et);
        for t in range {
            let p = mesh.corners(t);
            let h = [
                n.dot(&p[0]) - self.offset,
                n.dot(&p[1]) - self.offset,
                n.dot(&p[2]) - self.offset,
            ];
            let (vol6, mom, wet, lid) =
                (&mut self.vol6, &mut self.mom, &mut self.wet, &mut self.lid);
            clip_triangle(
                p,
                h,
                |a, b, c| {
                    let (ra, rb, rc) = (a - o, b - o, c - o);
                    let v = ra.dot(&rb.cross(&rc));
                    *vol6 += v;
                    *mom += v * (ra + rb + rc);
                    if area {
                        *wet += 0.5 * (b - a).cross(&(c - a)).norm();
                    }
                },
                |p, q| {
                    if lid_too {
                        lid.add(
                            (p - o).dot(&el),
                            (p - o).dot(&et),
                            (q - o).dot(&el),
                            (q - o).dot(&et),
                        )
                    }
                },
            );
        }
    }

    /// [`Sums::triangles`] over the triangles with corners `tris` in straight-line code: the
    /// corners taken from the waterplane origin o (so a height is n·(p − o)), the cases told by
    /// a mask of the wet corners, with the wetted area if `AREA` and the waterplane if `LID`.
    /// The same sub-triangles and cut edges, in the same orientation, as [`clip_triangle`]'s
    /// (to round-off: the corners are measured from o).
    #[inline(always)]
    fn leaf<const AREA: bool, const LID: bool>(&mut self, tris: &[[Vector3<f64>; 3]]) {
        let (n, o) = (self.n, self.o);
        for [a, b, c] in tris {
            let (a, b, c) = (a - o, b - o, c - o);
            let (ha, hb, hc) = (n.dot(&a), n.dot(&b), n.dot(&c));
            let mask = (ha <= 0.0) as u8 | ((hb <= 0.0) as u8) << 1 | ((hc <= 0.0) as u8) << 2;
            match mask {
                0 => {}
                7 => self.wet_triangle::<AREA>(a, b, c),
                // The two cut cases rotate their corners apart: one match that rotates the
                // lone corner first and then branches costs a still-water step 4 % more.
                1 | 2 | 4 => {
                    // One wet corner, put first.
                    let (a, b, c, ha, hb, hc) = match mask {
                        1 => (a, b, c, ha, hb, hc),
                        2 => (b, c, a, hb, hc, ha),
                        _ => (c, a, b, hc, ha, hb),
                    };
                    let pab = a + (b - a) * (ha / (ha - hb));
                    let pac = a + (c - a) * (ha / (ha - hc));
                    self.wet_triangle::<AREA>(a, pab, pac);
                    if LID {
                        self.lid_edge(&pac, &pab);
                    }
                }
                _ => {
                    // One dry corner d, put first.
                    let (d, a, b, hd, ha, hb) = match mask {
                        6 => (a, b, c, ha, hb, hc),
                        5 => (b, c, a, hb, hc, ha),
                        _ => (c, a, b, hc, ha, hb),
                    };
                    let pbd = b + (d - b) * (hb / (hb - hd));
                    let pda = d + (a - d) * (hd / (hd - ha));
                    self.wet_triangle::<AREA>(a, b, pbd);
                    self.wet_triangle::<AREA>(a, pbd, pda);
                    if LID {
                        self.lid_edge(&pda, &pbd);
                    }
                }
            }
        }
    }

    /// [`Sums::leaf`] without the wetted area and the waterplane, from each triangle's corners
    /// and its `tn` = (T, N) of [`Clipper`] (so 6 dV = T − o·N with no cross product): a wholly
    /// wet triangle adds 6 dV and 6 dV (P − 3o); one with a single wet corner a, the part
    /// (a, a + s (b − a), a + u (c − a)) cut off at the plane, whose 6 dV is s u times the
    /// whole's (the terms in a × a and a × (c − a) vanish against a); one with a single dry
    /// corner d, the whole less that part at d. The same integrals as `leaf` to round-off.
    ///
    /// The corners' heights n·p − d are taken four lanes at a time from `xyz` (see
    /// [`ClipIndex`]) with the plane `n4`, `d4` as lanes: the same operations, in the same
    /// order, as n.dot(p) − d.
    #[inline(always)]
    fn leaf_volume<Q: Quad>(
        &mut self,
        tris: &[[Vector3<f64>; 3]],
        tn: &[[f64; 4]],
        xyz: &[[f64x4; 3]],
        (n4, d4): (&[Q; 3], Q),
    ) {
        let o = self.o;
        let o3 = 3.0 * o;
        for (([a, b, c], tn), p) in tris.iter().zip(tn).zip(xyz) {
            let h = (n4[0] * Q::load(&p[0]) + n4[1] * Q::load(&p[1])) + n4[2] * Q::load(&p[2]) - d4;
            let mask = h.le_bits(Q::splat(0.0)) & 0b111;
            if mask == 0 {
                continue;
            }
            let [ha, hb, hc, _] = h.to_array();
            // 6 dV of the whole triangle from o.
            let v = tn[0] - (o.x * tn[1] + o.y * tn[2] + o.z * tn[3]);
            match mask {
                7 => {
                    self.vol6 += v;
                    self.mom += v * (a + b + c - o3);
                }
                1 | 2 | 4 => {
                    // One wet corner, put first (the corners turned, not reversed).
                    let (a, b, c, ha, hb, hc) = match mask {
                        1 => (a, b, c, ha, hb, hc),
                        2 => (b, c, a, hb, hc, ha),
                        _ => (c, a, b, hc, ha, hb),
                    };
                    let (s, u) = (ha / (ha - hb), ha / (ha - hc));
                    let w = s * u * v;
                    self.vol6 += w;
                    self.mom += w * (3.0 * a - o3 + s * (b - a) + u * (c - a));
                }
                _ => {
                    // One dry corner e, put first: the whole less the dry part at e.
                    let (e, a, b, he, ha, hb) = match mask {
                        6 => (a, b, c, ha, hb, hc),
                        5 => (b, c, a, hb, hc, ha),
                        _ => (c, a, b, hc, ha, hb),
                    };
                    let (s, u) = (he / (he - ha), he / (he - hb));
                    let w = s * u * v;
                    self.vol6 += v - w;
                    self.mom +=
                        v * (e + a + b - o3) - w * (3.0 * e - o3 + s * (a - e) + u * (b - e));
                }
            }
        }
    }

    /// Adds the closed form in o of the sums `wet` of wholly wet triangles (see [`Clipper`]),
    /// with their area if `AREA`.
    fn closed_form<const AREA: bool>(&mut self, wet: &ClusterSums) {
        let o = self.o;
        self.vol6 += wet.t - o.dot(&wet.n);
        self.mom += wet.tp - 3.0 * o * wet.t - wet.pn * o + 3.0 * o * o.dot(&wet.n);
        if AREA {
            self.wet += wet.area;
        }
    }

    /// Adds the wet triangle (a, b, c), corners from o.
    #[inline(always)]
    fn wet_triangle<const AREA: bool>(
        &mut self,
        a: Vector3<f64>,
        b: Vector3<f64>,
        c: Vector3<f64>,
    ) {
        let v = a.dot(&b.cross(&c));
        self.vol6 += v;
        self.mom += v * (a + b + c);
        if AREA {
            self.wet += 0.5 * (b - a).cross(&(c - a)).norm();
        }
    }

    /// Adds the lid edge p → q, ends from o.
    #[inline(always)]
    fn lid_edge(&mut self, p: &Vector3<f64>, q: &Vector3<f64>) {
        self.lid.add(
            p.dot(&self.el),
            p.dot(&self.et),
            q.dot(&self.el),
            q.dot(&self.et),
        );
    }

    fn finish(self) -> Submerged {
        let o = self.o;
        let volume = self.vol6 / 6.0;
        let centroid = if self.vol6 != 0.0 {
            o + self.mom / (4.0 * self.vol6)
        } else {
            o
        };
        let wp = self.lid.properties();
        Submerged {
            volume,
            centroid,
            wetted_area: self.wet,
            awp: wp.area,
            flotation: o + self.el * wp.cu + self.et * wp.cv,
            i_t: wp.ivv,
            i_l: wp.iuu,
        }
    }
}

/// Triangles per cluster of a [`Clipper`], and per sub-cluster.
const CLUSTER: usize = 32;
const SUB: usize = 2;

/// A mesh prepared for many clips (the equilibrium and GZ iterations): its triangles in
/// compact clusters, each with its bounding box and the integrals that make a wholly submerged
/// cluster's contribution a closed form in the waterplane origin o. For a wet triangle
/// (a, b, c), 6 dV = (a−o)·((b−o)×(c−o)) = T − o·N with T = a·(b×c) and N = a×b + b×c + c×a,
/// and its moment is 6 dV (P − 3o) with P = a + b + c; summed over a cluster these need
/// Σ T, Σ T P, Σ N, Σ P Nᵀ and the area, and being linear in them, the sums of the wholly
/// submerged clusters are added first and o applied once. Clusters wholly above the plane are
/// skipped; in those the plane cuts, sub-clusters of two triangles (in order of height) are
/// tried the same way, and only the sub-clusters the plane cuts are clipped triangle by
/// triangle: the same integrals as [`submerged`] to round-off (tested), at a fraction of the
/// cost.
#[derive(Debug, Clone)]
pub struct Clipper<'a> {
    mesh: Tris<'a>,
    index: ClipIndex,
}

/// The clusters of a [`Clipper`], owned (for a body that keeps them with its mesh).
#[derive(Debug, Clone)]
pub struct ClipIndex {
    /// This index's number among those built in the process (a clone keeps it: the same
    /// clusters), which a [`WetMemo`] checks.
    id: u64,
    /// The corners of the triangles in cluster order (a sub-cluster's span indexes this), m:
    /// the triangles a clip cuts are read in a row.
    corners: Vec<[Vector3<f64>; 3]>,
    /// Per triangle of `corners`: its T = a·(b×c) (m³) and N = a×b + b×c + c×a (m², three
    /// numbers; see [`Clipper`]).
    tn: Vec<[f64; 4]>,
    /// Per triangle of `corners`: its corners' x, y and z, each as lanes (a, b, c, 0), m.
    xyz: Vec<[f64x4; 3]>,
    /// The clusters; a cluster's span indexes `subs`.
    clusters: Level,
    /// The clusters' sub-clusters (triangles ordered by height within each cluster).
    subs: Level,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    closed_volume: f64,
}

/// The clusters (or sub-clusters) of a [`ClipIndex`] in the arrays a clip reads: the boxes,
/// which every clip tests, apart from the sums, which only a wholly wet one needs.
#[derive(Debug, Clone, Default)]
struct Level {
    /// The boxes four at a time, for [`Level::sides`]: centres' x, y, z and half-extents'
    /// x, y, z (the lanes past the last box are zero).
    quads: Vec<[f64x4; 6]>,
    /// What each covers: a cluster's sub-clusters, a sub-cluster's triangles in `corners`.
    spans: Vec<[u32; 2]>,
    sums: Vec<ClusterSums>,
}

impl Level {
    fn push(&mut self, c: &Cluster, span: std::ops::Range<usize>) {
        let (centre, half) = ((c.lo + c.hi) / 2.0, (c.hi - c.lo) / 2.0);
        let (q, lane) = (self.spans.len() / 4, self.spans.len() % 4);
        if lane == 0 {
            self.quads.push([f64x4::ZERO; 6]);
        }
        let values = [centre.x, centre.y, centre.z, half.x, half.y, half.z];
        for (v, x) in self.quads[q].iter_mut().zip(values) {
            let mut a = v.to_array();
            a[lane] = x;
            *v = f64x4::new(a);
        }
        self.spans.push([span.start as u32, span.end as u32]);
        self.sums.push(c.sums);
    }

    /// Calls `f(k, wholly_wet)` for each box k of `range` that is not wholly above the plane
    /// (see [`Level::sides`]), in order: its sums are to be added if it is wholly under it, its
    /// contents clipped if it is cut.
    #[inline(always)]
    fn each_not_dry<Q: Quad>(
        &self,
        range: std::ops::Range<usize>,
        plane4: Plane4<Q>,
        mut f: impl FnMut(usize, bool),
    ) {
        for q in range.start / 4..range.end.div_ceil(4) {
            let (dry, wet) = self.sides(q, plane4);
            let mut todo = lanes_of(q, range.clone()) & !dry;
            while todo != 0 {
                let i = todo.trailing_zeros();
                todo &= todo - 1;
                f(4 * q + i as usize, wet & (1 << i) != 0);
            }
        }
    }

    /// Where boxes 4q to 4q + 3 lie against the plane n·r = d (`na` = |n| by component,
    /// each as four equal lanes), as two masks with bit i for box 4q + i: the boxes wholly
    /// above it and those wholly under it (the rest are cut; bits past the last box mean
    /// nothing). With c a box's centre and r = |n|·h for its half-extents h, it is wholly above
    /// where n·c − d − r > 0, else wholly under where n·c − d + r > 0 fails (a NaN included),
    /// else cut.
    #[inline(always)]
    fn sides<Q: Quad>(&self, q: usize, (n, na, d): Plane4<Q>) -> (u32, u32) {
        let [cx, cy, cz, hx, hy, hz] = self.quads[q].each_ref().map(Q::load);
        let mid = (n[0] * cx + n[1] * cy) + n[2] * cz - d;
        let r = (na[0] * hx + na[1] * hy) + na[2] * hz;
        let zero = Q::splat(0.0);
        let dry = (mid - r).gt_bits(zero);
        let not_wet = (mid + r).gt_bits(zero);
        (dry, !not_wet & 0xf)
    }
}

/// A waterplane n·r = d as lanes: n, |n| by component, d, each in four equal lanes.
type Plane4<'a, Q> = (&'a [Q; 3], &'a [Q; 3], Q);

/// The closed-form sums of some triangles (see [`Clipper`]).
#[derive(Debug, Clone, Copy, Default)]
struct ClusterSums {
    t: f64,
    tp: Vector3<f64>,
    n: Vector3<f64>,
    pn: nalgebra::Matrix3<f64>,
    area: f64,
}

impl ClusterSums {
    const ZERO: ClusterSums = ClusterSums {
        t: 0.0,
        tp: Vector3::new(0.0, 0.0, 0.0),
        n: Vector3::new(0.0, 0.0, 0.0),
        pn: nalgebra::Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        area: 0.0,
    };

    #[inline]
    fn add(&mut self, o: &ClusterSums) {
        self.t += o.t;
        self.tp += o.tp;
        self.n += o.n;
        self.pn += o.pn;
        self.area += o.area;
    }
}

/// A cluster while the index is built: its box and sums.
#[derive(Debug, Clone)]
struct Cluster {
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    sums: ClusterSums,
}

impl Cluster {
    /// An empty box and zero sums.
    fn empty() -> Cluster {
        Cluster {
            lo: Vector3::repeat(f64::INFINITY),
            hi: Vector3::repeat(f64::NEG_INFINITY),
            sums: ClusterSums::ZERO,
        }
    }
}

/// The sub-cluster of triangles `range` of `order`: their bounding box and closed-form sums.
fn sub_cluster_of(mesh: Tris, order: &[u32], range: std::ops::Range<usize>) -> Cluster {
    let mut c = Cluster::empty();
    for &t in &order[range] {
        let [a, b, cc] = mesh.corners(t as usize);
        for p in [a, b, cc] {
            c.lo = c.lo.inf(&p);
            c.hi = c.hi.sup(&p);
        }
        let tt = a.dot(&b.cross(&cc));
        let nn = a.cross(&b) + b.cross(&cc) + cc.cross(&a);
        let pp = a + b + cc;
        c.sums.add(&ClusterSums {
            t: tt,
            tp: tt * pp,
            n: nn,
            pn: pp * nn.transpose(),
            area: 0.5 * (b - a).cross(&(cc - a)).norm(),
        });
    }
    c
}

/// The indices of `keys` (each below `buckets`) in order of key, ties in order of index: by
/// counting when there are at most `max_buckets` buckets, else by a comparison sort (the same
/// order).
fn order_by_key(keys: &[u64], buckets: u64, max_buckets: u64) -> Vec<u32> {
    debug_assert!(
        keys.iter().all(|&k| k < buckets),
        "a key beyond the buckets"
    );
    if buckets > max_buckets {
        let mut order: Vec<u32> = (0..keys.len() as u32).collect();
        order.sort_by_key(|&t| keys[t as usize]);
        return order;
    }
    let mut start = vec![0u32; buckets as usize + 1];
    for &k in keys {
        start[k as usize + 1] += 1;
    }
    for b in 1..start.len() {
        start[b] += start[b - 1];
    }
    let mut order = vec![0u32; keys.len()];
    for (t, &k) in keys.iter().enumerate() {
        order[start[k as usize] as usize] = t as u32;
        start[k as usize] += 1;
    }
    order
}

/// The extremes of n·p over the box [lo, hi], m.
fn box_extent(n: &Vector3<f64>, lo: &Vector3<f64>, hi: &Vector3<f64>) -> (f64, f64) {
    let (mut a, mut b) = (0.0, 0.0);
    for k in 0..3 {
        let (x, y) = (n[k] * lo[k], n[k] * hi[k]);
        a += x.min(y);
        b += x.max(y);
    }
    (a, b)
}

/// Vertices and triangles of a closed, outward mesh.
#[derive(Debug, Clone, Copy)]
pub struct Tris<'a> {
    /// Vertices, m.
    pub vertices: &'a [Vector3<f64>],
    /// Outward triangles.
    pub triangles: &'a [[u32; 3]],
}

impl<'a> Tris<'a> {
    /// The triangles of a hull mesh.
    pub fn of(mesh: &'a HullMesh) -> Self {
        Tris {
            vertices: &mesh.vertices,
            triangles: &mesh.triangles,
        }
    }

    fn corners(&self, t: usize) -> [Vector3<f64>; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }
}

impl<'a> Clipper<'a> {
    /// Prepares `mesh` (see [`ClipIndex::new`]).
    pub fn new(mesh: &'a HullMesh) -> Self {
        let mesh = Tris::of(mesh);
        Clipper {
            mesh,
            index: ClipIndex::new(mesh),
        }
    }

    /// The volume the closed mesh encloses, m³ (what it displaces wholly immersed, whatever
    /// the waterplane).
    pub fn closed_volume(&self) -> f64 {
        self.index.closed_volume
    }

    /// Bounds of n·p over the mesh's bounding box, m (a bracket for a waterplane offset).
    pub fn extent(&self, n: &Vector3<f64>) -> (f64, f64) {
        box_extent(n, &self.index.lo, &self.index.hi)
    }

    /// [`submerged`], with the wetted area if `area` (else zero).
    pub fn submerged(&self, plane: &Waterplane, area: bool) -> Submerged {
        self.index.submerged(self.mesh, plane, area)
    }
}

impl ClipIndex {
    /// Prepares `mesh`: its triangles grouped into compact patches (by side, and by their
    /// centroids in a grid of cells along x and z), 32 triangles at most per cluster.
    pub fn new(mesh: Tris) -> Self {
        let nt = mesh.triangles.len();
        let (mut glo, mut ghi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for v in mesh.vertices {
            glo = glo.inf(v);
            ghi = ghi.sup(v);
        }
        // Cells of about √CLUSTER triangles along each side of a patch of the shell.
        let cells = ((nt as f64 / CLUSTER as f64).sqrt().ceil()).max(1.0);
        let span = (ghi - glo).map(|x| x.max(1e-9));
        // Side, then x and z cells, as one dense number (a cell on the side of a hull is a
        // patch of its shell; a cell of the bottom, a strip across it).
        let per = cells as u64 + 1;
        let key = |t: usize| {
            let [a, b, c] = mesh.corners(t);
            let m = (a + b + c) / 3.0;
            let cell = |k: usize| (((m[k] - glo[k]) / span[k] * cells) as u64).min(cells as u64);
            ((m.y > 0.0) as u64 * per + cell(0)) * per + cell(2)
        };
        let keys: Vec<u64> = (0..nt).map(key).collect();
        // Counting needs a bucket per cell: 2 (cells + 1)² ≈ 2 nt/32 + 4 √(nt/32) + 2, fewer
        // than 16 per triangle (the comparison sort is the fallback for a larger count).
        let mut order = order_by_key(&keys, 2 * per * per, 16 * nt as u64 + 1024);
        let keyed: Vec<u64> = order.iter().map(|&t| keys[t as usize]).collect();
        // Three times each triangle's centroid height in the ship, for the sub-clusters' order.
        let zc: Vec<f64> = (0..nt)
            .map(|t| {
                let [a, b, c] = mesh.corners(t);
                a.z + b.z + c.z
            })
            .collect();
        let (mut subs, mut clusters) = (Level::default(), Level::default());
        let mut start = 0;
        while start < nt {
            // A cluster is a run of one cell (split when longer than CLUSTER).
            let k0 = keyed[start];
            let mut end = start + 1;
            while end < nt && end - start < CLUSTER && keyed[end] == k0 {
                end += 1;
            }
            // Sub-clusters of SUB triangles in order of height in the ship (a plane near the
            // waterline cuts only a few of them).
            order[start..end].sort_by(|&a, &b| zc[a as usize].total_cmp(&zc[b as usize]));
            let first = subs.spans.len();
            let mut cluster = Cluster::empty();
            let mut s0 = start;
            while s0 < end {
                let s1 = (s0 + SUB).min(end);
                let sub = sub_cluster_of(mesh, &order, s0..s1);
                cluster.lo = cluster.lo.inf(&sub.lo);
                cluster.hi = cluster.hi.sup(&sub.hi);
                cluster.sums.add(&sub.sums);
                subs.push(&sub, s0..s1);
                s0 = s1;
            }
            clusters.push(&cluster, first..subs.spans.len());
            start = end;
        }
        let closed_volume = clusters.sums.iter().map(|c| c.t).sum::<f64>() / 6.0;
        static BUILT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        ClipIndex {
            id: BUILT.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            corners: order.iter().map(|&t| mesh.corners(t as usize)).collect(),
            tn: order
                .iter()
                .map(|&t| {
                    let [a, b, c] = mesh.corners(t as usize);
                    let nn = a.cross(&b) + b.cross(&c) + c.cross(&a);
                    [a.dot(&b.cross(&c)), nn.x, nn.y, nn.z]
                })
                .collect(),
            xyz: order
                .iter()
                .map(|&t| {
                    let [a, b, c] = mesh.corners(t as usize);
                    [0, 1, 2].map(|k| f64x4::new([a[k], b[k], c[k], 0.0]))
                })
                .collect(),
            clusters,
            subs,
            lo: glo,
            hi: ghi,
            closed_volume,
        }
    }

    /// The volume the closed mesh encloses, m³.
    pub fn closed_volume(&self) -> f64 {
        self.closed_volume
    }

    /// The number of triangles of the mesh it was built for.
    pub fn triangle_count(&self) -> usize {
        self.corners.len()
    }

    /// [`submerged`] of `mesh` (the mesh this index was built for), with the wetted area if
    /// `area` (else zero).
    pub fn submerged(&self, mesh: Tris, plane: &Waterplane, area: bool) -> Submerged {
        self.clip(mesh, plane, area, true)
    }

    /// The submerged volume (m³) and its centroid (body frame, m) of `mesh` (the mesh this
    /// index was built for) under `plane`: [`Self::submerged`] without the wetted area and the
    /// waterplane, which a buoyancy force does not need.
    pub fn volume_and_centroid(&self, mesh: Tris, plane: &Waterplane) -> (f64, Vector3<f64>) {
        let s = self.clip(mesh, plane, false, false);
        (s.volume, s.centroid)
    }

    /// [`Self::volume_and_centroid`] remembering in `memo` which clusters were wholly under
    /// water: a body clipped at every step mostly finds the same ones again, and then their
    /// sums are not read again. The same result, bit for bit, as with a fresh memo.
    pub fn volume_and_centroid_memo(
        &self,
        mesh: Tris,
        plane: &Waterplane,
        memo: &mut WetMemo,
    ) -> (f64, Vector3<f64>) {
        if mesh.triangles.len() != self.corners.len() {
            return self.volume_and_centroid(mesh, plane);
        }
        let s = self.clip_clusters::<false, false>(plane, Some(memo));
        (s.volume, s.centroid)
    }

    fn clip(&self, mesh: Tris, plane: &Waterplane, area: bool, lid: bool) -> Submerged {
        if mesh.triangles.len() != self.corners.len() {
            // Not the mesh it was built for: clip it whole.
            let mut sums = Sums::new(plane);
            sums.triangles(mesh, 0..mesh.triangles.len(), area, lid);
            return sums.finish();
        }
        match (area, lid) {
            (false, false) => self.clip_clusters::<false, false>(plane, None),
            (true, false) => self.clip_clusters::<true, false>(plane, None),
            (false, true) => self.clip_clusters::<false, true>(plane, None),
            (true, true) => self.clip_clusters::<true, true>(plane, None),
        }
    }

    /// [`Self::clip`] by clusters, with the wetted area if `AREA` and the waterplane if `LID`:
    /// the sums of the clusters and sub-clusters wholly under water are added first and o
    /// applied once (the closed form is linear in them). With a memo, the wholly wet ones are
    /// marked first and their sums added (clusters, then sub-clusters, each in order) only if
    /// they are not the memo's.
    ///
    /// It runs in AVX registers on x86-64 CPUs that have AVX (detected at run time), else in
    /// `wide`'s portable lanes: the same operations in the same order, the same bits (tested).
    fn clip_clusters<const AREA: bool, const LID: bool>(
        &self,
        plane: &Waterplane,
        memo: Option<&mut WetMemo>,
    ) -> Submerged {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: this CPU has AVX (detected just above).
            return unsafe { self.clip_clusters_avx::<AREA, LID>(plane, memo) };
        }
        // SAFETY: the portable lanes run on any CPU.
        unsafe { self.clip_clusters_with::<f64x4, AREA, LID>(plane, memo) }
    }

    /// [`Self::clip_clusters`] in AVX registers.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn clip_clusters_avx<const AREA: bool, const LID: bool>(
        &self,
        plane: &Waterplane,
        memo: Option<&mut WetMemo>,
    ) -> Submerged {
        // SAFETY: this function is compiled with AVX and can only be called where it is
        // available.
        unsafe { self.clip_clusters_with::<crate::lanes::Avx, AREA, LID>(plane, memo) }
    }

    /// [`Self::clip_clusters`] in the four-lane arithmetic `Q` (what it calls in its loops is
    /// inlined, so that they are compiled for the caller's instruction set).
    ///
    /// # Safety
    ///
    /// `Q` must run on this CPU: [`crate::lanes::Avx`] only where AVX is available.
    #[inline(always)]
    unsafe fn clip_clusters_with<Q: Quad, const AREA: bool, const LID: bool>(
        &self,
        plane: &Waterplane,
        mut memo: Option<&mut WetMemo>,
    ) -> Submerged {
        let mut sums = Sums::new(plane);
        let (n, d) = (plane.normal, plane.offset);
        let na = n.abs();
        let mut wet = ClusterSums::ZERO;
        if let Some(m) = memo.as_deref_mut() {
            m.start(self);
        }
        let lanes = |v: Vector3<f64>| [v.x, v.y, v.z].map(Q::splat);
        let (n4, na4, d4) = (lanes(n), lanes(na), Q::splat(d));
        let plane4 = (&n4, &na4, d4);
        let count = self.clusters.spans.len();
        self.clusters
            .each_not_dry(0..count, plane4, |c, wholly_wet| {
                if wholly_wet {
                    match memo.as_deref_mut() {
                        Some(m) => mark(&mut m.now.0, c),
                        None => wet.add(&self.clusters.sums[c]),
                    }
                    return;
                }
                let [s0, s1] = self.clusters.spans[c];
                self.clip_subs::<Q, AREA, LID>(
                    s0 as usize..s1 as usize,
                    plane4,
                    &mut sums,
                    &mut wet,
                    memo.as_deref_mut(),
                );
            });
        if let Some(m) = memo {
            if m.known != Some(self.id) || m.now != m.last {
                let mut total = ClusterSums::ZERO;
                for (bits, level) in [(&m.now.0, &self.clusters), (&m.now.1, &self.subs)] {
                    for k in marked(bits) {
                        total.add(&level.sums[k]);
                    }
                }
                m.sums = total;
                m.known = Some(self.id);
                std::mem::swap(&mut m.now, &mut m.last);
            }
            wet = m.sums;
        }
        sums.closed_form::<AREA>(&wet);
        sums.finish()
    }

    /// The part of [`Self::clip_clusters`] for the sub-clusters `subs` of a cluster the plane
    /// (n, |n|, d, as lanes) cuts: the wholly wet ones marked in `memo` or added to `wet`, the
    /// cut ones clipped into `sums`, in order.
    #[inline(always)]
    fn clip_subs<Q: Quad, const AREA: bool, const LID: bool>(
        &self,
        subs: std::ops::Range<usize>,
        plane4: Plane4<Q>,
        sums: &mut Sums,
        wet: &mut ClusterSums,
        mut memo: Option<&mut WetMemo>,
    ) {
        self.subs.each_not_dry(subs, plane4, |sc, wholly_wet| {
            if wholly_wet {
                match memo.as_deref_mut() {
                    Some(m) => mark(&mut m.now.1, sc),
                    None => wet.add(&self.subs.sums[sc]),
                }
                return;
            }
            let [t0, t1] = self.subs.spans[sc];
            let span = t0 as usize..t1 as usize;
            if AREA || LID {
                sums.leaf::<AREA, LID>(&self.corners[span]);
            } else {
                sums.leaf_volume(
                    &self.corners[span.clone()],
                    &self.tn[span.clone()],
                    &self.xyz[span],
                    (plane4.0, plane4.2),
                );
            }
        });
    }
}

/// What a clip through a [`ClipIndex`] found wholly under water (its clusters and
/// sub-clusters, as bit sets) and those triangles' sums, for the next clip of the same body
/// (see [`ClipIndex::volume_and_centroid_memo`]). Start with the default.
#[derive(Debug, Clone, Default)]
pub struct WetMemo {
    /// The wholly wet clusters and sub-clusters found by the current clip.
    now: (Vec<u64>, Vec<u64>),
    /// Those found by the clip whose sums are `sums`.
    last: (Vec<u64>, Vec<u64>),
    sums: ClusterSums,
    /// The index (its number) `last` and `sums` are for, if any.
    known: Option<u64>,
}

impl WetMemo {
    /// Clears the current marks for a clip through `index` (the last clip's are kept, with the
    /// number of the index they were found in).
    fn start(&mut self, index: &ClipIndex) {
        let (wc, ws) = (
            index.clusters.spans.len().div_ceil(64),
            index.subs.spans.len().div_ceil(64),
        );
        self.now.0.clear();
        self.now.0.resize(wc, 0);
        self.now.1.clear();
        self.now.1.resize(ws, 0);
    }
}

/// The lanes of quad `q` (boxes 4q to 4q + 3) that are in `range`, as bits.
#[inline(always)]
fn lanes_of(q: usize, range: std::ops::Range<usize>) -> u32 {
    let lo = range.start.saturating_sub(4 * q).min(4);
    let hi = range.end.saturating_sub(4 * q).min(4);
    (0xf >> (4 - hi)) & !((1 << lo) - 1)
}

/// Sets bit `k` of `bits`.
#[inline]
fn mark(bits: &mut [u64], k: usize) {
    bits[k / 64] |= 1 << (k % 64);
}

/// The set bits of `bits`, in order.
fn marked(bits: &[u64]) -> impl Iterator<Item = usize> + '_ {
    bits.iter().enumerate().flat_map(|(w, &word)| {
        let mut rest = word;
        std::iter::from_fn(move || {
            (rest != 0).then(|| {
                let b = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                w * 64 + b
            })
        })
    })
}

#[cfg(test)]
mod tests {
    use super::{ClipIndex, Submerged, Tris, Waterplane, WetMemo, order_by_key};
    use nalgebra::Vector3;
    use wide::f64x4;

    /// The cube [0, s]³ as 12 outward triangles.
    fn cube(s: f64) -> (Vec<Vector3<f64>>, Vec<[u32; 3]>) {
        let v = (0..8)
            .map(|i| Vector3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * s)
            .collect();
        let t = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        (v, t)
    }

    #[test]
    fn planes_through_vertices_and_edges_clip_the_cube_exactly() {
        // The 2 m cube under planes that pass through its vertices (a height exactly 0, where
        // a corner's side is decided by ≤) and edges: the buoyancy-only clip equals the clip
        // with area and waterplane, and both the closed forms (x + y + z ≤ t: t³/6 less the
        // corners cut beyond the faces), to 1e-12 (round-off of a dozen terms of size 8).
        let (v, t) = cube(2.0);
        let tris = Tris {
            vertices: &v,
            triangles: &t,
        };
        let index = ClipIndex::new(tris);
        let corner = |t: f64| {
            let c = |x: f64| x.max(0.0).powi(3) / 6.0;
            c(t) - 3.0 * c(t - 2.0) + 3.0 * c(t - 4.0) - c(t - 6.0)
        };
        let diag = Vector3::new(1.0, 1.0, 1.0).normalize();
        let mut cases: Vec<(Vector3<f64>, f64, f64)> = [0.0, 1.0, 2.0]
            .iter()
            .map(|&h| (Vector3::z(), h, 4.0 * h))
            .collect();
        for k in 0..=6 {
            let t = k as f64;
            cases.push((diag, t / 3f64.sqrt(), corner(t)));
        }
        // Through the edge x = z = 0 and across the cube: half of it, then all.
        let edge = Vector3::new(1.0, 0.0, 1.0).normalize();
        cases.push((edge, 2.0 / 2f64.sqrt(), 4.0));
        cases.push((edge, 4.0 / 2f64.sqrt(), 8.0));
        for (normal, offset, volume) in cases {
            let plane = Waterplane { normal, offset };
            let (vol, c) = index.volume_and_centroid(tris, &plane);
            let full = index.submerged(tris, &plane, true);
            assert!(
                (vol - volume).abs() < 1e-12,
                "{normal:?} {offset}: {vol} vs {volume}"
            );
            assert!((full.volume - volume).abs() < 1e-12, "{normal:?} {offset}");
            if volume > 0.0 {
                assert!(
                    (c - full.centroid).norm() < 1e-12,
                    "{normal:?} {offset}: {c:?}"
                );
            }
        }
    }

    #[test]
    fn a_memo_is_not_taken_for_another_index() {
        // Two cubes of the same topology (so the same clusters and, wholly immersed, the same
        // wet set) through one memo: each gets its own volume (1 and 8 m³, exact to 1e-12).
        let (va, ta) = cube(1.0);
        let (vb, tb) = cube(2.0);
        let a = ClipIndex::new(Tris {
            vertices: &va,
            triangles: &ta,
        });
        let b = ClipIndex::new(Tris {
            vertices: &vb,
            triangles: &tb,
        });
        let deep = Waterplane::from_angles(0.0, 0.0, 100.0);
        let mut memo = WetMemo::default();
        for _ in 0..2 {
            let (v1, _) = a.volume_and_centroid_memo(
                Tris {
                    vertices: &va,
                    triangles: &ta,
                },
                &deep,
                &mut memo,
            );
            let (v8, c8) = b.volume_and_centroid_memo(
                Tris {
                    vertices: &vb,
                    triangles: &tb,
                },
                &deep,
                &mut memo,
            );
            assert!((v1 - 1.0).abs() < 1e-12, "{v1}");
            assert!((v8 - 8.0).abs() < 1e-12, "{v8}");
            assert!((c8 - Vector3::repeat(1.0)).norm() < 1e-12, "{c8}");
        }
        // Half immersed, through the same memo: 0.5 m³ with its centroid at z = 0.25 m.
        let half = Waterplane::from_angles(0.0, 0.0, 0.5);
        let (vh, ch) = a.volume_and_centroid_memo(
            Tris {
                vertices: &va,
                triangles: &ta,
            },
            &half,
            &mut memo,
        );
        assert!(
            (vh - 0.5).abs() < 1e-12 && (ch.z - 0.25).abs() < 1e-12,
            "{vh} {ch}"
        );
    }

    /// An ellipsoid of semi-axes 40, 8 and 5 m centred at (40, 0, 5), as `along` × `around`
    /// quads split into outward triangles (poles as fans).
    fn ellipsoid(along: usize, around: usize) -> (Vec<Vector3<f64>>, Vec<[u32; 3]>) {
        let mut v = vec![Vector3::new(0.0, 0.0, 5.0), Vector3::new(80.0, 0.0, 5.0)];
        for i in 1..along {
            let th = std::f64::consts::PI * i as f64 / along as f64;
            for j in 0..around {
                let ph = std::f64::consts::TAU * j as f64 / around as f64;
                v.push(Vector3::new(
                    40.0 - 40.0 * th.cos(),
                    8.0 * th.sin() * ph.cos(),
                    5.0 + 5.0 * th.sin() * ph.sin(),
                ));
            }
        }
        let ring = |i: usize, j: usize| (2 + (i - 1) * around + j % around) as u32;
        let mut t = Vec::new();
        for j in 0..around {
            t.push([0, ring(1, j + 1), ring(1, j)]);
            t.push([1, ring(along - 1, j), ring(along - 1, j + 1)]);
            for i in 1..along - 1 {
                let (a, b, c, d) = (
                    ring(i, j),
                    ring(i, j + 1),
                    ring(i + 1, j),
                    ring(i + 1, j + 1),
                );
                t.push([a, b, d]);
                t.push([a, d, c]);
            }
        }
        (v, t)
    }

    /// The clip in the portable lanes, without a memo or through `memo`.
    fn portable(
        index: &ClipIndex,
        plane: &Waterplane,
        area: bool,
        lid: bool,
        memo: Option<&mut WetMemo>,
    ) -> Submerged {
        // SAFETY: the portable lanes run on any CPU.
        unsafe {
            match (area, lid) {
                (false, false) => index.clip_clusters_with::<f64x4, false, false>(plane, memo),
                (true, false) => index.clip_clusters_with::<f64x4, true, false>(plane, memo),
                (false, true) => index.clip_clusters_with::<f64x4, false, true>(plane, memo),
                (true, true) => index.clip_clusters_with::<f64x4, true, true>(plane, memo),
            }
        }
    }

    /// The clip in AVX registers, where the CPU has AVX.
    #[cfg(target_arch = "x86_64")]
    fn avx(
        index: &ClipIndex,
        plane: &Waterplane,
        area: bool,
        lid: bool,
        memo: Option<&mut WetMemo>,
    ) -> Option<Submerged> {
        if !std::arch::is_x86_feature_detected!("avx") {
            return None;
        }
        // SAFETY: AVX detected just above.
        Some(unsafe {
            match (area, lid) {
                (false, false) => index.clip_clusters_avx::<false, false>(plane, memo),
                (true, false) => index.clip_clusters_avx::<true, false>(plane, memo),
                (false, true) => index.clip_clusters_avx::<false, true>(plane, memo),
                (true, true) => index.clip_clusters_avx::<true, true>(plane, memo),
            }
        })
    }

    /// Every output of a clip, as bits.
    fn bits(s: &Submerged) -> ([u64; 5], [u64; 3], [u64; 3]) {
        let c = |v: Vector3<f64>| [v.x, v.y, v.z].map(f64::to_bits);
        (
            [s.volume, s.wetted_area, s.awp, s.i_t, s.i_l].map(f64::to_bits),
            c(s.centroid),
            c(s.flotation),
        )
    }

    /// Pseudo-random numbers in [0, 1) (a linear congruential sequence from `seed`).
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn four_boxes_at_a_time_are_sided_as_one_at_a_time() {
        // Every box of both levels of an ellipsoid's index, against planes through box
        // corners and faces, clear of the hull, and with infinite and NaN offsets: the
        // four-lane masks (portable and AVX) say what one box's scalar test says (wholly above
        // if n·c − d − r > 0, else wholly under unless n·c − d + r > 0). A box taken as cut
        // that is wet or dry would change a clip only at round-off, so this is checked here.
        let (v, t) = ellipsoid(24, 12);
        let index = ClipIndex::new(Tris {
            vertices: &v,
            triangles: &t,
        });
        let mut rnd = uniform(11);
        let mut planes = Vec::new();
        for k in 0..200 {
            let p = Waterplane::from_angles((rnd() - 0.5) * 3.0, (rnd() - 0.5) * 0.5, 0.0);
            planes.push((p.normal, rnd() * 14.0 - 2.0));
            // Through a corner of some box, or on one of its faces.
            let level = if k % 2 == 0 {
                &index.subs
            } else {
                &index.clusters
            };
            let q = &level.quads[k % level.quads.len()];
            let lane = |j: usize| q[j].to_array()[k % 4];
            let (c, h) = (
                Vector3::new(lane(0), lane(1), lane(2)),
                Vector3::new(lane(3), lane(4), lane(5)),
            );
            let corner = c + h.component_mul(&Vector3::new(1.0, -1.0, 1.0));
            planes.push((p.normal, p.normal.dot(&corner)));
            planes.push((Vector3::z(), c.z + h.z));
            planes.push((Vector3::x(), c.x - h.x));
        }
        for d in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            planes.push((Vector3::z(), d));
        }
        for (n, d) in planes {
            let na = n.abs();
            for level in [&index.clusters, &index.subs] {
                for (q, quad) in level.quads.iter().enumerate() {
                    let mut dry = 0;
                    let mut wet = 0;
                    for i in (0..4).take_while(|i| 4 * q + i < level.spans.len()) {
                        let lane = |j: usize| quad[j].to_array()[i];
                        let centre = Vector3::new(lane(0), lane(1), lane(2));
                        let half = Vector3::new(lane(3), lane(4), lane(5));
                        let (mid, r) = (n.dot(&centre) - d, na.dot(&half));
                        if mid - r > 0.0 {
                            dry |= 1 << i;
                        } else if mid + r > 0.0 {
                            // Cut.
                        } else {
                            wet |= 1 << i;
                        }
                    }
                    let used = 0xf >> (4 * q + 4).saturating_sub(level.spans.len());
                    let splat = |v: Vector3<f64>| [v.x, v.y, v.z].map(f64x4::splat);
                    let (n4, na4) = (splat(n), splat(na));
                    let (pd, pw) = level.sides::<f64x4>(q, (&n4, &na4, f64x4::splat(d)));
                    assert_eq!((pd & used, pw & used), (dry, wet), "{n:?} {d} quad {q}");
                    #[cfg(target_arch = "x86_64")]
                    if std::arch::is_x86_feature_detected!("avx") {
                        use crate::lanes::{Avx, Quad};
                        let splat = |v: Vector3<f64>| [v.x, v.y, v.z].map(Avx::splat);
                        let (n4, na4) = (splat(n), splat(na));
                        let (ad, aw) = level.sides::<Avx>(q, (&n4, &na4, Avx::splat(d)));
                        assert_eq!((ad & used, aw & used), (dry, wet), "{n:?} {d} quad {q}");
                    }
                }
            }
        }
    }

    #[test]
    fn avx_and_portable_clips_give_the_same_bits() {
        // An ellipsoid of 1,600 triangles under 300 planes (pseudo-random heel, trim and
        // offset, some through a vertex, some clear of the hull): the clip in AVX registers and
        // in portable lanes give the same bits for every output, with and without area and
        // waterplane and through a memo; and equal the triangle-by-triangle clip to round-off
        // (1e-9 of the hull's scale, 80 m: sums of a few thousand terms, each rounded at
        // 1e-16 of its size).
        let (v, t) = ellipsoid(40, 20);
        let tris = Tris {
            vertices: &v,
            triangles: &t,
        };
        let index = ClipIndex::new(tris);
        let mut rnd = uniform(7);
        let tol = |scale: f64| 1e-9 * scale;
        let mut memo_p = WetMemo::default();
        #[cfg(target_arch = "x86_64")]
        let mut memo_a = WetMemo::default();
        for k in 0..300 {
            let heel = (rnd() - 0.5) * 3.0;
            let trim = (rnd() - 0.5) * 0.5;
            let mut plane = Waterplane::from_angles(heel, trim, rnd() * 14.0 - 2.0);
            if k % 10 == 0 {
                // Through a vertex: a corner's height exactly zero (or as near as rounds).
                plane.offset = plane.normal.dot(&v[k % v.len()]);
            }
            let mut whole = super::Sums::new(&plane);
            whole.triangles(tris, 0..t.len(), true, true);
            let whole = whole.finish();
            for (area, lid) in [(false, false), (true, false), (false, true), (true, true)] {
                let p = portable(&index, &plane, area, lid, None);
                let what = format!("plane {k}, area {area}, waterplane {lid}");
                assert!(
                    (p.volume - whole.volume).abs() < tol(80f64.powi(3)),
                    "{what}: {} against {}",
                    p.volume,
                    whole.volume
                );
                if p.volume > 1.0 {
                    assert!((p.centroid - whole.centroid).norm() < tol(80.0), "{what}");
                }
                if area {
                    assert!((p.wetted_area - whole.wetted_area).abs() < tol(80f64.powi(2)));
                }
                if lid {
                    assert!((p.awp - whole.awp).abs() < tol(80f64.powi(2)), "{what}");
                    assert!((p.i_l - whole.i_l).abs() < tol(80f64.powi(4)), "{what}");
                    assert!((p.i_t - whole.i_t).abs() < tol(80f64.powi(4)), "{what}");
                    if p.awp > 1.0 {
                        assert!((p.flotation - whole.flotation).norm() < tol(80.0), "{what}");
                    }
                }
                #[cfg(target_arch = "x86_64")]
                if let Some(a) = avx(&index, &plane, area, lid, None) {
                    assert_eq!(bits(&a), bits(&p), "{what}");
                }
            }
            // Through a memo kept from plane to plane, one per path: the bits of a fresh memo
            // (not those without a memo, which add the wet sums in another order).
            let fresh = portable(&index, &plane, false, false, Some(&mut WetMemo::default()));
            let kept = portable(&index, &plane, false, false, Some(&mut memo_p));
            assert_eq!(bits(&kept), bits(&fresh), "plane {k}, memo");
            #[cfg(target_arch = "x86_64")]
            if let Some(a) = avx(&index, &plane, false, false, Some(&mut memo_a)) {
                assert_eq!(bits(&a), bits(&kept), "plane {k}, memo");
            }
        }
    }

    #[test]
    fn counting_and_comparison_orders_agree() {
        // Pseudo-random keys with many ties (a linear congruential sequence, fixed).
        let mut x = 12345u64;
        let keys: Vec<u64> = (0..5000)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 33) % 700
            })
            .collect();
        let counted = order_by_key(&keys, 700, u64::MAX);
        let compared = order_by_key(&keys, 700, 0);
        assert_eq!(counted, compared);
        assert!(counted.windows(2).all(|w| {
            let (a, b) = (w[0] as usize, w[1] as usize);
            keys[a] < keys[b] || (keys[a] == keys[b] && a < b)
        }));
    }
}
