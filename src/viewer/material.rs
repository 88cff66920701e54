//! The viewer's one material: a small WGSL shader in place of kiss3d's physically based
//! uber-shader, which under a software rasteriser (Mesa's llvmpipe) cost about 0.6–1.4 s per
//! 1024 × 640 frame by itself. Lambert lighting from one sun with an ambient term, distance
//! fog into the sky colour, and three special modes:
//!
//! - **hull**: the wave field is evaluated at every vertex, so each fragment knows its height
//!   above the instantaneous surface; the wetted part takes its own colour and the waterline is
//!   drawn as a dark band (at least 1.5 pixels wide);
//! - **sea**: a flat grid whose vertices are displaced by the wave field on the GPU, with
//!   normals from the field's gradient, shaded with a Fresnel mix of deep water and sky and a
//!   sun glint, so that waves and their direction show;
//! - **unlit**: the colour as given.
//!
//! Every object carries one uniform block; the wave components (at most [`MAX_COMPONENTS`]) and
//! the lighting are shared through [`Frame`], which the viewer updates once per frame. Colours
//! are lit in linear light and written gamma-encoded (x^(1/2.2)) into the viewer's 8-bit
//! picture (`render.rs`); each mode is its own shader module.
//! World frame: z up, still water at z = 0, metres.

use std::any::Any;
use std::cell::RefCell;
use std::rc::Rc;

use kiss3d::glamx::Mat4;
use kiss3d::prelude::vertex_index::VERTEX_INDEX_FORMAT;
use kiss3d::prelude::*;

use crate::waves::Sea;

/// The largest number of wave components drawn; an irregular sea with more shows its
/// [`MAX_COMPONENTS`] largest (by amplitude).
pub const MAX_COMPONENTS: usize = 64;

/// How an object is shaded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Lambert lighting, two-sided.
    Lit,
    /// A hull: dry and wetted colours split at the instantaneous surface, the waterline drawn.
    Hull,
    /// The sea surface (vertices displaced by the wave field).
    Sea,
    /// The colour as given.
    Unlit,
}

impl Mode {
    fn code(self) -> f32 {
        match self {
            Mode::Lit => 0.0,
            Mode::Hull => 1.0,
            Mode::Sea => 2.0,
            Mode::Unlit => 3.0,
        }
    }
}

/// What all objects share in a frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Direction towards the sun (world, unit).
    pub sun: Vec3,
    /// Ambient fraction of the lighting, 0–1.
    pub ambient: f32,
    /// Sky colour (fog and reflections).
    pub sky: [f32; 3],
    /// Deep-water colour of the sea.
    pub deep: [f32; 3],
    /// Fog from this distance to the camera, m …
    pub fog_start: f32,
    /// … to full sky colour at this one, m.
    pub fog_end: f32,
    /// Wave components as (k cos β, k sin β, ramped amplitude, ω t − φ): rad/m, rad/m, m, rad.
    pub waves: Vec<[f32; 4]>,
    /// Horizontal centre of the sea's wave fade (world, m) and the radii over which the waves'
    /// height fades out (m): far cells are too coarse for the waves.
    pub fade: [f32; 4],
}

impl Default for Frame {
    fn default() -> Self {
        Frame {
            sun: Vec3::new(0.5, 0.6, 0.62).normalize(),
            ambient: 0.42,
            sky: [0.78, 0.86, 0.93],
            deep: [0.05, 0.25, 0.42],
            fog_start: 400.0,
            fog_end: 2500.0,
            waves: Vec::new(),
            fade: [0.0, 0.0, 600.0, 1500.0],
        }
    }
}

impl Frame {
    /// Sets the wave components of `sea` at time `t` (s), the largest [`MAX_COMPONENTS`].
    pub fn set_sea(&mut self, sea: &Sea, t: f64) {
        let ramp = sea.ramp(t);
        let mut comps: Vec<&crate::waves::RegularWave> = sea.components.iter().collect();
        if comps.len() > MAX_COMPONENTS {
            comps.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
            comps.truncate(MAX_COMPONENTS);
        }
        self.waves = comps
            .iter()
            .map(|w| {
                let (c, s) = w.direction();
                // The phase is reduced modulo 2π in f64 so that f32 keeps its precision.
                let ph = (w.omega * t - w.phase).rem_euclid(std::f64::consts::TAU);
                [
                    (w.k * c) as f32,
                    (w.k * s) as f32,
                    (ramp * w.amplitude) as f32,
                    ph as f32,
                ]
            })
            .collect();
    }
}

/// The shared frame state, as the materials hold it.
pub type SharedFrame = Rc<RefCell<Frame>>;

/// Floats in one object's uniform block (see the shader's `U`).
const UNIFORM_FLOATS: usize = 64 + 4 * MAX_COMPONENTS;

struct ObjectGpu {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl GpuData for ObjectGpu {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// How a material blends and tests depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pipeline {
    /// Alpha blending (straight alpha) instead of replacing.
    pub blend: bool,
    /// Whether the depth buffer is written.
    pub depth_write: bool,
    /// Back faces culled (closed, outward meshes only).
    pub cull: bool,
}

/// The material: one pipeline and shading mode, with the shared frame state.
pub struct Shaded {
    mode: Mode,
    pipeline: PipelineCache,
    layout: wgpu::BindGroupLayout,
    frame: SharedFrame,
    /// Wetted colour for [`Mode::Hull`].
    wet: [f32; 3],
    scratch: Vec<f32>,
}

/// A material as kiss3d's scene nodes take it.
pub type MaterialRef = Rc<RefCell<Box<dyn Material3d + 'static>>>;

/// The bind group layout of one uniform buffer at binding 0, seen by `visibility`.
pub(super) fn uniform_layout(label: &str, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayout {
    Context::get().create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    })
}

impl Shaded {
    /// A material of the given mode and pipeline; `wet` is the wetted colour of a hull.
    pub fn material(mode: Mode, pipe: Pipeline, wet: [f32; 3], frame: SharedFrame) -> MaterialRef {
        let ctxt = Context::get();
        let layout = uniform_layout("keel_shaded_layout", wgpu::ShaderStages::VERTEX_FRAGMENT);
        let pipeline_layout = ctxt.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("keel_shaded_pipeline_layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let shader = ctxt.create_shader_module(Some("keel_shaded"), &shader_source(mode));
        let pipeline = PipelineCache::new(move |samples| {
            let ctxt = Context::get();
            let layout = |attributes| wgpu::VertexBufferLayout {
                array_stride: 12,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes,
            };
            let buffers = [Some(layout(&ATTR_POS)), Some(layout(&ATTR_NORMAL))];
            ctxt.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("keel_shaded_pipeline"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    buffers: &buffers,
                    compilation_options: Default::default(),
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_main"),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: Context::get().surface_format,
                        blend: Some(if pipe.blend {
                            wgpu::BlendState::ALPHA_BLENDING
                        } else {
                            wgpu::BlendState::REPLACE
                        }),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                    compilation_options: Default::default(),
                }),
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    strip_index_format: None,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: pipe.cull.then_some(wgpu::Face::Back),
                    polygon_mode: wgpu::PolygonMode::Fill,
                    unclipped_depth: false,
                    conservative: false,
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: Context::depth_format(),
                    depth_write_enabled: Some(pipe.depth_write),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: multisample_state(samples),
                multiview_mask: None,
                cache: None,
            })
        });
        Rc::new(RefCell::new(Box::new(Shaded {
            mode,
            pipeline,
            layout,
            frame,
            wet,
            scratch: Vec::with_capacity(UNIFORM_FLOATS),
        }) as Box<dyn Material3d>))
    }
}

/// Vertex attributes: positions and normals, 3 × f32 each, one buffer each.
const ATTR_POS: [wgpu::VertexAttribute; 1] = [wgpu::VertexAttribute {
    offset: 0,
    shader_location: 0,
    format: wgpu::VertexFormat::Float32x3,
}];
const ATTR_NORMAL: [wgpu::VertexAttribute; 1] = [wgpu::VertexAttribute {
    offset: 0,
    shader_location: 1,
    format: wgpu::VertexFormat::Float32x3,
}];

/// sRGB colour components (as kiss3d's colours and the background are given) to the linear
/// values the shader lights and the film stores.
fn linear(c: [f32; 3]) -> [f32; 3] {
    c.map(|x| {
        if x <= 0.04045 {
            x / 12.92
        } else {
            ((x + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// A colour as the materials draw it unlit (linear, then gamma-encoded): a picture's
/// background in the materials' encoding.
pub fn display(c: Color) -> Color {
    let [r, g, b] = linear([c.r, c.g, c.b]).map(|x| x.powf(1.0 / 2.2));
    Color::new(r, g, b, c.a)
}

fn push_mat4(out: &mut Vec<f32>, m: &Mat4) {
    out.extend_from_slice(&m.to_cols_array());
}

impl Material3d for Shaded {
    fn create_gpu_data(&self) -> Box<dyn GpuData> {
        let ctxt = Context::get();
        let buffer = ctxt.create_buffer(&wgpu::BufferDescriptor {
            label: Some("keel_shaded_uniforms"),
            size: (UNIFORM_FLOATS * 4) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = ctxt.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("keel_shaded_bind_group"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            }],
        });
        Box::new(ObjectGpu { buffer, bind_group })
    }

    fn prepare(
        &mut self,
        pass: usize,
        transform: Pose3,
        scale: Vec3,
        camera: &mut dyn Camera3d,
        _lights: &LightCollection,
        data: &ObjectData3d,
        gpu_data: &mut dyn GpuData,
        _viewport_width: u32,
        _viewport_height: u32,
    ) {
        let Some(gpu) = gpu_data.as_any_mut().downcast_mut::<ObjectGpu>() else {
            return;
        };
        let (view, proj) = camera.view_transform_pair(pass);
        let f = self.frame.borrow();
        let u = &mut self.scratch;
        u.clear();
        push_mat4(u, &(proj * view.to_mat4()));
        push_mat4(u, &transform.to_mat4());
        u.extend_from_slice(&[scale.x, scale.y, scale.z, self.mode.code()]);
        let c = data.color();
        let [r, g, b] = linear([c.r, c.g, c.b]);
        u.extend_from_slice(&[r, g, b, c.a]);
        let [r, g, b] = linear(self.wet);
        u.extend_from_slice(&[r, g, b, 0.12]);
        let eye = camera.eye();
        u.extend_from_slice(&[eye.x, eye.y, eye.z, f.fog_start]);
        u.extend_from_slice(&[f.sun.x, f.sun.y, f.sun.z, f.ambient]);
        let [r, g, b] = linear(f.sky);
        u.extend_from_slice(&[r, g, b, f.fog_end]);
        let n = f.waves.len().min(MAX_COMPONENTS);
        let [r, g, b] = linear(f.deep);
        u.extend_from_slice(&[r, g, b, n as f32]);
        u.extend_from_slice(&f.fade);
        for w in f.waves.iter().take(n) {
            u.extend_from_slice(w);
        }
        u.resize(UNIFORM_FLOATS, 0.0);
        let bytes: Vec<u8> = u.iter().flat_map(|x| x.to_ne_bytes()).collect();
        Context::get().write_buffer(&gpu.buffer, 0, &bytes);
    }

    fn render(
        &mut self,
        _pass: usize,
        _transform: Pose3,
        _scale: Vec3,
        _camera: &mut dyn Camera3d,
        _lights: &LightCollection,
        data: &ObjectData3d,
        mesh: &mut GpuMesh3d,
        _instances: &mut InstancesBuffer3d,
        gpu_data: &mut dyn GpuData,
        render_pass: &mut wgpu::RenderPass<'_>,
        context: &RenderContext,
    ) {
        if !data.surface_rendering_active() {
            return;
        }
        let Some(gpu) = gpu_data.as_any_mut().downcast_mut::<ObjectGpu>() else {
            return;
        };
        mesh.coords().write().expect("mesh lock").load_to_gpu();
        mesh.normals().write().expect("mesh lock").load_to_gpu();
        mesh.faces().write().expect("mesh lock").load_to_gpu();
        let coords = mesh.coords().read().expect("mesh lock");
        let normals = mesh.normals().read().expect("mesh lock");
        let faces = mesh.faces().read().expect("mesh lock");
        let (Some(cb), Some(nb), Some(fb)) = (coords.buffer(), normals.buffer(), faces.buffer())
        else {
            return;
        };
        let pipeline = self.pipeline.get(context.sample_count);
        render_pass.set_pipeline(&pipeline);
        render_pass.set_bind_group(0, &gpu.bind_group, &[]);
        render_pass.set_vertex_buffer(0, cb.slice(..));
        render_pass.set_vertex_buffer(1, nb.slice(..));
        render_pass.set_index_buffer(fb.slice(..), VERTEX_INDEX_FORMAT);
        render_pass.draw_indexed(0..mesh.num_indices(), 0, 0..1);
    }
}

/// The shader of one mode. The mode is a constant of the module, so that the compiler drops
/// the other modes' code: a software rasteriser (llvmpipe) executes both sides of a branch
/// with masks, so an uber-shader would cost every mode's work on every vertex and fragment.
/// The sea has entry points of its own, whose vertex shader passes only the position and the
/// colour on (a software rasteriser interpolates every varying of every fragment).
fn shader_source(mode: Mode) -> String {
    let entries = if mode == Mode::Sea { SEA } else { SURFACE };
    format!(
        "const MODE: f32 = {:.1};\n{}{}",
        mode.code(),
        COMMON.replace("MAX_COMPONENTS", &MAX_COMPONENTS.to_string()),
        entries
    )
}

/// What every mode's shader has: the uniforms, the vertex input, the wave field, the sea's
/// shading.
const COMMON: &str = r#"
struct U {
    view_proj: mat4x4<f32>,
    model: mat4x4<f32>,
    scale_mode: vec4<f32>,   // xyz: scale, w: mode (0 lit, 1 hull, 2 sea, 3 unlit)
    color: vec4<f32>,
    wet: vec4<f32>,          // rgb: wetted colour, w: waterline half-width, m
    eye: vec4<f32>,          // xyz: camera, w: fog start, m
    sun: vec4<f32>,          // xyz: towards the sun, w: ambient
    sky: vec4<f32>,          // rgb: sky, w: fog end, m
    deep: vec4<f32>,         // rgb: deep water, w: number of wave components
    fade: vec4<f32>,         // xy: centre, z..w: radii of the sea's wave fade, m
    comps: array<vec4<f32>, MAX_COMPONENTS>, // (kx, ky, amplitude, ωt − φ)
};
@group(0) @binding(0) var<uniform> u: U;

struct VsIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};
// Elevation and its x, y derivatives of the wave field at p.
fn wave(p: vec2<f32>) -> vec3<f32> {
    var r = vec3<f32>(0.0, 0.0, 0.0);
    let n = u32(u.deep.w);
    for (var i = 0u; i < n; i = i + 1u) {
        let c = u.comps[i];
        let th = c.w - c.x * p.x - c.y * p.y;
        r.x = r.x + c.z * cos(th);
        let s = c.z * sin(th);
        r.y = r.y + s * c.x;
        r.z = r.z + s * c.y;
    }
    return r;
}

// The sea at a vertex `world` of unit normal `n`: deep water lit by the sun, the sky reflected
// by Fresnel, a sun glint (its crests show the waves), fogged into the sky far away; display
// gamma. Lit per vertex (the grid's cells are 6 m near the vessels), so that the fragment shader
// of the largest surface in the picture only interpolates: under a software renderer that
// halves its cost.
fn sea_shade(world: vec3<f32>, n: vec3<f32>) -> vec4<f32> {
    let to_eye = u.eye.xyz - world;
    let dist = length(to_eye);
    let v = to_eye / max(dist, 1e-3);
    let sun = u.sun.xyz;
    let amb = u.sun.w;
    let ndv = clamp(dot(n, v), 0.0, 1.0);
    let m1 = 1.0 - ndv;
    let m2 = m1 * m1;
    let fr = 0.02 + 0.98 * m2 * m2 * m1;
    let diffuse = u.deep.rgb * (amb + (1.0 - amb) * max(dot(n, sun), 0.0));
    let r = reflect(-v, n);
    var g = max(dot(r, sun), 0.0);
    g = g * g;
    g = g * g;
    g = g * g;
    g = g * g;
    g = g * g;
    g = g * g;
    g = g * g;
    let glint = g * 0.8;
    let lit = mix(diffuse, u.sky.rgb * 0.85, fr * 0.8) + vec3<f32>(glint);
    var a = mix(u.color.a, 1.0, fr * 0.8);
    // Far away the sea is fogged into the sky, opaque over the deep water behind it.
    let fog = smoothstep(u.eye.w, u.sky.w, dist);
    a = mix(a, 1.0, fog);
    let c = clamp(mix(lit, u.sky.rgb, fog), vec3<f32>(0.0), vec3<f32>(1.0));
    return vec4<f32>(pow(c, vec3<f32>(1.0 / 2.2)), a);
}

"#;

/// The sea's entry points: the grid displaced by the wave field and lit per vertex.
const SEA: &str = r#"
struct SeaOut {
    @builtin(position) clip: vec4<f32>,
    // Colour and opacity, display gamma.
    @location(0) shade: vec4<f32>,
};

@vertex
fn vs_main(v: VsIn) -> SeaOut {
    var o: SeaOut;
    var world = (u.model * vec4<f32>(v.position * u.scale_mode.xyz, 1.0)).xyz;
    let r = length(world.xy - u.fade.xy);
    let f = 1.0 - smoothstep(u.fade.z, u.fade.w, r);
    let w = wave(world.xy) * f;
    world.z = world.z + w.x;
    // Wave slopes are small (ak ≈ 0.05 for 0.8 m, 100 m waves): the shading triples them so that
    // the waves and their direction read at a glance.
    let n = vec3<f32>(-3.0 * w.y, -3.0 * w.z, 1.0);
    o.shade = sea_shade(world, normalize(n));
    o.clip = u.view_proj * vec4<f32>(world, 1.0);
    return o;
}

@fragment
fn fs_main(i: SeaOut) -> @location(0) vec4<f32> {
    return i.shade;
}
"#;

/// The entry points of every other mode: lit (two-sided), hull (split at the surface, the
/// waterline drawn) and unlit surfaces.
const SURFACE: &str = r#"
struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) height: f32,
};

@vertex
fn vs_main(v: VsIn) -> VsOut {
    var o: VsOut;
    let mode = MODE;
    let world = (u.model * vec4<f32>(v.position * u.scale_mode.xyz, 1.0)).xyz;
    let n = (u.model * vec4<f32>(v.normal / u.scale_mode.xyz, 0.0)).xyz;
    o.height = 0.0;
    if mode > 0.5 && mode < 1.5 {
        o.height = world.z - wave(world.xy).x;
    }
    o.world = world;
    o.normal = n;
    o.clip = u.view_proj * vec4<f32>(world, 1.0);
    return o;
}

@fragment
fn fs_main(i: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let mode = MODE;
    var n = normalize(i.normal);
    if !front && mode < 1.5 {
        n = -n;
    }
    let to_eye = u.eye.xyz - i.world;
    let dist = length(to_eye);
    let sun = u.sun.xyz;
    let amb = u.sun.w;
    var col = u.color.rgb;
    var a = u.color.a;
    var lit: vec3<f32>;
    if mode > 2.5 {
        lit = col;
    } else {
        if mode > 0.5 {
            let h = i.height;
            if h < 0.0 {
                col = u.wet.rgb;
            }
            let band = max(u.wet.w, 1.5 * fwidth(h));
            if abs(h) < band {
                col = vec3<f32>(0.97, 0.97, 0.9);
                a = 1.0;
            }
        }
        lit = col * (amb + (1.0 - amb) * max(dot(n, sun), 0.0));
    }
    let fog = smoothstep(u.eye.w, u.sky.w, dist);
    // The picture is 8-bit and stores the display's gamma.
    let c = clamp(mix(lit, u.sky.rgb, fog), vec3<f32>(0.0), vec3<f32>(1.0));
    return vec4<f32>(pow(c, vec3<f32>(1.0 / 2.2)), a);
}
"#;
