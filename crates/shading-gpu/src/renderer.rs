//! The headless renderer: a scene is uploaded once ([`GpuRenderer::prepare`], in
//! `prepare.rs`) and drawn as often as needed ([`GpuRenderer::draw`]), with pipelines
//! specialised per scene by WGSL `override` constants and cached (`pipelines.rs`).

use scene::{Framebuffer, Scene, ShadingOrigin};

use crate::frame::{frame_contents, line_vertices, FrameBindings};
use crate::pipelines::{Layouts, Pipelines};
use crate::prepare::upload_texture;
use crate::prepare::{batch_planes, batch_triangles, object_uniform};
use crate::{GpuContext, GpuError, GpuScene, COLOR_FORMAT};

/// The wgpu renderer.
pub struct GpuRenderer {
    pub(crate) context: GpuContext,
    pub(crate) pipelines: Pipelines,
    /// Bilinear (the lesson's `GL_LINEAR`) and trilinear, both repeating.
    pub(crate) samplers: [wgpu::Sampler; 2],
    pub(crate) white: wgpu::TextureView,
    /// Use one generic pipeline (run-time light counts, every term) instead of specialised ones.
    pub generic: bool,
    /// The memory budget [`GpuRenderer::prepare`] checks a scene against
    /// ([`Scene::validate_within`]).
    pub(crate) memory_budget: u64,
}

impl GpuRenderer {
    /// Finds an adapter and builds the renderer; [`GpuError::NoAdapter`] where there is none.
    pub fn new() -> Result<Self, GpuError> {
        let context = GpuContext::new()?;
        if !context.can_render_to(COLOR_FORMAT) {
            return Err(GpuError::Unsupported(format!(
                "{} cannot render to {COLOR_FORMAT:?}, the linear float target",
                context.describe()
            )));
        }
        Ok(Self::with_context(context))
    }

    /// Builds the renderer on an existing context (a windowed program's).
    #[must_use]
    pub fn with_context(context: GpuContext) -> Self {
        let device = &context.device;
        let sampler = |label, mipmap_filter| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some(label),
                address_mode_u: wgpu::AddressMode::Repeat,
                address_mode_v: wgpu::AddressMode::Repeat,
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                mipmap_filter,
                ..Default::default()
            })
        };
        let samplers = [
            sampler("bilinear repeat", wgpu::MipmapFilterMode::Nearest),
            sampler("trilinear repeat", wgpu::MipmapFilterMode::Linear),
        ];
        let white = upload_texture(&context, [(1, 1, vec![255, 255, 255, 255])]);
        let pipelines = Pipelines::new(device);
        Self {
            context,
            pipelines,
            samplers,
            white,
            generic: false,
            memory_budget: scene::DEFAULT_MEMORY_BUDGET,
        }
    }

    /// The memory budget scenes are checked against, in bytes ([`scene::DEFAULT_MEMORY_BUDGET`],
    /// 2 GiB, unless set).
    #[must_use]
    pub fn memory_budget(&self) -> u64 {
        self.memory_budget
    }

    /// Checks the scenes [`GpuRenderer::prepare`] takes against `bytes` of memory.
    pub fn set_memory_budget(&mut self, bytes: u64) {
        self.memory_budget = bytes;
    }

    /// The GPU in use.
    #[must_use]
    pub fn context(&self) -> &GpuContext {
        &self.context
    }

    pub(crate) fn layouts(&self) -> &Layouts {
        &self.pipelines.layouts
    }

    /// Number of pipelines built so far (one per distinct [`PipelineKey`](crate::PipelineKey)).
    #[must_use]
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.count()
    }

    /// Rewrites the camera and lights of a prepared scene (no geometry upload): for a viewer
    /// that orbits. The scene must have the same light counts as when it was prepared.
    pub fn update_frame(&self, prepared: &GpuScene, scene: &Scene) {
        let queue = &self.context.queue;
        let (width, height) = (prepared.width, prepared.height);
        let summary = scene.needs().lights;
        let write = |bindings: &FrameBindings, origin| {
            let (frame, positional, _) = frame_contents(scene, &summary, width, height, origin);
            queue.write_buffer(&bindings.uniform, 0, bytemuck::bytes_of(&frame));
            if std::mem::size_of_val(positional.as_slice()) as u64 == bindings.positional.size() {
                queue.write_buffer(&bindings.positional, 0, bytemuck::cast_slice(&positional));
            }
        };
        let eye = scene.camera.eye.as_dvec3();
        write(&prepared.frame, eye);
        // An object shaded from the eye moves its frame with the eye; one shaded from its
        // centre keeps it.
        let moved = |origin: ShadingOrigin| {
            if origin.at_eye {
                ShadingOrigin { point: eye, ..origin }
            } else {
                origin
            }
        };
        for (origin, bindings) in &prepared.objects {
            write(bindings, moved(*origin).point);
        }
        for part in &prepared.parts {
            let origin = moved(prepared.objects[part.object].0);
            let object = object_uniform(part.model, &part.materials, origin);
            queue.write_buffer(&part.object_buffer, 0, bytemuck::bytes_of(&object));
            let Some(scene_object) = scene.objects.get(part.object) else { continue };
            if part.parts.end > scene_object.parts.len() {
                continue;
            }
            if let Some(buffer) = &part.planes {
                let planes = batch_planes(scene_object, part.parts.clone(), origin.point, true);
                if std::mem::size_of_val(planes.as_slice()) as u64 == buffer.size() {
                    queue.write_buffer(buffer, 0, bytemuck::cast_slice(&planes));
                }
            }
            // Adaptive: the decision depends on the eye and the lights.
            if part.adaptive {
                let triangles = batch_triangles(scene, scene_object, part.parts.clone(), origin.point);
                if std::mem::size_of_val(triangles.as_slice()) as u64 == part.triangles.size() {
                    queue.write_buffer(&part.triangles, 0, bytemuck::cast_slice(&triangles));
                }
            }
        }
        if let Some((buffer, count)) = &prepared.lines {
            let vertices = line_vertices(&scene.lines, scene.camera.eye);
            if vertices.len() as u32 == *count {
                queue.write_buffer(buffer, 0, bytemuck::cast_slice(&vertices));
            }
        }
    }

    /// Encodes the scene's draw into `view` (a texture of `COLOR_FORMAT`-compatible
    /// `format`, with `depth`), for windowed programs that present it themselves.
    pub fn encode(
        &mut self,
        prepared: &GpuScene,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) {
        let device = &self.context.device;
        for part in &prepared.parts {
            self.pipelines.build(device, part.key, format);
        }
        if prepared.lines.is_some() {
            self.pipelines.build_lines(device, format);
        }
        let b = prepared.background;
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: b.x as f64,
                        g: b.y as f64,
                        b: b.z as f64,
                        a: 1.0,
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        for part in &prepared.parts {
            pass.set_bind_group(0, &prepared.objects[part.object].1.group, &[]);
            pass.set_pipeline(self.pipelines.get(part.key, format));
            pass.set_bind_group(1, &part.object_group, &[]);
            pass.set_bind_group(2, &part.texture_group, &[]);
            match &part.edges {
                // Three edges per triangle, six vertices (a quad) per edge.
                Some(edges) => {
                    pass.set_vertex_buffer(0, edges.slice(..));
                    pass.draw(0..6, 0..part.count);
                }
                None => {
                    pass.set_vertex_buffer(0, part.vertices.slice(..));
                    pass.draw(0..part.count, 0..1);
                }
            }
        }
        if let Some((buffer, count)) = &prepared.lines {
            pass.set_pipeline(self.pipelines.lines(format));
            pass.set_bind_group(0, &prepared.frame.group, &[]);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..6, 0..*count);
        }
    }

    /// Draws a prepared scene and reads it back as a linear framebuffer.
    pub fn draw(&mut self, prepared: &GpuScene) -> Result<Framebuffer, GpuError> {
        let targets = &prepared.targets;
        let view = targets.color_view();
        let mut encoder = self.context.device.create_command_encoder(&Default::default());
        self.encode(prepared, &mut encoder, &view, &targets.depth, COLOR_FORMAT);
        targets.copy_to_readback(&mut encoder);
        self.context.queue.submit([encoder.finish()]);
        let image = targets.read(&self.context)?;
        self.context.take_error()?;
        let mut image = if prepared.supersample { image.downsample_2x2() } else { image };
        // A float target holds what the shader's sums overflowed to; the output saturates as
        // the lighting does.
        image.saturate();
        Ok(image)
    }

    /// Uploads and draws `scene` once.
    pub fn render(&mut self, scene: &Scene) -> Result<Framebuffer, GpuError> {
        let prepared = self.prepare(scene)?;
        self.draw(&prepared)
    }
}
