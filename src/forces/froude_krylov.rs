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
//! pointwise evaluation up to round-off (tested).
//!
//! What keeps a step cheap:
//! * Between calls a vertex's half-phasor is advanced, not evaluated: by the rotation
//!   e^{iω Δt/2} of each component (evaluated once per call) times a short series for the
//!   rotation and decay of the vertex's own small displacement. Every 500 calls every vertex is
//!   evaluated afresh.
//! * A vertex that is provably dry is not evaluated at all. Its certificate is the elevation
//!   where it was last evaluated: the incident elevation can rise no faster than Σ ζ_a ω in
//!   time and Σ ζ_a k along the surface, so a vertex above that bound is above the surface.
//!   A vertex is only dropped when it stays provably dry for a while (one wave-rise of
//!   [`HORIZON_S`]), so that vertices at the waterline are not evaluated afresh every step.
//! * A triangle the surface cuts is split at the points where the cut crosses its edges; those
//!   points get their half-phasors once per cut edge, from the wet end's by a short series
//!   when the edge is short against the wave length, so every quadrature point of the wet part
//!   is again the midpoint of two points with known half-phasors.
//! * The geometry of wholly wet triangles (area vectors, edge midpoints) is prepared once in
//!   the body frame; their pressures are summed there and rotated to the world once.
//! * The components go four at a time through `wide`'s vectorised arithmetic.
//!
//! Water of finite depth is evaluated pointwise.

use nalgebra::Vector3;
use wide::f64x4;

use super::{BodyMesh, BodyState, Wrench};
use crate::waves::Sea;

/// The mesh's edges and the scratch space of the evaluation, built once per mesh.
#[derive(Debug, Clone, Default)]
pub struct FroudeKrylov {
    /// The number of vertices of the mesh this was built for.
    vertex_count: usize,
    /// Per triangle, its edges (v0 v1, v1 v2, v2 v0) as indices into `edges`.
    tri_edges: Vec<[u32; 3]>,
    /// Per triangle, a/6 in the body frame (a the outward area vector, m²).
    tri_sixth: Vec<Vector3<f64>>,
    /// Per edge, its two vertices.
    edges: Vec<[u32; 2]>,
    /// Per edge, its midpoint in the body frame (relative to the CG), m.
    edge_mid: Vec<Vector3<f64>>,
    /// Scratch, per node (the vertices, then this step's cut points): world position (m), and
    /// its height above the incident surface (m; +∞ for a vertex not evaluated: provably dry).
    pos: Vec<Vector3<f64>>,
    h: Vec<f64>,
    /// Scratch, per node, 3 × (blocks of four components): the half-phasors
    /// √(ρ g ζ_a r) e^{k z/2} e^{iϑ/2} (real parts, then imaginary parts), then the half-decays
    /// e^{k z/2}.
    node: Vec<f64x4>,
    /// Per vertex, kept between calls, 3 × (blocks): the unit half-phasors e^{iϑ/2} (real,
    /// imaginary) and the half-decays e^{k z/2}; and the call they were evaluated in.
    vstate: Vec<f64x4>,
    vcall: Vec<u32>,
    /// Per vertex, its dry certificate: where (world x, y, z; m) and when (s) it was last
    /// evaluated, and the unramped incident elevation there then (m); `None` before.
    vcert: Vec<Option<Cert>>,
    /// The number of this call (0: none yet), the time of the previous call (s), and the calls
    /// since every vertex was evaluated exactly.
    call: u32,
    t_prev: f64,
    since_sync: u32,
    /// Per edge: the stamp of the step its cut point (node `edge_cut`) was made in.
    edge_stamp: Vec<u32>,
    edge_cut: Vec<u32>,
    /// Scratch, per edge with both ends wet: the pressure at its midpoint (Pa, clamped at zero).
    edge_pr: Vec<f64>,
    stamp: u32,
    /// Per block of four components: √(ρ g ζ_a r) and ρ g ζ_a (unramped), the half-phase ϑ/2
    /// at the CG (rad, mod 2π), k cos θ / 2, k sin θ / 2 and k / 2 (rad/m), and this call's
    /// rotation e^{iω Δt/2}; padded with zero amplitudes.
    amp: Vec<f64x4>,
    amp2: Vec<f64x4>,
    phase: Vec<f64x4>,
    hkx: Vec<f64x4>,
    hky: Vec<f64x4>,
    hk: Vec<f64x4>,
    rot_re: Vec<f64x4>,
    rot_im: Vec<f64x4>,
    /// The sea the kept half-phasors and certificates are for: per component (ω, k, heading,
    /// phase, amplitude).
    sea_key: Vec<[f64; 5]>,
}

/// Where and when a vertex was last evaluated, and the unramped elevation there then.
#[derive(Debug, Clone, Copy)]
struct Cert {
    x: f64,
    y: f64,
    z: f64,
    t: f64,
    eta: f64,
}

/// The largest step of a vertex's own half-phase and half-decay exponent (its displacement
/// since the previous call, times k/2) advanced by a series rather than evaluated: the series
/// below are then exact to 1e-15 (cosine to degree 6 at 0.05: δ⁸/8!; sine to degree 7) and
/// 3e-16 (exponential to degree 6 at 0.02: x⁷/7!).
const MAX_PHASE_STEP: f64 = 0.05;
const MAX_DECAY_STEP: f64 = 0.02;
/// The largest half-phase and half-decay exponent between a cut point and the wet end of its
/// edge taken by a series (cosine to degree 10, sine to 11, exponential to 11: exact to 2e-16
/// at 0.25); longer edges are evaluated.
const MAX_CUT_STEP: f64 = 0.25;
/// Calls after which every vertex is evaluated exactly again (bounds the round-off of the
/// rotations to ~1e-13).
const SYNC_CALLS: u32 = 500;
/// A vertex evaluated in the previous call is dropped only if it stays provably dry for this
/// long (s) where it stands; below that it is kept (dropping and re-evaluating it would cost
/// more than advancing it).
pub const HORIZON_S: f64 = 0.3;

impl FroudeKrylov {
    /// Whether this evaluator was built for `mesh` (the same vertex and triangle counts; the
    /// mesh of a vessel does not change while it lives).
    pub fn fits(&self, mesh: &BodyMesh) -> bool {
        self.tri_edges.len() == mesh.triangles.len() && self.vertex_count == mesh.vertices.len()
    }

    /// The evaluator of a mesh (its edges and body-frame geometry).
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
        let v = &mesh.vertices;
        let tri_sixth = mesh
            .triangles
            .iter()
            .map(|t| {
                let p = [v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]];
                (p[1] - p[0]).cross(&(p[2] - p[0])) / 6.0
            })
            .collect();
        let edge_mid = edges
            .iter()
            .map(|e: &[u32; 2]| (v[e[0] as usize] + v[e[1] as usize]) / 2.0)
            .collect();
        FroudeKrylov {
            vertex_count: v.len(),
            tri_edges,
            tri_sixth,
            edges,
            edge_mid,
            ..Default::default()
        }
    }

    /// The wrench about the CG, world frame, of the hydrostatic and incident pressure on
    /// `mesh` (the mesh this evaluator was built for; another one rebuilds it) at state `s`
    /// and time `t` (s).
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
        // Another sea (a component's frequency, wave number, heading, phase or amplitude changed;
        // not the ramp) makes the kept half-phasors and dry certificates meaningless.
        let same_sea = self.sea_key.len() == sea.components.len()
            && self
                .sea_key
                .iter()
                .zip(&sea.components)
                .all(|(k, w)| *k == [w.omega, w.k, w.heading, w.phase, w.amplitude]);
        if !same_sea {
            self.sea_key = sea
                .components
                .iter()
                .map(|w| [w.omega, w.k, w.heading, w.phase, w.amplitude])
                .collect();
        }
        let dt = t - self.t_prev;
        self.t_prev = t;
        let bounds = self.set_components(sea, s, t, rho, g, ramp, dt);
        let nb = self.amp.len();
        let r = s.rotation.to_rotation_matrix();
        self.pos.clear();
        self.pos
            .extend(mesh.vertices.iter().map(|v| r * v + s.position));
        self.h.clear();
        self.h.resize(nv, f64::INFINITY);
        self.node.clear();
        self.node.resize(nv * 3 * nb, f64x4::ZERO);
        let fresh = !same_sea
            || self.vcall.len() != nv
            || self.vstate.len() != nv * 3 * nb
            || self.since_sync >= SYNC_CALLS;
        if fresh {
            self.vstate.clear();
            self.vstate.resize(nv * 3 * nb, f64x4::ZERO);
            self.vcall.clear();
            self.vcall.resize(nv, 0);
            self.vcert.clear();
            self.vcert.resize(nv, None);
            self.since_sync = 0;
        }
        self.since_sync += 1;
        self.call = self.call.wrapping_add(1).max(1);
        if self.call == 1 {
            self.vcall.iter_mut().for_each(|c| *c = 0);
        }
        let prev_call = self.call.wrapping_sub(1);
        let inv_rho_g = 1.0 / (rho * g);
        for i in 0..nv {
            let p = self.pos[i];
            let was = self.vcall[i] == prev_call && prev_call != 0;
            if p.z > bounds.crest {
                continue; // above every possible crest: dry
            }
            if let Some(c) = self.vcert[i] {
                // The highest the unramped surface can be here now.
                let lift = bounds.rate_t * (t - c.t).abs()
                    + bounds.rate_x * ((p.x - c.x).powi(2) + (p.y - c.y).powi(2)).sqrt();
                let keep = if was { bounds.rate_t * HORIZON_S } else { 0.0 };
                if p.z > ramp * (c.eta + lift + keep).min(bounds.crest_u) + 1e-9 {
                    continue; // provably dry
                }
            }
            self.h[i] = self.evaluate(i, was, s, t, ramp * inv_rho_g, inv_rho_g);
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.edge_stamp.clear();
            self.stamp = 1;
        }
        self.edge_stamp.resize(self.edges.len(), 0);
        self.edge_cut.resize(self.edges.len(), 0);

        let field = Field {
            deep,
            sea,
            t,
            rho,
            g,
        };
        let f = &field;
        let rho_g = rho * g;
        // Wholly wet triangles are summed in the body frame (about the CG), cut ones in the
        // world frame.
        let (mut fb, mut tb) = (Vector3::zeros(), Vector3::zeros());
        let mut acc = Acc {
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            cg: s.position,
            rho_g,
        };
        // The pressure at the midpoint of every edge with both ends wet, for the wholly wet
        // triangles (each edge shared by two).
        let mut edge_pr = std::mem::take(&mut self.edge_pr);
        edge_pr.resize(self.edges.len(), 0.0);
        for (e, pr) in self.edges.iter().zip(edge_pr.iter_mut()) {
            let (a, b) = (e[0] as usize, e[1] as usize);
            if self.h[a] <= 0.0 && self.h[b] <= 0.0 {
                let pd = self.midpoint_pressure(a, b, f);
                let zm = 0.5 * (self.pos[a].z + self.pos[b].z);
                *pr = (-rho_g * zm + pd).max(0.0);
            }
        }
        for (ti, tri) in mesh.triangles.iter().enumerate() {
            let v = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
            let mut h = [self.h[v[0]], self.h[v[1]], self.h[v[2]]];
            if h.iter().all(|&x| x > 0.0) {
                continue;
            }
            let te = self.tri_edges[ti];
            if h.iter().all(|&x| x <= 0.0) {
                // Wholly wet: the points are the edges' midpoints, each shared with the
                // neighbouring triangle.
                let mut sp = 0.0;
                let mut spq = Vector3::zeros();
                for e in te {
                    let pr = edge_pr[e as usize];
                    sp += pr;
                    spq += pr * self.edge_mid[e as usize];
                }
                let sixth = self.tri_sixth[ti];
                fb -= sp * sixth;
                tb -= spq.cross(&sixth);
                continue;
            }
            // A vertex not evaluated (provably dry) in a triangle the surface cuts: evaluated
            // now, its true height sets where the cut crosses its edges.
            for k in 0..3 {
                if h[k] == f64::INFINITY {
                    h[k] = self.evaluate(v[k], false, s, t, ramp * inv_rho_g, inv_rho_g);
                    self.h[v[k]] = h[k];
                }
            }
            let wet = h.iter().filter(|&&x| x <= 0.0).count();
            if wet == 0 {
                continue;
            }
            if wet == 3 {
                // Wet after all (only if a certificate was beaten by round-off).
                self.part(v[0], v[1], v[2], &field, &mut acc);
            } else if wet == 1 {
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
        self.edge_pr = edge_pr;
        Wrench {
            force: acc.force + r * fb,
            torque: acc.torque + r * tb,
        }
    }

    /// Evaluates vertex `i` (advanced if it was evaluated in the previous call, `was`, else
    /// afresh), fills its node and renews its certificate; returns its height above the
    /// incident surface, m. `r_rg` is ramp/(ρ g) and `inv_rho_g` 1/(ρ g), m/Pa.
    fn evaluate(
        &mut self,
        i: usize,
        was: bool,
        s: &BodyState,
        t: f64,
        r_rg: f64,
        inv_rho_g: f64,
    ) -> f64 {
        let p = self.pos[i];
        let moved = self.vcert[i]
            .filter(|_| was)
            .map(|c| (p.x - c.x, p.y - c.y, p.z - c.z));
        if !moved.is_some_and(|d| self.advance(i, d)) {
            self.vertex_exact(i, &p, s);
        }
        let eta = self.node_from_unit(i);
        self.vcall[i] = self.call;
        self.vcert[i] = Some(Cert {
            x: p.x,
            y: p.y,
            z: p.z,
            t,
            eta: eta * inv_rho_g,
        });
        p.z - eta * r_rg
    }

    /// The per-component constants of this call (`dt` s after the previous one); returns the
    /// bounds of the surface.
    #[allow(clippy::too_many_arguments)]
    fn set_components(
        &mut self,
        sea: &Sea,
        s: &BodyState,
        t: f64,
        rho: f64,
        g: f64,
        ramp: f64,
        dt: f64,
    ) -> Bounds {
        for a in [
            &mut self.amp,
            &mut self.amp2,
            &mut self.phase,
            &mut self.hkx,
            &mut self.hky,
            &mut self.hk,
            &mut self.rot_re,
            &mut self.rot_im,
        ] {
            a.clear();
        }
        let mut b = Bounds::default();
        for chunk in sea.components.chunks(4) {
            let mut lane = [[0.0; 4]; 7];
            for (j, w) in chunk.iter().enumerate() {
                let (c, sn) = w.direction();
                lane[0][j] = (rho * g * w.amplitude * ramp).sqrt();
                lane[1][j] = rho * g * w.amplitude;
                // The half-angle ϑ/2 at the CG, reduced mod 2π: e^{iϑ/2} is then one function
                // of position and time (a reduction of ϑ mod 2π would flip its sign), so the
                // half-phasors evaluated now and those advanced from earlier calls agree.
                lane[2][j] = (0.5 * w.theta(s.position.x, s.position.y, t))
                    .rem_euclid(std::f64::consts::TAU);
                lane[3][j] = 0.5 * w.k * c;
                lane[4][j] = 0.5 * w.k * sn;
                lane[5][j] = 0.5 * w.k;
                lane[6][j] = w.omega;
                let a = w.amplitude.abs();
                b.crest_u += a;
                b.rate_t += a * w.omega.abs();
                b.rate_x += a * w.k.abs();
            }
            self.amp.push(f64x4::new(lane[0]));
            self.amp2.push(f64x4::new(lane[1]));
            self.phase.push(f64x4::new(lane[2]));
            self.hkx.push(f64x4::new(lane[3]));
            self.hky.push(f64x4::new(lane[4]));
            self.hk.push(f64x4::new(lane[5]));
            let (sn, cs) = (f64x4::new(lane[6]) * f64x4::splat(0.5 * dt)).sin_cos();
            self.rot_re.push(cs);
            self.rot_im.push(sn);
        }
        b.crest = b.crest_u * ramp;
        b
    }

    /// The unit half-phasor (cos, sin of ϑ/2) and the half-decay e^{k z/2} of block `b` of
    /// components at the point `p`, evaluated.
    fn exact_block(&self, b: usize, p: &Vector3<f64>, s: &BodyState) -> (f64x4, f64x4, f64x4) {
        let (dx, dy) = (
            f64x4::splat(p.x - s.position.x),
            f64x4::splat(p.y - s.position.y),
        );
        let half = self.phase[b] - (self.hkx[b] * dx + self.hky[b] * dy);
        let (sn, cs) = half.sin_cos();
        (cs, sn, (self.hk[b] * f64x4::splat(p.z)).exp())
    }

    /// Evaluates vertex `i`'s unit half-phasors and half-decays at the point `p`.
    fn vertex_exact(&mut self, i: usize, p: &Vector3<f64>, s: &BodyState) {
        let nb = self.amp.len();
        for b in 0..nb {
            let (cs, sn, d) = self.exact_block(b, p, s);
            let v = &mut self.vstate[3 * nb * i..3 * nb * (i + 1)];
            v[b] = cs;
            v[nb + b] = sn;
            v[2 * nb + b] = d;
        }
    }

    /// Advances vertex `i`'s unit half-phasors and half-decays, evaluated in the previous call,
    /// by this call's rotations and by its own displacement `d` (world, m) since: a rotation
    /// and a decay factor from short series. False if a step is too large for the series (the
    /// vertex is then to be evaluated).
    fn advance(&mut self, i: usize, d: (f64, f64, f64)) -> bool {
        let nb = self.amp.len();
        let (dx, dy, dz) = (f64x4::splat(d.0), f64x4::splat(d.1), f64x4::splat(d.2));
        let mut worst_phase = f64x4::ZERO;
        let mut worst_decay = f64x4::ZERO;
        let v = &mut self.vstate[3 * nb * i..3 * nb * (i + 1)];
        let (ur, rest) = v.split_at_mut(nb);
        let (ui, dec) = rest.split_at_mut(nb);
        let (hkx, hky, hk) = (&self.hkx[..nb], &self.hky[..nb], &self.hk[..nb]);
        let (rc, rs) = (&self.rot_re[..nb], &self.rot_im[..nb]);
        for b in 0..nb {
            let e = hkx[b] * dx + hky[b] * dy;
            let x = hk[b] * dz;
            worst_phase = worst_phase.max(e.abs());
            worst_decay = worst_decay.max(x.abs());
            let (c, sn) = cos_sin_series(e, 3);
            // e^{i(ω Δt/2 − ε)}.
            let (qr, qi) = (rc[b] * c + rs[b] * sn, rs[b] * c - rc[b] * sn);
            let (a, bb) = (ur[b], ui[b]);
            ur[b] = a * qr - bb * qi;
            ui[b] = a * qi + bb * qr;
            dec[b] *= exp_series(x, 6);
        }
        let (wp, wd) = (worst_phase.to_array(), worst_decay.to_array());
        wp.iter().all(|&x| x <= MAX_PHASE_STEP) && wd.iter().all(|&x| x <= MAX_DECAY_STEP)
    }

    /// Fills node `i`'s half-phasors from vertex `i`'s unit half-phasors and half-decays;
    /// returns ρ g η_u there (η_u the unramped incident elevation, Pa).
    fn node_from_unit(&mut self, i: usize) -> f64 {
        let nb = self.amp.len();
        let mut eta = f64x4::ZERO;
        let v = &self.vstate[3 * nb * i..3 * nb * (i + 1)];
        let n = &mut self.node[3 * nb * i..3 * nb * (i + 1)];
        let (q, q2u) = (&self.amp[..nb], &self.amp2[..nb]);
        for b in 0..nb {
            let (cs, sn, d) = (v[b], v[nb + b], v[2 * nb + b]);
            // ρ g ζ_a cos ϑ = ρ g ζ_a (cos² − sin²)(ϑ/2).
            eta += q2u[b] * (cs * cs - sn * sn);
            let qd = q[b] * d;
            n[b] = qd * cs;
            n[nb + b] = qd * sn;
            n[2 * nb + b] = d;
        }
        eta.reduce_add()
    }

    /// Fills node `n` at `p` from the evaluated vertex `a`: per block of components, its unit
    /// half-phasors rotated and its half-decays scaled by short series over the step from `a`
    /// to `p` where the step is small enough for them, else evaluated (and evaluated wholly if
    /// `a` was not evaluated in this call).
    fn node_at(&mut self, n: usize, a: usize, p: &Vector3<f64>, s: &BodyState) {
        let nb = self.amp.len();
        let from_a = self.vcall[a] == self.call;
        let d = p - self.pos[a];
        let (dx, dy, dz) = (f64x4::splat(d.x), f64x4::splat(d.y), f64x4::splat(d.z));
        for b in 0..nb {
            let e = self.hkx[b] * dx + self.hky[b] * dy;
            let x = self.hk[b] * dz;
            let worst = e.abs().max(x.abs()).to_array();
            let (cs, sn, dp) = if from_a && worst.iter().all(|&w| w <= MAX_CUT_STEP) {
                let (c, sn) = cos_sin_series(e, 5);
                let v = &self.vstate[3 * nb * a..3 * nb * (a + 1)];
                let (ur, ui) = (v[b], v[nb + b]);
                // The unit half-phasor at p: a's times e^{−iε}.
                (
                    ur * c + ui * sn,
                    ui * c - ur * sn,
                    v[2 * nb + b] * exp_series(x, 11),
                )
            } else {
                self.exact_block(b, p, s)
            };
            let qd = self.amp[b] * dp;
            let m = &mut self.node[3 * nb * n..3 * nb * (n + 1)];
            m[b] = qd * cs;
            m[nb + b] = qd * sn;
            m[2 * nb + b] = dp;
        }
    }

    /// The node where the surface cuts edge `e` between the wet vertex `a` and the dry vertex
    /// `b` (made once per step and edge).
    fn cut(&mut self, e: usize, a: usize, b: usize, s: &BodyState) -> usize {
        if self.edge_stamp[e] == self.stamp {
            return self.edge_cut[e] as usize;
        }
        let (ha, hb) = (self.h[a], self.h[b]);
        let along = ha / (ha - hb);
        let p = self.pos[a] + (self.pos[b] - self.pos[a]) * along;
        let n = self.pos.len();
        self.pos.push(p);
        self.h.push(0.0);
        let nb = self.amp.len();
        self.node.resize((n + 1) * 3 * nb, f64x4::ZERO);
        // From the nearer end evaluated in this call (both are, in a cut triangle): the step is
        // then at most half the edge, so the series serve edges twice as long.
        let from = if along > 0.5 && self.vcall[b] == self.call {
            b
        } else {
            a
        };
        self.node_at(n, from, &p, s);
        self.edge_stamp[e] = self.stamp;
        self.edge_cut[e] = n as u32;
        n
    }

    /// The dynamic pressure at the midpoint of nodes `a` and `b`, Pa.
    #[inline]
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
        let (na, nbb) = (
            &self.node[3 * nb * a..3 * nb * (a + 1)],
            &self.node[3 * nb * b..3 * nb * (b + 1)],
        );
        let (ra, rest) = na.split_at(nb);
        let (ia, da) = rest.split_at(nb);
        let (rb, rest) = nbb.split_at(nb);
        let (ib, db) = rest.split_at(nb);
        let mut sum = f64x4::ZERO;
        if pa.z + pb.z <= 0.0 {
            // The midpoint is under still water: the decay there is e^{k z_a/2} e^{k z_b/2}.
            for j in 0..nb {
                sum += ra[j] * rb[j] - ia[j] * ib[j];
            }
        } else {
            // Above: the field is held at its z = 0 value, so the decays are divided out.
            for j in 0..nb {
                sum += (ra[j] * rb[j] - ia[j] * ib[j]) / (da[j] * db[j]);
            }
        }
        sum.reduce_add()
    }

    /// Adds the pressure on the wet triangle of nodes (a, b, c), outward, by its three
    /// edge-midpoint points (world frame).
    fn part(&self, a: usize, b: usize, c: usize, f: &Field, acc: &mut Acc) {
        let pd = [
            self.midpoint_pressure(a, b, f),
            self.midpoint_pressure(b, c, f),
            self.midpoint_pressure(c, a, f),
        ];
        let p = [self.pos[a], self.pos[b], self.pos[c]];
        let sixth = (p[1] - p[0]).cross(&(p[2] - p[0])) / 6.0;
        // Σ_k p_k and Σ_k p_k (q_k − G): the force is −(Σ p) a/6·… and the torque
        // −(Σ p (q − G)) × a/6 (one cross product per triangle).
        let (mut sp, mut spq) = (0.0, Vector3::zeros());
        for k in 0..3 {
            let q = (p[k] + p[(k + 1) % 3]) / 2.0;
            let pr = (-acc.rho_g * q.z + pd[k]).max(0.0);
            sp += pr;
            spq += pr * (q - acc.cg);
        }
        acc.force -= sp * sixth;
        acc.torque -= spq.cross(&sixth);
    }
}

/// cos ε and sin ε by their Taylor series to degrees 2n and 2n + 1 (Horner in ε²:
/// cos ε = 1 − ε²/(1·2) (1 − ε²/(3·4) (…)), sin ε = ε (1 − ε²/(2·3) (1 − ε²/(4·5) (…)))),
/// for small |ε|.
#[inline(always)]
fn cos_sin_series(e: f64x4, n: u32) -> (f64x4, f64x4) {
    let one = f64x4::splat(1.0);
    let e2 = e * e;
    let (mut c, mut s) = (one, one);
    for m in (1..=n).rev() {
        let m = m as f64;
        c = one - e2 * (1.0 / ((2.0 * m - 1.0) * 2.0 * m)) * c;
        s = one - e2 * (1.0 / (2.0 * m * (2.0 * m + 1.0))) * s;
    }
    (c, e * s)
}

/// e^x by its Taylor series to degree `n` (Horner), for small |x|.
#[inline(always)]
fn exp_series(x: f64x4, n: u32) -> f64x4 {
    let one = f64x4::splat(1.0);
    let mut e = one;
    for m in (1..=n).rev() {
        e = one + x * (1.0 / m as f64) * e;
    }
    e
}

/// The bounds of the incident surface in a call: the highest unramped and ramped crest Σ ζ_a
/// (m), and the fastest the unramped elevation can rise in time, Σ ζ_a ω (m/s), and along the
/// surface, Σ ζ_a k (m/m).
#[derive(Debug, Default, Clone, Copy)]
struct Bounds {
    crest_u: f64,
    crest: f64,
    rate_t: f64,
    rate_x: f64,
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

/// The running sums of the cut triangles' wrench (world frame, about the CG).
struct Acc {
    force: Vector3<f64>,
    torque: Vector3<f64>,
    cg: Vector3<f64>,
    rho_g: f64,
}
