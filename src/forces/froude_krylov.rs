//! The weakly nonlinear Froude–Krylov wrench of [`fn@super::froude_krylov`], evaluated fast: the same
//! quadrature (three edge-midpoint points per wet part of a triangle, pressure
//! p = −ρ g z + p_d clamped at zero, the cut at the straight line between vertex heights), with
//! the incident field evaluated once per vertex and once per edge rather than at every
//! quadrature point of every triangle.
//!
//! The trick (deep water): the phase ϑ = ω t − k (x cos θ + y sin θ) − φ is linear in position,
//! so at the midpoint m of an edge (i, j) it is (ϑ_i + ϑ_j)/2, and e^{k z_m} = e^{k z_i/2}
//! e^{k z_j/2}. With, per vertex and component, the half-phasor
//! a_i = √(ρ g ζ_a) e^{k z_i/2} e^{i ϑ_i/2}, the dynamic pressure at a midpoint under still
//! water (z_m ≤ 0) is p_d(m) = Σ_components Re(a_i a_j); above it the field is held at its
//! z = 0 value, so the decays e^{k z_i/2} e^{k z_j/2} are divided out. That is one sine–cosine
//! and one exponential per vertex and component, then a dot product per edge, identical to the
//! pointwise evaluation up to round-off (tested). Between calls a vertex's half-phasor is
//! advanced by a rotation e^{iδ} and a factor from short series (no transcendental function)
//! while its phase and decay steps are small, and evaluated afresh every 500 calls.
//! A triangle the surface cuts is split at the points where the cut crosses its edges; those
//! points get their half-phasors once per cut edge, so every quadrature point of the wet part
//! is again the midpoint of two points with known half-phasors. Water of finite depth is
//! evaluated pointwise. Vertices above the highest possible crest (Σ ζ_a times the ramp) are
//! dry without evaluation. The components go four at a time through `wide`'s vectorised sine,
//! cosine and exponential.

use nalgebra::Vector3;
use wide::f64x4;

use super::{BodyMesh, BodyState, Wrench};
use crate::waves::Sea;

/// The mesh's edges and the scratch space of the evaluation, built once per mesh.
#[derive(Debug, Clone, Default)]
pub struct FroudeKrylov {
    /// Per triangle, its edges (v0 v1, v1 v2, v2 v0) as indices into `edges`.
    tri_edges: Vec<[u32; 3]>,
    /// Per edge, its two vertices.
    edges: Vec<[u32; 2]>,
    /// Scratch, per node (the vertices, then this step's cut points): world position (m), and
    /// its height above the incident surface (m; +∞ for a vertex above every crest).
    pos: Vec<Vector3<f64>>,
    h: Vec<f64>,
    /// Scratch, per node and block of four components: the half-phasor √(ρ g ζ_a r) e^{k z/2}
    /// e^{iϑ/2} (real and imaginary parts) and the half-decay e^{k z/2}.
    re: Vec<f64x4>,
    im: Vec<f64x4>,
    decay: Vec<f64x4>,
    /// Per vertex, kept between calls: the unit half-phasor e^{iϑ/2} and half-decay
    /// e^{k z/2} per block of components, the position they are for (x, y, z/2), and
    /// whether they are current.
    vu_re: Vec<f64x4>,
    vu_im: Vec<f64x4>,
    vdec: Vec<f64x4>,
    vprev: Vec<[f64; 3]>,
    vvalid: Vec<bool>,
    /// The time of the previous call (s), and the calls since every vertex was evaluated
    /// exactly.
    t_prev: f64,
    since_sync: u32,
    /// Per edge: the stamp of the step its cut point (node `edge_cut`) was made in.
    edge_stamp: Vec<u32>,
    edge_cut: Vec<u32>,
    /// Per edge: the dynamic pressure at its midpoint (Pa) and the stamp of the step it is for
    /// (an edge of a wholly wet triangle, shared by its two triangles).
    edge_pd: Vec<f64>,
    pd_stamp: Vec<u32>,
    stamp: u32,
    /// Per block of four components: √(ρ g ζ_a r), the half-phase ϑ/2 at the CG (rad, mod 2π),
    /// k cos θ, k sin θ and k (rad/m), ω (rad/s); padded with zero amplitudes.
    amp: Vec<f64x4>,
    phase: Vec<f64x4>,
    kx: Vec<f64x4>,
    ky: Vec<f64x4>,
    k: Vec<f64x4>,
    omega: Vec<f64x4>,
    /// The sea the kept half-phasors are for: per component (ω, k, heading, phase).
    sea_key: Vec<[f64; 4]>,
}

/// The largest half-phase step (rad) and half-decay exponent step advanced by a rotation
/// rather than evaluated: the series below are then exact to 3e-15 (sine, degree 7: δ⁹/9!) and
/// 2e-16 (exponential, degree 6 at 0.02: x⁷/7!).
const MAX_PHASE_STEP: f64 = 0.1;
const MAX_DECAY_STEP: f64 = 0.02;
/// Calls after which every vertex is evaluated exactly again (bounds the round-off of the
/// rotations to ~1e-13).
const SYNC_CALLS: u32 = 500;

impl FroudeKrylov {
    /// Whether this evaluator was built for `mesh` (the same triangle count; the mesh of a
    /// vessel does not change while it lives).
    pub fn fits(&self, mesh: &BodyMesh) -> bool {
        self.tri_edges.len() == mesh.triangles.len()
    }

    /// The evaluator of a mesh (its edges).
    pub fn new(mesh: &BodyMesh) -> Self {
        let mut index = rustc_hash::FxHashMap::default();
        let mut edges = Vec::new();
        let tri_edges = mesh
            .triangles
            .iter()
            .map(|t| {
                let mut e = [0u32; 3];
                for k in 0..3 {
                    let (a, b) = (t[k], t[(k + 1) % 3]);
                    let key = (a.min(b), a.max(b));
                    e[k] = *index.entry(key).or_insert_with(|| {
                        edges.push([key.0, key.1]);
                        (edges.len() - 1) as u32
                    });
                }
                e
            })
            .collect();
        FroudeKrylov {
            tri_edges,
            edges,
            ..Default::default()
        }
    }

    /// The wrench about the CG, world frame, of the hydrostatic and incident pressure on
    /// `mesh` (the mesh this evaluator was built for; another one rebuilds it) at state `s` and time `t` (s).
    pub fn wrench(
        &mut self,
        mesh: &BodyMesh,
        s: &BodyState,
        sea: &Sea,
        t: f64,
        rho: f64,
        g: f64,
    ) -> Wrench {
        if !self.fits(mesh) {
            *self = FroudeKrylov::new(mesh); // another mesh: its own edges
        }
        let nv = mesh.vertices.len();
        let ramp = sea.ramp(t);
        let deep = sea
            .components
            .iter()
            .all(|w| w.depth.is_none_or(|h| w.k * h >= 20.0));
        let crest = self.set_components(sea, s, t, rho, g, ramp);
        let nb = self.amp.len();
        let r = s.rotation.to_rotation_matrix();
        self.pos.clear();
        self.pos
            .extend(mesh.vertices.iter().map(|v| r * v + s.position));
        self.h.clear();
        self.h.resize(nv, f64::INFINITY);
        for a in [&mut self.re, &mut self.im, &mut self.decay] {
            a.clear();
            a.resize(nv * nb, f64x4::ZERO);
        }
        let inv_rho_g = 1.0 / (rho * g);
        // The vertices' half-phasors: advanced by a rotation from the previous call when the
        // phase and decay have moved little, else evaluated.
        // Another sea (a component's frequency, wave number, heading or phase changed, not
        // only the amplitudes or the ramp) makes the kept half-phasors meaningless.
        let same_sea = self.sea_key.len() == sea.components.len()
            && self
                .sea_key
                .iter()
                .zip(&sea.components)
                .all(|(k, w)| *k == [w.omega, w.k, w.heading, w.phase]);
        if !same_sea {
            self.sea_key = sea
                .components
                .iter()
                .map(|w| [w.omega, w.k, w.heading, w.phase])
                .collect();
        }
        let fresh = !same_sea
            || self.vvalid.len() != nv
            || self.vu_re.len() != nv * nb
            || self.since_sync >= SYNC_CALLS;
        if fresh {
            self.vvalid.clear();
            self.vvalid.resize(nv, false);
            for a in [&mut self.vu_re, &mut self.vu_im, &mut self.vdec] {
                a.clear();
                a.resize(nv * nb, f64x4::ZERO);
            }
            self.vprev.resize(nv, [0.0; 3]);
            self.since_sync = 0;
        }
        self.since_sync += 1;
        let dt = t - self.t_prev;
        self.t_prev = t;
        for i in 0..nv {
            let p = self.pos[i];
            if p.z > crest {
                self.vvalid[i] = false;
                continue; // above every possible crest: dry
            }
            let now = [p.x, p.y, 0.5 * p.z];
            if !(self.vvalid[i] && self.advance(i, &now, dt)) {
                self.vertex_exact(i, &p, s);
            }
            self.vprev[i] = now;
            self.vvalid[i] = true;
            let eta = self.node_from_unit(i, i);
            self.h[i] = p.z - eta * inv_rho_g;
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.edge_stamp.clear();
            self.pd_stamp.clear();
            self.stamp = 1;
        }
        self.edge_stamp.resize(self.edges.len(), 0);
        self.edge_cut.resize(self.edges.len(), 0);
        self.pd_stamp.resize(self.edges.len(), 0);
        self.edge_pd.resize(self.edges.len(), 0.0);

        let field = Field {
            deep,
            sea,
            t,
            rho,
            g,
        };
        let f = &field;
        let mut acc = Acc {
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            cg: s.position,
            rho_g: rho * g,
        };
        for (ti, tri) in mesh.triangles.iter().enumerate() {
            let v = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
            let mut h = [self.h[v[0]], self.h[v[1]], self.h[v[2]]];
            if h.iter().all(|&x| x > 0.0) {
                continue;
            }
            if h.iter().all(|&x| x <= 0.0) {
                // Wholly wet: the points are the edges' midpoints, each shared with the
                // neighbouring triangle.
                let te = self.tri_edges[ti];
                let mut pd = [0.0; 3];
                for k in 0..3 {
                    let e = te[k] as usize;
                    if self.pd_stamp[e] != self.stamp {
                        self.edge_pd[e] = self.midpoint_pressure(v[k], v[(k + 1) % 3], f);
                        self.pd_stamp[e] = self.stamp;
                    }
                    pd[k] = self.edge_pd[e];
                }
                self.add_part([v[0], v[1], v[2]], pd, &mut acc);
                continue;
            }
            // A vertex above every crest in a triangle the surface cuts: its true height sets
            // where the cut crosses its edges.
            for k in 0..3 {
                if h[k] == f64::INFINITY {
                    let p = self.pos[v[k]];
                    h[k] = p.z - sea.elevation(p.x, p.y, t);
                    self.h[v[k]] = h[k];
                }
            }
            let te = self.tri_edges[ti];
            let wet = h.iter().filter(|&&x| x <= 0.0).count();
            if wet == 1 {
                let k = (0..3).find(|&k| h[k] <= 0.0).expect("one wet vertex");
                let pab = self.cut(te[k] as usize, v[k], v[(k + 1) % 3], s);
                let pac = self.cut(te[(k + 2) % 3] as usize, v[k], v[(k + 2) % 3], s);
                self.part(v[k], pab, pac, &field, &mut acc);
            } else {
                let k = (0..3).find(|&k| h[k] > 0.0).expect("one dry vertex");
                let (o, a, b) = (v[k], v[(k + 1) % 3], v[(k + 2) % 3]);
                let pbo = self.cut(te[(k + 2) % 3] as usize, b, o, s);
                let poa = self.cut(te[k] as usize, a, o, s);
                self.part(a, b, pbo, &field, &mut acc);
                self.part(a, pbo, poa, &field, &mut acc);
            }
        }
        Wrench {
            force: acc.force,
            torque: acc.torque,
        }
    }

    /// The per-component constants of this step; returns the highest possible crest, m.
    fn set_components(
        &mut self,
        sea: &Sea,
        s: &BodyState,
        t: f64,
        rho: f64,
        g: f64,
        ramp: f64,
    ) -> f64 {
        for a in [
            &mut self.amp,
            &mut self.phase,
            &mut self.kx,
            &mut self.ky,
            &mut self.k,
            &mut self.omega,
        ] {
            a.clear();
        }
        let mut crest = 0.0;
        for chunk in sea.components.chunks(4) {
            let mut lane = [[0.0; 4]; 6];
            for (j, w) in chunk.iter().enumerate() {
                let (c, sn) = w.direction();
                lane[0][j] = (rho * g * w.amplitude * ramp).sqrt();
                // The half-angle ϑ/2 at the CG, reduced mod 2π: e^{iϑ/2} is then one function
                // of position and time (a reduction of ϑ mod 2π would flip its sign), so the
                // half-phasors evaluated now and those advanced from earlier calls agree.
                lane[1][j] = (0.5 * w.theta(s.position.x, s.position.y, t))
                    .rem_euclid(std::f64::consts::TAU);
                lane[2][j] = w.k * c;
                lane[3][j] = w.k * sn;
                lane[4][j] = w.k;
                lane[5][j] = w.omega;
                crest += w.amplitude * ramp;
            }
            self.amp.push(f64x4::new(lane[0]));
            self.phase.push(f64x4::new(lane[1]));
            self.kx.push(f64x4::new(lane[2]));
            self.ky.push(f64x4::new(lane[3]));
            self.k.push(f64x4::new(lane[4]));
            self.omega.push(f64x4::new(lane[5]));
        }
        crest
    }

    /// The unit half-phasor (cos, sin of ϑ/2) and the half-decay e^{k z/2} of block `b` of
    /// components at the point `p`, evaluated.
    fn exact_block(&self, b: usize, p: &Vector3<f64>, s: &BodyState) -> (f64x4, f64x4, f64x4) {
        let (dx, dy) = (
            f64x4::splat(p.x - s.position.x),
            f64x4::splat(p.y - s.position.y),
        );
        let half = self.phase[b] - (self.kx[b] * dx + self.ky[b] * dy) * f64x4::splat(0.5);
        let (sn, cs) = half.sin_cos();
        (cs, sn, (self.k[b] * f64x4::splat(0.5 * p.z)).exp())
    }

    /// Evaluates vertex `i`'s unit half-phasors and half-decays at the point `p`.
    fn vertex_exact(&mut self, i: usize, p: &Vector3<f64>, s: &BodyState) {
        let nb = self.amp.len();
        for b in 0..nb {
            let (cs, sn, d) = self.exact_block(b, p, s);
            self.vu_re[i * nb + b] = cs;
            self.vu_im[i * nb + b] = sn;
            self.vdec[i * nb + b] = d;
        }
    }

    /// Advances vertex `i`'s unit half-phasors and half-decays from the previous call's
    /// position to `now` = (x, y, z/2) over `dt` (s) by a rotation e^{iδ} and a factor e^{x}
    /// (short series), if every component's step is small; false (and nothing changed) if not.
    fn advance(&mut self, i: usize, now: &[f64; 3], dt: f64) -> bool {
        let nb = self.amp.len();
        let prev = self.vprev[i];
        let (dx, dy, dz) = (
            f64x4::splat(now[0] - prev[0]),
            f64x4::splat(now[1] - prev[1]),
            f64x4::splat(now[2] - prev[2]),
        );
        let dt = f64x4::splat(dt);
        let half = f64x4::splat(0.5);
        let mut worst_phase = f64x4::ZERO;
        let mut worst_decay = f64x4::ZERO;
        for b in 0..nb {
            let d = (self.omega[b] * dt - self.kx[b] * dx - self.ky[b] * dy) * half;
            worst_phase = worst_phase.max(d.abs());
            worst_decay = worst_decay.max((self.k[b] * dz).abs());
        }
        let (wp, wd) = (worst_phase.to_array(), worst_decay.to_array());
        if !(wp.iter().all(|&x| x <= MAX_PHASE_STEP) && wd.iter().all(|&x| x <= MAX_DECAY_STEP)) {
            return false;
        }
        let one = f64x4::splat(1.0);
        for b in 0..nb {
            let d = (self.omega[b] * dt - self.kx[b] * dx - self.ky[b] * dy) * half;
            let d2 = d * d;
            // cos δ and sin δ to degree 8 and 9, e^x to degree 6 (Horner).
            let c = one - d2 * half * (one - d2 / 12.0 * (one - d2 / 30.0 * (one - d2 / 56.0)));
            let sn =
                d * (one - d2 / 6.0 * (one - d2 / 20.0 * (one - d2 / 42.0 * (one - d2 / 72.0))));
            let x = self.k[b] * dz;
            let e = one
                + x * (one
                    + x / 2.0
                        * (one + x / 3.0 * (one + x / 4.0 * (one + x / 5.0 * (one + x / 6.0)))));
            let (ur, ui) = (self.vu_re[i * nb + b], self.vu_im[i * nb + b]);
            self.vu_re[i * nb + b] = ur * c - ui * sn;
            self.vu_im[i * nb + b] = ur * sn + ui * c;
            self.vdec[i * nb + b] *= e;
        }
        true
    }

    /// Fills node `n`'s half-phasors from vertex `i`'s unit half-phasors and half-decays;
    /// returns ρ g η there (η the incident elevation, Pa).
    fn node_from_unit(&mut self, n: usize, i: usize) -> f64 {
        let nb = self.amp.len();
        let mut eta = f64x4::ZERO;
        for b in 0..nb {
            let (cs, sn, d) = (
                self.vu_re[i * nb + b],
                self.vu_im[i * nb + b],
                self.vdec[i * nb + b],
            );
            let q = self.amp[b];
            // ρ g ζ_a r cos ϑ = q² (cos² − sin²)(ϑ/2).
            eta += q * q * (cs * cs - sn * sn);
            self.re[n * nb + b] = q * d * cs;
            self.im[n * nb + b] = q * d * sn;
            self.decay[n * nb + b] = d;
        }
        eta.reduce_add()
    }

    /// Fills node `n`'s half-phasors and half-decays for the point `p`.
    fn node_field(&mut self, n: usize, p: &Vector3<f64>, s: &BodyState) {
        let nb = self.amp.len();
        for b in 0..nb {
            let (cs, sn, d) = self.exact_block(b, p, s);
            let q = self.amp[b];
            self.re[n * nb + b] = q * d * cs;
            self.im[n * nb + b] = q * d * sn;
            self.decay[n * nb + b] = d;
        }
    }

    /// The node where the surface cuts edge `e` between the wet vertex `a` and the dry vertex
    /// `b` (made once per step and edge).
    fn cut(&mut self, e: usize, a: usize, b: usize, s: &BodyState) -> usize {
        if self.edge_stamp[e] == self.stamp {
            return self.edge_cut[e] as usize;
        }
        let (ha, hb) = (self.h[a], self.h[b]);
        let p = self.pos[a] + (self.pos[b] - self.pos[a]) * (ha / (ha - hb));
        let n = self.pos.len();
        self.pos.push(p);
        self.h.push(0.0);
        let nb = self.amp.len();
        for arr in [&mut self.re, &mut self.im, &mut self.decay] {
            arr.resize((n + 1) * nb, f64x4::ZERO);
        }
        self.node_field(n, &p, s);
        self.edge_stamp[e] = self.stamp;
        self.edge_cut[e] = n as u32;
        n
    }

    /// The dynamic pressure at the midpoint of nodes `a` and `b`, Pa.
    fn midpoint_pressure(&self, a: usize, b: usize, f: &Field) -> f64 {
        let Field {
            deep,
            sea,
            t,
            rho,
            g,
        } = *f;
        let (pa, pb) = (self.pos[a], self.pos[b]);
        if !deep {
            return sea.dynamic_pressure(&((pa + pb) / 2.0), t, rho, g);
        }
        let nb = self.amp.len();
        let (ra, ia) = (
            &self.re[a * nb..(a + 1) * nb],
            &self.im[a * nb..(a + 1) * nb],
        );
        let (rb, ib) = (
            &self.re[b * nb..(b + 1) * nb],
            &self.im[b * nb..(b + 1) * nb],
        );
        let mut sum = f64x4::ZERO;
        if pa.z + pb.z <= 0.0 {
            // The midpoint is under still water: the decay there is e^{k z_a/2} e^{k z_b/2}.
            for j in 0..nb {
                sum += ra[j] * rb[j] - ia[j] * ib[j];
            }
        } else {
            // Above: the field is held at its z = 0 value, so the decays are divided out.
            let (da, db) = (
                &self.decay[a * nb..(a + 1) * nb],
                &self.decay[b * nb..(b + 1) * nb],
            );
            for j in 0..nb {
                sum += (ra[j] * rb[j] - ia[j] * ib[j]) / (da[j] * db[j]);
            }
        }
        sum.reduce_add()
    }

    /// Adds the pressure on the wet triangle of nodes (a, b, c), outward, by its three
    /// edge-midpoint points.
    fn part(&self, a: usize, b: usize, c: usize, f: &Field, acc: &mut Acc) {
        let pd = [
            self.midpoint_pressure(a, b, f),
            self.midpoint_pressure(b, c, f),
            self.midpoint_pressure(c, a, f),
        ];
        self.add_part([a, b, c], pd, acc);
    }

    /// Adds the pressure on the wet triangle of nodes `n`, outward, given the dynamic pressure
    /// at the midpoints of its edges (n0 n1, n1 n2, n2 n0), Pa.
    fn add_part(&self, n: [usize; 3], pd: [f64; 3], acc: &mut Acc) {
        let p = [self.pos[n[0]], self.pos[n[1]], self.pos[n[2]]];
        let third = (p[1] - p[0]).cross(&(p[2] - p[0])) / 6.0;
        // Σ_k p_k and Σ_k p_k (q_k − G): the force is −(Σ p) a/3 and the torque
        // −(Σ p (q − G)) × a/3 (one cross product per triangle).
        let (mut sp, mut spq) = (0.0, Vector3::zeros());
        for k in 0..3 {
            let q = (p[k] + p[(k + 1) % 3]) / 2.0;
            let pr = (-acc.rho_g * q.z + pd[k]).max(0.0);
            sp += pr;
            spq += pr * (q - acc.cg);
        }
        acc.force -= sp * third;
        acc.torque -= spq.cross(&third);
    }
}

/// The incident field of a call: the sea at time `t` (s), ρ (kg/m³), g (m/s²), and whether every
/// component is in deep water.
#[derive(Clone, Copy)]
struct Field<'a> {
    deep: bool,
    sea: &'a Sea,
    t: f64,
    rho: f64,
    g: f64,
}

/// The running sums of a wrench.
struct Acc {
    force: Vector3<f64>,
    torque: Vector3<f64>,
    cg: Vector3<f64>,
    rho_g: f64,
}
