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

    /// [`Sums::triangles`] over the triangles `tris` in straight-line code: the corners taken
    /// from the waterplane origin o (so a height is n·(p − o)), the cases told by a mask of
    /// the wet corners, with the wetted area if `AREA` and the waterplane if `LID`. The same
    /// sub-triangles and cut edges, in the same orientation, as [`clip_triangle`].
    #[inline]
    fn leaf<const AREA: bool, const LID: bool>(&mut self, mesh: Tris, tris: &[u32]) {
        let (n, o) = (self.n, self.o);
        for &t in tris {
            let [i, j, k] = mesh.triangles[t as usize];
            let a = mesh.vertices[i as usize] - o;
            let b = mesh.vertices[j as usize] - o;
            let c = mesh.vertices[k as usize] - o;
            let (ha, hb, hc) = (n.dot(&a), n.dot(&b), n.dot(&c));
            let mask = (ha <= 0.0) as u8 | ((hb <= 0.0) as u8) << 1 | ((hc <= 0.0) as u8) << 2;
            match mask {
                0 => {}
                7 => self.wet_triangle::<AREA>(a, b, c),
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

/// The most triangles in a leaf of a [`ClipIndex`]'s tree.
const LEAF: usize = 4;

/// A mesh prepared for many clips (the equilibrium and GZ iterations, a body's buoyancy at
/// every step): a bounding-box tree over its triangles whose every node also holds the
/// integrals that make a wholly submerged node's contribution a closed form in the waterplane
/// origin o. For a wet triangle (a, b, c), 6 dV = (a−o)·((b−o)×(c−o)) = T − o·N with
/// T = a·(b×c) and N = a×b + b×c + c×a, and its moment is 6 dV (P − 3o) with P = a + b + c;
/// summed over a node these need Σ T, Σ T P, Σ N, Σ P Nᵀ and the area, and being linear in
/// them, the nodes' sums are added first and o applied once. Nodes wholly above the plane are
/// skipped, and only the leaves the plane cuts are clipped triangle by triangle: the same
/// integrals as [`submerged`] to round-off (tested), at a fraction of the cost.
#[derive(Debug, Clone)]
pub struct Clipper<'a> {
    mesh: Tris<'a>,
    index: ClipIndex,
}

/// The tree of a [`Clipper`], owned (for a body that keeps it with its mesh).
#[derive(Debug, Clone)]
pub struct ClipIndex {
    /// The triangles in leaf order; a leaf's `first..first + count` indexes this.
    order: Vec<u32>,
    /// The nodes in depth-first order (a node's first child follows it).
    nodes: Vec<Node>,
    /// The nodes' closed-form sums (same indices as `nodes`).
    sums: Vec<NodeSums>,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    closed_volume: f64,
}

/// A node's bounding box and place in the tree.
#[derive(Debug, Clone, Copy)]
struct Node {
    /// Centre and half-extents of the box, m.
    centre: Vector3<f64>,
    half: Vector3<f64>,
    /// The node after this one's subtree.
    skip: u32,
    /// A leaf's triangles in `order` (count 0: not a leaf).
    first: u32,
    count: u32,
}

/// The closed-form sums of a node's triangles (see [`Clipper`]).
#[derive(Debug, Clone, Copy)]
struct NodeSums {
    t: f64,
    tp: Vector3<f64>,
    n: Vector3<f64>,
    pn: nalgebra::Matrix3<f64>,
    area: f64,
}

impl NodeSums {
    const ZERO: NodeSums = NodeSums {
        t: 0.0,
        tp: Vector3::new(0.0, 0.0, 0.0),
        n: Vector3::new(0.0, 0.0, 0.0),
        pn: nalgebra::Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        area: 0.0,
    };

    /// The sums of the triangle (a, b, c).
    fn of([a, b, c]: [Vector3<f64>; 3]) -> NodeSums {
        let t = a.dot(&b.cross(&c));
        let n = a.cross(&b) + b.cross(&c) + c.cross(&a);
        let p = a + b + c;
        NodeSums {
            t,
            tp: t * p,
            n,
            pn: p * n.transpose(),
            area: 0.5 * (b - a).cross(&(c - a)).norm(),
        }
    }

    #[inline]
    fn add(&mut self, o: &NodeSums) {
        self.t += o.t;
        self.tp += o.tp;
        self.n += o.n;
        self.pn += o.pn;
        self.area += o.area;
    }
}

/// Builds the subtree of the triangles `order[range]` (reordered in place) in depth-first
/// order: splits at the median centroid along the axis where the centroids spread most,
/// down to leaves of at most [`LEAF`] triangles. Returns the subtree's sums.
fn build_node(
    mesh: Tris,
    centroids: &[Vector3<f64>],
    order: &mut [u32],
    first: usize,
    nodes: &mut Vec<Node>,
    sums: &mut Vec<NodeSums>,
) -> NodeSums {
    let at = nodes.len();
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    let (mut clo, mut chi) = (lo, hi);
    for &t in order.iter() {
        for p in mesh.corners(t as usize) {
            lo = lo.inf(&p);
            hi = hi.sup(&p);
        }
        let m = centroids[t as usize];
        clo = clo.inf(&m);
        chi = chi.sup(&m);
    }
    let leaf = order.len() <= LEAF;
    nodes.push(Node {
        centre: (lo + hi) / 2.0,
        half: (hi - lo) / 2.0,
        skip: 0,
        first: first as u32,
        count: if leaf { order.len() as u32 } else { 0 },
    });
    sums.push(NodeSums::ZERO);
    let mut total = NodeSums::ZERO;
    if leaf {
        for &t in order.iter() {
            total.add(&NodeSums::of(mesh.corners(t as usize)));
        }
    } else {
        let axis = (chi - clo).imax();
        let mid = order.len() / 2;
        order.select_nth_unstable_by(mid, |&a, &b| {
            centroids[a as usize][axis]
                .total_cmp(&centroids[b as usize][axis])
                .then(a.cmp(&b))
        });
        let (left, right) = order.split_at_mut(mid);
        total = build_node(mesh, centroids, left, first, nodes, sums);
        total.add(&build_node(
            mesh,
            centroids,
            right,
            first + mid,
            nodes,
            sums,
        ));
    }
    nodes[at].skip = nodes.len() as u32;
    sums[at] = total;
    total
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
    /// Prepares `mesh`: a tree of bounding boxes over its triangles (median splits of their
    /// centroids, leaves of at most four triangles) with each node's closed-form sums.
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
        let centroids: Vec<Vector3<f64>> = (0..nt)
            .map(|t| {
                let [a, b, c] = mesh.corners(t);
                (a + b + c) / 3.0
            })
            .collect();
        let mut order: Vec<u32> = (0..nt as u32).collect();
        let mut nodes = Vec::with_capacity(2 * nt.div_ceil(LEAF));
        let mut sums = Vec::with_capacity(2 * nt.div_ceil(LEAF));
        let closed_volume = if nt == 0 {
            0.0
        } else {
            build_node(mesh, &centroids, &mut order, 0, &mut nodes, &mut sums).t / 6.0
        };
        ClipIndex {
            order,
            nodes,
            sums,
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
        self.order.len()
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

    fn clip(&self, mesh: Tris, plane: &Waterplane, area: bool, lid: bool) -> Submerged {
        if mesh.triangles.len() != self.order.len() {
            // Not the mesh it was built for: clip it whole.
            let mut sums = Sums::new(plane);
            sums.triangles(mesh, 0..mesh.triangles.len(), area, lid);
            return sums.finish();
        }
        match (area, lid) {
            (false, false) => self.clip_tree::<false, false>(mesh, plane),
            (true, false) => self.clip_tree::<true, false>(mesh, plane),
            (false, true) => self.clip_tree::<false, true>(mesh, plane),
            (true, true) => self.clip_tree::<true, true>(mesh, plane),
        }
    }

    /// [`Self::clip`] down the tree, with the wetted area if `AREA` and the waterplane if `LID`.
    fn clip_tree<const AREA: bool, const LID: bool>(
        &self,
        mesh: Tris,
        plane: &Waterplane,
    ) -> Submerged {
        let mut sums = Sums::new(plane);
        let (n, d) = (plane.normal, plane.offset);
        let na = n.abs();
        let mut wet = NodeSums::ZERO;
        let mut i = 0;
        while let Some(node) = self.nodes.get(i) {
            let mid = n.dot(&node.centre) - d;
            let r = na.dot(&node.half);
            if mid - r > 0.0 {
                // Wholly above the water.
                i = node.skip as usize;
            } else if mid + r <= 0.0 {
                // Wholly under water: its sums, for the closed form.
                wet.add(&self.sums[i]);
                i = node.skip as usize;
            } else if node.count > 0 {
                let (a, b) = (node.first as usize, (node.first + node.count) as usize);
                sums.leaf::<AREA, LID>(mesh, &self.order[a..b]);
                i = node.skip as usize;
            } else {
                i += 1;
            }
        }
        // The closed form in o of everything wholly under water.
        let o = sums.o;
        sums.vol6 += wet.t - o.dot(&wet.n);
        sums.mom += wet.tp - 3.0 * o * wet.t - wet.pn * o + 3.0 * o * o.dot(&wet.n);
        if AREA {
            sums.wet += wet.area;
        }
        sums.finish()
    }
}
