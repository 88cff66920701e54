//! The viewer's own frame: the scene graph, its lines and the egui dashboard drawn straight
//! into the picture (a window's surface texture, which kiss3d then presents, or an offscreen
//! texture that is read back), in one 8-bit render pass and egui's own.
//!
//! kiss3d's `render_3d` always rasterises into a 16-bit floating-point film and resolves it to
//! the picture with a fixed tonemap pass; under Mesa's software rasteriser that pass alone cost
//! 25–60 ms of a 1024 × 640 frame (its shader evaluates every tonemap operator, a 3D LUT
//! included, whatever operator is chosen), and blending in the float film was dearer than in
//! 8 bits. The viewer's materials need neither: they shade in linear light and encode the
//! display's gamma themselves (as kiss3d's `Tonemap::None` did: clamp, then x^(1/2.2)), so the
//! picture is drawn directly. kiss3d still owns the window, its events, the surface and the
//! scene graph; everything drawn here goes through its public API (`SceneNode3d::prepare` and
//! `render`, `EguiRenderer`, `Canvas`).
//!
//! Translucent surfaces (the sea, see-through shells) now blend in the display's gamma rather
//! than in linear light, which makes the sea a little less see-through at the same alpha.

use kiss3d::egui;
use kiss3d::prelude::*;

/// One line segment: world end points, colour (straight alpha, sRGB) and width in pixels.
#[derive(Clone, Copy)]
#[repr(C)]
struct Segment {
    a: [f32; 3],
    b: [f32; 3],
    color: [f32; 4],
    width: f32,
}

const SEGMENT_BYTES: u64 = std::mem::size_of::<Segment>() as u64;

/// The lines of a frame (ropes, hull outlines), drawn as screen-space quads of a width in
/// pixels, depth tested against the scene.
#[derive(Default)]
pub struct Lines {
    segments: Vec<Segment>,
}

impl Lines {
    /// Queues a segment from `a` to `b` (world, m), `width` pixels wide.
    pub fn push(&mut self, a: Vec3, b: Vec3, color: Color, width: f32) {
        self.segments.push(Segment {
            a: a.to_array(),
            b: b.to_array(),
            color: [color.r, color.g, color.b, color.a],
            width,
        });
    }

    fn clear(&mut self) {
        self.segments.clear();
    }
}

struct Attachments {
    size: (u32, u32),
    depth: wgpu::TextureView,
    /// The multisampled colour attachment, resolved into the picture.
    msaa: Option<wgpu::TextureView>,
}

/// The offscreen picture and the buffer it is read back through.
struct Offscreen {
    size: (u32, u32),
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    readback: wgpu::Buffer,
    row_bytes: u32,
}

/// Where each frame's time went, ms (the GPU parts measured by waiting for them, only when
/// profiling).
#[derive(Debug, Default, Clone, Copy)]
pub struct Timings {
    /// Scene-graph uniforms and the render pass recorded (CPU).
    pub record: f64,
    /// The 3D pass executed (GPU; 0 unless profiling).
    pub scene: f64,
    /// The dashboard laid out, tessellated and drawn (CPU and GPU).
    pub ui: f64,
    /// The picture copied and read back (offscreen only).
    pub read_back: f64,
}

impl std::fmt::Display for Timings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "record {:.1} ms, 3D pass {:.1} ms, dashboard {:.1} ms, read-back {:.1} ms",
            self.record, self.scene, self.ui, self.read_back
        )
    }
}

/// Draws frames for the viewer; see the module's documentation.
pub struct Renderer {
    format: wgpu::TextureFormat,
    samples: u32,
    attachments: Option<Attachments>,
    offscreen: Option<Offscreen>,
    line_pipeline: PipelineCache,
    line_uniform: wgpu::Buffer,
    line_bind_group: wgpu::BindGroup,
    line_buffer: Option<(wgpu::Buffer, u64)>,
    /// This frame's lines.
    pub lines: Lines,
    egui: EguiRenderer,
    /// Input for the next dashboard pass (a window's pointer events).
    egui_input: egui::RawInput,
    started: std::time::Instant,
    profile: bool,
    /// The last frame's timings.
    pub timings: Timings,
}

/// Line uniforms: view-projection and the viewport size in pixels.
const LINE_UNIFORM_BYTES: u64 = 64 + 16;

impl Renderer {
    /// A renderer for pictures of the context's surface format with `samples` samples per
    /// pixel (1 or 4).
    pub fn new(samples: u32) -> Renderer {
        // kiss3d's window, when dropped, resets its 2D material manager, which a window that
        // never drew in 2D then makes on the spot from caches already cleared (a panic): it
        // is made here, while they stand.
        MaterialManager2d::get_global_manager(|_| ());
        let ctxt = Context::get();
        let format = ctxt.surface_format;
        let line_layout =
            super::material::uniform_layout("keel_lines_layout", wgpu::ShaderStages::VERTEX);
        let line_uniform = ctxt.create_buffer(&wgpu::BufferDescriptor {
            label: Some("keel_lines_uniform"),
            size: LINE_UNIFORM_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let line_bind_group = ctxt.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("keel_lines_bind_group"),
            layout: &line_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: line_uniform.as_entire_binding(),
            }],
        });
        let pipeline_layout = ctxt.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("keel_lines_pipeline_layout"),
            bind_group_layouts: &[Some(&line_layout)],
            immediate_size: 0,
        });
        let shader = ctxt.create_shader_module(Some("keel_lines"), LINE_SHADER);
        let line_pipeline = PipelineCache::new(move |samples| {
            let attributes = wgpu::vertex_attr_array![
                0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32
            ];
            Context::get().create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("keel_lines_pipeline"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: SEGMENT_BYTES,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: &attributes,
                    })],
                    compilation_options: Default::default(),
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_main"),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                    compilation_options: Default::default(),
                }),
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: Context::depth_format(),
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: multisample_state(samples),
                multiview_mask: None,
                cache: None,
            })
        });
        drop(ctxt);
        let egui = EguiRenderer::new();
        // No fading in of windows: an offscreen picture is a single pass after the layout.
        // No window shadows either: their wide soft edges are blended pixel by pixel, a few
        // milliseconds a frame under a software renderer.
        egui.context().all_styles_mut(|s| {
            s.animation_time = 0.0;
            s.visuals.window_shadow = egui::Shadow::NONE;
            s.visuals.popup_shadow = egui::Shadow::NONE;
        });
        Renderer {
            format,
            samples,
            attachments: None,
            offscreen: None,
            line_pipeline,
            line_uniform,
            line_bind_group,
            line_buffer: None,
            lines: Lines::default(),
            egui,
            egui_input: egui::RawInput::default(),
            started: std::time::Instant::now(),
            profile: std::env::var_os("KEEL_VIEW_PROFILE").is_some(),
            timings: Timings::default(),
        }
    }

    fn attachments(&mut self, size: (u32, u32)) -> &Attachments {
        if self.attachments.as_ref().is_none_or(|a| a.size != size) {
            let ctxt = Context::get();
            let texture = |label, format, samples| {
                ctxt.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
            };
            self.attachments = Some(Attachments {
                size,
                depth: texture("keel_depth", Context::depth_format(), self.samples),
                msaa: (self.samples > 1).then(|| texture("keel_msaa", self.format, self.samples)),
            });
        }
        self.attachments.as_ref().expect("just made")
    }

    /// Whether the dashboard wants the pointer (the camera then does not get it).
    pub fn ui_wants_pointer(&self) -> bool {
        self.egui.wants_pointer_input()
    }

    /// Passes a window's pointer event on to the dashboard; `scale` is the window's scale
    /// factor, `cursor` its cursor position (physical pixels).
    pub fn ui_event(&mut self, event: &WindowEvent, scale: f32, cursor: Option<(f64, f64)>) {
        let at = |x: f64, y: f64| egui::pos2(x as f32 / scale, y as f32 / scale);
        let e = match *event {
            WindowEvent::CursorPos(x, y, _) => egui::Event::PointerMoved(at(x, y)),
            WindowEvent::CursorEnter(false) => egui::Event::PointerGone,
            WindowEvent::MouseButton(button, action, _) => {
                let button = match button {
                    MouseButton::Button1 => egui::PointerButton::Primary,
                    MouseButton::Button2 => egui::PointerButton::Secondary,
                    MouseButton::Button3 => egui::PointerButton::Middle,
                    _ => return,
                };
                let Some((x, y)) = cursor else { return };
                egui::Event::PointerButton {
                    pos: at(x, y),
                    button,
                    pressed: action == Action::Press,
                    modifiers: egui::Modifiers::default(),
                }
            }
            WindowEvent::Scroll(dx, dy, _) => egui::Event::MouseWheel {
                unit: egui::MouseWheelUnit::Line,
                delta: egui::vec2(dx as f32, dy as f32),
                phase: egui::TouchPhase::Move,
                modifiers: egui::Modifiers::default(),
            },
            _ => return,
        };
        self.egui_input.events.push(e);
    }

    /// Draws a frame into `view` (`size` pixels): the scene graph's `layers` in order (their
    /// transforms propagated from `root`), this frame's lines before the last layer, and the
    /// dashboard `ui` (laid out `ui_passes` times: egui shows a new window from its second
    /// pass). The lines are cleared afterwards.
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &mut self,
        view: &wgpu::TextureView,
        size: (u32, u32),
        scale: f32,
        canvas: &Canvas,
        camera: &mut dyn Camera3d,
        root: &mut SceneNode3d,
        layers: &mut [SceneNode3d],
        background: Color,
        ui_passes: usize,
        mut ui: impl FnMut(&egui::Context),
    ) {
        let t0 = std::time::Instant::now();
        let (w, h) = size;
        camera.handle_event(canvas, &WindowEvent::FramebufferSize(w, h));
        camera.update(canvas);
        let mut lights = LightCollection::with_ambient(0.0);
        root.prepare(0, camera, &mut lights, w, h);
        let samples = self.samples;
        let format = self.format;
        let context = RenderContext {
            phase: RenderPhase::Opaque,
            surface_format: format,
            sample_count: samples,
            viewport_width: w,
            viewport_height: h,
            render_layers: u32::MAX,
            force_no_cull: false,
            shadow: None,
        };
        let n_lines = self.upload_lines(camera, size);
        let ctxt = Context::get();
        let mut encoder = ctxt.create_command_encoder(Some("keel_frame"));
        {
            let att = self.attachments(size);
            let (color, resolve) = match &att.msaa {
                Some(m) => (m, Some(view)),
                None => (view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("keel_scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: color,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: background.r as f64,
                            g: background.g as f64,
                            b: background.b as f64,
                            a: 1.0,
                        }),
                        store: if resolve.is_some() {
                            wgpu::StoreOp::Discard
                        } else {
                            wgpu::StoreOp::Store
                        },
                    },
                    depth_slice: None,
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &att.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let last = layers.len().saturating_sub(1);
            for (i, layer) in layers.iter_mut().enumerate() {
                if i == last && n_lines > 0 {
                    let (buffer, _) = self.line_buffer.as_ref().expect("uploaded");
                    pass.set_pipeline(&self.line_pipeline.get(samples));
                    pass.set_bind_group(0, &self.line_bind_group, &[]);
                    pass.set_vertex_buffer(0, buffer.slice(..n_lines as u64 * SEGMENT_BYTES));
                    pass.draw(0..6, 0..n_lines);
                }
                layer.render(0, camera, &lights, &mut pass, &context);
            }
        }
        ctxt.submit(std::iter::once(encoder.finish()));
        let t1 = std::time::Instant::now();
        self.timings.record = (t1 - t0).as_secs_f64() * 1e3;
        if self.profile {
            let _ = ctxt.device.poll(wgpu::PollType::wait_indefinitely());
        }
        let t2 = std::time::Instant::now();
        self.timings.scene = (t2 - t1).as_secs_f64() * 1e3;
        drop(ctxt);
        // The dashboard, over the scene.
        let ctx = self.egui.context().clone();
        ctx.set_pixels_per_point(scale);
        for _ in 0..ui_passes.max(1) {
            let mut input = std::mem::take(&mut self.egui_input);
            input.screen_rect = Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(w as f32 / scale, h as f32 / scale),
            ));
            input.time = Some(self.started.elapsed().as_secs_f64());
            self.egui.begin_frame(input);
            ui(&ctx);
            self.egui.end_frame();
        }
        let att = self.attachments(size);
        let depth = att.depth.clone();
        self.egui.render(view, &depth, w, h, scale);
        if self.profile {
            let _ = Context::get()
                .device
                .poll(wgpu::PollType::wait_indefinitely());
        }
        self.timings.ui = t2.elapsed().as_secs_f64() * 1e3;
        self.lines.clear();
    }

    /// Uploads this frame's lines and their uniforms; returns their number.
    fn upload_lines(&mut self, camera: &dyn Camera3d, size: (u32, u32)) -> u32 {
        let n = self.lines.segments.len();
        if n == 0 {
            return 0;
        }
        let ctxt = Context::get();
        let bytes = n as u64 * SEGMENT_BYTES;
        if self
            .line_buffer
            .as_ref()
            .is_none_or(|(_, cap)| *cap < bytes)
        {
            let cap = bytes.next_power_of_two().max(4096);
            let buffer = ctxt.create_buffer(&wgpu::BufferDescriptor {
                label: Some("keel_lines"),
                size: cap,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            self.line_buffer = Some((buffer, cap));
        }
        let mut data = Vec::with_capacity(bytes as usize);
        for s in &self.lines.segments {
            for x in s.a.iter().chain(&s.b).chain(&s.color).chain([&s.width]) {
                data.extend_from_slice(&x.to_ne_bytes());
            }
        }
        let (buffer, _) = self.line_buffer.as_ref().expect("just made");
        ctxt.write_buffer(buffer, 0, &data);
        let (view, proj) = camera.view_transform_pair(0);
        let mut u: Vec<u8> = Vec::with_capacity(LINE_UNIFORM_BYTES as usize);
        for x in (proj * view.to_mat4()).to_cols_array() {
            u.extend_from_slice(&x.to_ne_bytes());
        }
        for x in [size.0 as f32, size.1 as f32, 0.0, 0.0] {
            u.extend_from_slice(&x.to_ne_bytes());
        }
        ctxt.write_buffer(&self.line_uniform, 0, &u);
        n as u32
    }

    /// An offscreen picture of `size` pixels to draw into (made on first use).
    pub fn offscreen_view(&mut self, size: (u32, u32)) -> wgpu::TextureView {
        if self.offscreen.as_ref().is_none_or(|o| o.size != size) {
            let ctxt = Context::get();
            let texture = ctxt.create_texture(&wgpu::TextureDescriptor {
                label: Some("keel_picture"),
                size: wgpu::Extent3d {
                    width: size.0,
                    height: size.1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: self.format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let row_bytes = (4 * size.0).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
                * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
            let readback = ctxt.create_buffer(&wgpu::BufferDescriptor {
                label: Some("keel_readback"),
                size: row_bytes as u64 * size.1 as u64,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            self.offscreen = Some(Offscreen {
                size,
                texture,
                view,
                readback,
                row_bytes,
            });
        }
        self.offscreen.as_ref().expect("just made").view.clone()
    }

    /// Starts reading the offscreen picture back: the copy is queued behind the frame's
    /// drawing, so that the caller can work (simulate the next frame) while it is drawn;
    /// [`Renderer::finish_read_back`] waits for it.
    pub fn begin_read_back(&mut self) {
        let t0 = std::time::Instant::now();
        let o = self
            .offscreen
            .as_ref()
            .expect("an offscreen picture was drawn");
        let (w, h) = o.size;
        let ctxt = Context::get();
        let mut encoder = ctxt.create_command_encoder(Some("keel_read_back"));
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &o.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &o.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(o.row_bytes),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        ctxt.submit(std::iter::once(encoder.finish()));
        o.readback.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        self.timings.read_back = t0.elapsed().as_secs_f64() * 1e3;
    }

    /// Waits for the read-back that [`Renderer::begin_read_back`] started and returns the
    /// picture as RGB.
    pub fn finish_read_back(&mut self) -> image25::RgbImage {
        let t0 = std::time::Instant::now();
        let o = self
            .offscreen
            .as_ref()
            .expect("an offscreen picture was drawn");
        let (w, h) = o.size;
        let slice = o.readback.slice(..);
        let _ = Context::get()
            .device
            .poll(wgpu::PollType::wait_indefinitely());
        let bgra = matches!(
            self.format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        let mut rgb = Vec::with_capacity((3 * w * h) as usize);
        {
            let data = slice
                .get_mapped_range()
                .expect("the read-back buffer is mapped");
            for row in data.chunks_exact(o.row_bytes as usize) {
                for p in row[..(4 * w) as usize].chunks_exact(4) {
                    if bgra {
                        rgb.extend_from_slice(&[p[2], p[1], p[0]]);
                    } else {
                        rgb.extend_from_slice(&p[..3]);
                    }
                }
            }
        }
        o.readback.unmap();
        self.timings.read_back += t0.elapsed().as_secs_f64() * 1e3;
        image25::RgbImage::from_raw(w, h, rgb).expect("w × h × 3 bytes")
    }
}

const LINE_SHADER: &str = r#"
struct L {
    view_proj: mat4x4<f32>,
    viewport: vec4<f32>,   // xy: pixels
};
@group(0) @binding(0) var<uniform> l: L;

struct In {
    @location(0) a: vec3<f32>,
    @location(1) b: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) width: f32,
};
struct Out {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, s: In) -> Out {
    var pa = l.view_proj * vec4<f32>(s.a, 1.0);
    var pb = l.view_proj * vec4<f32>(s.b, 1.0);
    // Clip the segment to the space in front of the eye.
    let near = 1e-3;
    if pa.w < near && pb.w < near {
        var o: Out;
        o.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        o.color = vec4<f32>(0.0);
        return o;
    }
    if pa.w < near {
        pa = mix(pa, pb, (near - pa.w) / (pb.w - pa.w));
    } else if pb.w < near {
        pb = mix(pb, pa, (near - pb.w) / (pa.w - pb.w));
    }
    // Corners 0, 1 at a and 2, 3 at b, on either side: triangles (0 1 2) and (2 1 3).
    let corner = array<u32, 6>(0u, 1u, 2u, 2u, 1u, 3u)[vi];
    let half = 0.5 * l.viewport.xy;
    let sa = pa.xy / pa.w * half;
    let sb = pb.xy / pb.w * half;
    var d = sb - sa;
    let len = length(d);
    d = select(vec2<f32>(1.0, 0.0), d / len, len > 1e-6);
    let side = select(-1.0, 1.0, (corner & 1u) == 1u);
    let end = select(-1.0, 1.0, corner >= 2u);
    // Half a width across the segment, and half a width beyond its ends (square caps).
    let offset = (vec2<f32>(-d.y, d.x) * side + d * end) * (0.5 * s.width) / half;
    var p = select(pa, pb, corner >= 2u);
    p = vec4<f32>(p.xy + offset * p.w, p.zw);
    var o: Out;
    o.clip = p;
    o.color = s.color;
    return o;
}

@fragment
fn fs_main(i: Out) -> @location(0) vec4<f32> {
    return i.color;
}
"#;
