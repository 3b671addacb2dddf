//! The headless renderer: a scene is uploaded once ([`GpuRenderer::prepare`]) and drawn as
//! often as needed ([`GpuRenderer::draw`]), with pipelines specialised per scene by WGSL
//! `override` constants and cached.

use std::collections::HashMap;

use glam::{Mat4, Vec3};
use lighting_math::{Light, LightSummary, SpecularModel};
use scene::Framebuffer;
use scene::{Cull, FlatSource, Scene, Shading};
use wgpu::util::DeviceExt;

use crate::context::check_limit;
use crate::layout::{
    GpuDirectionalLight, GpuEdge, GpuFrame, GpuLine, GpuObject, GpuPositionalLight, GpuVertex,
};
use crate::{shaders, GpuContext, GpuError};

/// What a pipeline is specialised for: the override constants of `render.wgsl`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// 0 flat, 1 Gouraud, 2 Phong.
    pub shading: u32,
    /// Whether the part has a texture.
    pub textured: bool,
    /// Edges only: the triangles' edges as a line list.
    pub wireframe: bool,
    /// Number of point lights.
    pub points: u32,
    /// Number of spot lights.
    pub spots: u32,
    /// Number of directional lights.
    pub directionals: u32,
    /// Whether the specular term is compiled in.
    pub specular: bool,
    /// Blinn-Phong instead of Phong.
    pub blinn: bool,
    /// Whether attenuation is compiled in.
    pub attenuation: bool,
    /// One pipeline for every scene: counts read at run time, every term evaluated.
    pub generic: bool,
    /// Discard back faces.
    pub cull_back: bool,
}

impl PipelineKey {
    /// The key for a scene's lights and switches (`textured` per part).
    pub fn for_scene(scene: &Scene, summary: &LightSummary, textured: bool, generic: bool) -> Self {
        Self {
            shading: match scene.shading {
                Shading::Flat => 0,
                Shading::Gouraud => 1,
                Shading::Phong => 2,
            },
            textured,
            wireframe: scene.wireframe,
            points: if generic { 0 } else { summary.points as u32 },
            spots: if generic { 0 } else { summary.spots as u32 },
            directionals: if generic { 0 } else { summary.directionals as u32 },
            specular: generic || summary.specular,
            blinn: scene.specular == SpecularModel::BlinnPhong,
            attenuation: generic || summary.attenuation,
            generic,
            cull_back: scene.cull == Cull::Back,
        }
    }

    fn constants(&self) -> Vec<(&'static str, f64)> {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        vec![
            ("SHADING", self.shading as f64),
            ("TEXTURED", flag(self.textured)),
            ("CULL_BACK", flag(self.cull_back)),
            ("POINT_COUNT", self.points as f64),
            ("SPOT_COUNT", self.spots as f64),
            ("DIRECTIONAL_COUNT", self.directionals as f64),
            ("SPECULAR", flag(self.specular)),
            ("BLINN", flag(self.blinn)),
            ("ATTENUATION", flag(self.attenuation)),
            ("GENERIC", flag(self.generic)),
        ]
    }
}

/// The bind group layouts shared by the render and compare pipelines.
pub(crate) struct Layouts {
    pub frame: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
    pub texture: wgpu::BindGroupLayout,
}

impl Layouts {
    fn new(device: &wgpu::Device) -> Self {
        let visibility =
            wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE;
        let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: None },
            count: None,
        };
        let storage = wgpu::BufferBindingType::Storage { read_only: true };
        let frame = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[buffer(0, wgpu::BufferBindingType::Uniform), buffer(1, storage), buffer(2, storage)],
        });
        let object = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[buffer(0, wgpu::BufferBindingType::Uniform)],
        });
        let texture = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("texture"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        Self { frame, object, texture }
    }
}

/// A scene uploaded to the GPU, ready to draw.
pub struct GpuScene {
    width: u32,
    height: u32,
    supersample: bool,
    background: Vec3,
    frame_group: wgpu::BindGroup,
    frame_buffer: wgpu::Buffer,
    positional_buffer: wgpu::Buffer,
    lines: Option<(wgpu::Buffer, u32)>,
    parts: Vec<GpuPart>,
    colour: wgpu::Texture,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
}

struct GpuPart {
    object_buffer: wgpu::Buffer,
    model: Mat4,
    material: lighting_math::Material,
    vertices: wgpu::Buffer,
    count: u32,
    /// Wireframe: the line list of the triangles' edges.
    edges: Option<wgpu::Buffer>,
    object_group: wgpu::BindGroup,
    texture_group: wgpu::BindGroup,
    key: PipelineKey,
}

/// The wgpu renderer.
pub struct GpuRenderer {
    context: GpuContext,
    layouts: Layouts,
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    pipelines: HashMap<(PipelineKey, wgpu::TextureFormat), wgpu::RenderPipeline>,
    line_pipelines: HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>,
    line_module: wgpu::ShaderModule,
    /// Bilinear (the lesson's `GL_LINEAR`) and trilinear, both repeating.
    samplers: [wgpu::Sampler; 2],
    white: wgpu::TextureView,
    /// Use one generic pipeline (run-time light counts, every term) instead of specialised ones.
    pub generic: bool,
}

/// The colour target: linear, unclamped floats (like the CPU framebuffer).
pub const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// The depth buffer.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

impl GpuRenderer {
    /// Finds an adapter and builds the renderer; [`GpuError::NoAdapter`] where there is none.
    pub fn new() -> Result<Self, GpuError> {
        let context = GpuContext::new()?;
        if !context.can_render_to(COLOUR_FORMAT) {
            return Err(GpuError::Unsupported(format!(
                "{} cannot render to {COLOUR_FORMAT:?}, the linear float target",
                context.describe()
            )));
        }
        Ok(Self::with_context(context))
    }

    /// Builds the renderer on an existing context (a windowed program's).
    pub fn with_context(context: GpuContext) -> Self {
        let device = &context.device;
        let layouts = Layouts::new(device);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::render_source().into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[Some(&layouts.frame), Some(&layouts.object), Some(&layouts.texture)],
            immediate_size: 0,
        });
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
        let line_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lines.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::lines_source().into()),
        });
        Self {
            context,
            layouts,
            module,
            pipeline_layout,
            pipelines: HashMap::new(),
            line_pipelines: HashMap::new(),
            line_module,
            samplers,
            white,
            generic: false,
        }
    }

    /// The GPU in use.
    pub fn context(&self) -> &GpuContext {
        &self.context
    }

    pub(crate) fn layouts(&self) -> &Layouts {
        &self.layouts
    }

    /// Number of pipelines built so far (one per distinct [`PipelineKey`]).
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    fn pipeline(&mut self, key: PipelineKey, format: wgpu::TextureFormat) -> &wgpu::RenderPipeline {
        let (device, module, layout) = (&self.context.device, &self.module, &self.pipeline_layout);
        self.pipelines.entry((key, format)).or_insert_with(|| {
            let constants = key.constants();
            let options = wgpu::PipelineCompilationOptions {
                constants: &constants,
                zero_initialize_workgroup_memory: true,
            };
            // Wireframe draws each triangle edge as an instance: OpenGL's one-pixel line as
            // a quad (line_quad.wgsl), the same pixels the CPU draws.
            let vertex_attributes = wgpu::vertex_attr_array![
                0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x2,
                4 => Float32x3, 5 => Float32x3, 6 => Float32x3
            ];
            // The start's seven fields, the end's first four, then the opposite vertex.
            let mut edge_attributes = wgpu::vertex_attr_array![
                0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x2,
                4 => Float32x3, 5 => Float32x3, 6 => Float32x3,
                7 => Float32x3, 8 => Float32x3, 9 => Float32x3, 10 => Float32x2,
                11 => Float32x3
            ];
            edge_attributes[11].offset = std::mem::offset_of!(GpuEdge, opposite) as u64;
            let (entry, fragment_entry, layout_of_buffer) = if key.wireframe {
                let layout = wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<GpuEdge>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &edge_attributes,
                };
                ("vs_edge", "fs_edge", layout)
            } else {
                let layout = wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<GpuVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &vertex_attributes,
                };
                ("vs_main", "fs_main", layout)
            };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("ilumina"),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some(entry),
                    compilation_options: options.clone(),
                    buffers: &[Some(layout_of_buffer)],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: (key.cull_back && !key.wireframe).then_some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth_stencil: depth_less(),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some(fragment_entry),
                    compilation_options: options,
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }

    fn line_pipeline(&mut self, format: wgpu::TextureFormat) {
        let (device, module, frame) = (&self.context.device, &self.line_module, &self.layouts.frame);
        self.line_pipelines.entry(format).or_insert_with(|| {
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("lines"),
                bind_group_layouts: &[Some(frame)],
                immediate_size: 0,
            });
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("lines"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_line"),
                    compilation_options: Default::default(),
                    // One instance per line, drawn as a quad (line_quad.wgsl).
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<GpuLine>() as u64,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: &wgpu::vertex_attr_array![
                            0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x3
                        ],
                    })],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: depth_less(),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_line"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        });
    }

    /// Rewrites the camera and lights of a prepared scene (no geometry upload): for a viewer
    /// that orbits. The scene must have the same light counts as when it was prepared.
    pub fn update_frame(&self, prepared: &GpuScene, scene: &Scene) {
        let queue = &self.context.queue;
        let frame = frame_uniform(scene, prepared.width, prepared.height, &scene.needs().lights);
        queue.write_buffer(&prepared.frame_buffer, 0, bytemuck::bytes_of(&frame));
        // Shading is relative to the eye: the objects and lights move with it.
        for part in &prepared.parts {
            let object = GpuObject::new(relative_model(part.model, scene), &part.material);
            queue.write_buffer(&part.object_buffer, 0, bytemuck::bytes_of(&object));
        }
        if let Some((buffer, count)) = &prepared.lines {
            let vertices = line_vertices(&scene.lines, scene.camera.eye);
            if vertices.len() as u32 == *count {
                queue.write_buffer(buffer, 0, bytemuck::cast_slice(&vertices));
            }
        }
        let (positional, _, _) = light_buffers(&relative_lights(scene));
        if positional.len() as u64 * std::mem::size_of::<GpuPositionalLight>() as u64
            == prepared.positional_buffer.size()
        {
            queue.write_buffer(&prepared.positional_buffer, 0, bytemuck::cast_slice(&positional));
        }
    }

    /// Uploads `scene`: geometry (de-indexed, with each triangle's flat source), materials,
    /// textures, lights, and the render targets at the output size (twice it for 4 samples).
    pub fn prepare(&mut self, scene: &Scene) -> Result<GpuScene, GpuError> {
        let supersample = scene.output.samples >= 4;
        let factor = if supersample { 2 } else { 1 };
        let (width, height) = (scene.output.width * factor, scene.output.height * factor);
        // Every limit is checked before anything is created: wgpu would fail validation.
        let limits = self.context.device.limits();
        let texture_side = limits.max_texture_dimension_2d as u64;
        check_limit(
            || format!("a {width}x{height} render target"),
            "max_texture_dimension_2d",
            width.max(height) as u64,
            texture_side,
        )?;
        let summary = scene.needs().lights;
        // Camera-relative, as the CPU renderer: see `relative_lights` and `relative_model`.
        let (positional, directional, _) = light_buffers(&relative_lights(scene));
        for (what, bytes) in [
            ("point and spot lights", std::mem::size_of_val(positional.as_slice())),
            ("directional lights", std::mem::size_of_val(directional.as_slice())),
        ] {
            check_limit(
                || format!("the scene's {what}"),
                "max_storage_buffer_binding_size",
                bytes as u64,
                limits.max_storage_buffer_binding_size,
            )?;
        }
        let frame = frame_uniform(scene, width, height, &summary);
        let (frame_group, frame_buffer, positional_buffer) = frame_bind_group_with_buffer(
            &self.context.device,
            &self.layouts.frame,
            &frame,
            &positional,
            &directional,
        );
        let lines = (!scene.lines.is_empty()).then(|| {
            let vertices = line_vertices(&scene.lines, scene.camera.eye);
            let buffer = self.context.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("lines"),
                contents: bytemuck::cast_slice(&vertices),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            });
            (buffer, vertices.len() as u32)
        });
        let mut parts = Vec::new();
        for object in &scene.objects {
            for part in &object.parts {
                let vertices = deindex(object, part, scene.flat_source);
                if vertices.is_empty() {
                    continue;
                }
                let buffer_bytes = std::mem::size_of_val(vertices.as_slice()) as u64
                    * if scene.wireframe { 1 + std::mem::size_of::<GpuEdge>() as u64 / 80 } else { 1 };
                check_limit(
                    || format!("{}'s vertices", object.name),
                    "max_buffer_size",
                    buffer_bytes,
                    limits.max_buffer_size,
                )?;
                if let Some(t) = &part.texture {
                    check_limit(
                        || format!("{}'s {}x{} texture", object.name, t.width(), t.height()),
                        "max_texture_dimension_2d",
                        t.width().max(t.height()) as u64,
                        texture_side,
                    )?;
                }
                let device = &self.context.device;
                let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("vertices"),
                    contents: bytemuck::cast_slice(&vertices),
                    usage: wgpu::BufferUsages::VERTEX,
                });
                let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("object"),
                    contents: bytemuck::bytes_of(&GpuObject::new(
                        relative_model(object.model, scene),
                        &part.material,
                    )),
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                });
                let object_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("object"),
                    layout: &self.layouts.object,
                    entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() }],
                });
                let trilinear = scene.texture_filter == scene::TextureFilter::Trilinear;
                let texture_view = match &part.texture {
                    Some(t) => {
                        let rgba = |level: &mesh::MipLevel| {
                            let bytes = level.texels.iter().flat_map(|&[r, g, b]| [r, g, b, 255]).collect();
                            (level.width, level.height, bytes)
                        };
                        if trilinear {
                            upload_texture(&self.context, t.levels().map(rgba))
                        } else {
                            upload_texture(&self.context, t.levels().take(1).map(rgba))
                        }
                    }
                    None => self.white.clone(),
                };
                let texture_group = self.context.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("texture"),
                    layout: &self.layouts.texture,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(&texture_view),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::Sampler(&self.samplers[trilinear as usize]),
                        },
                    ],
                });
                let key = PipelineKey::for_scene(scene, &summary, part.texture.is_some(), self.generic);
                self.pipeline(key, COLOUR_FORMAT);
                let edges = scene.wireframe.then(|| {
                    self.context.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("edges"),
                        contents: bytemuck::cast_slice(&wireframe_edges(&vertices)),
                        usage: wgpu::BufferUsages::VERTEX,
                    })
                });
                parts.push(GpuPart {
                    object_buffer: uniform,
                    model: object.model,
                    material: part.material,
                    vertices: buffer,
                    count: vertices.len() as u32,
                    edges,
                    object_group,
                    texture_group,
                    key,
                });
            }
        }
        let device = &self.context.device;
        let colour = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("colour"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOUR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let depth = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("depth"),
                size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&Default::default());
        // Rows of the copy must be multiples of 256 bytes.
        let padded_row =
            (width * 16).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        self.context.take_error()?;
        Ok(GpuScene {
            width,
            height,
            supersample,
            background: scene.output.background,
            frame_group,
            frame_buffer,
            positional_buffer,
            lines,
            parts,
            colour,
            depth,
            readback,
            padded_row,
        })
    }

    /// Encodes the scene's draw into `view` (a texture of `COLOUR_FORMAT`-compatible
    /// `format`, with `depth`), for windowed programs that present it themselves.
    pub fn encode(
        &mut self,
        prepared: &GpuScene,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) {
        for part in &prepared.parts {
            self.pipeline(part.key, format);
        }
        if prepared.lines.is_some() {
            self.line_pipeline(format);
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
        pass.set_bind_group(0, &prepared.frame_group, &[]);
        for part in &prepared.parts {
            pass.set_pipeline(&self.pipelines[&(part.key, format)]);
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
            pass.set_pipeline(&self.line_pipelines[&format]);
            pass.set_bind_group(0, &prepared.frame_group, &[]);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..6, 0..*count);
        }
    }

    /// Draws a prepared scene and reads it back as a linear framebuffer.
    pub fn draw(&mut self, prepared: &GpuScene) -> Result<Framebuffer, GpuError> {
        let view = prepared.colour.create_view(&Default::default());
        let mut encoder = self.context.device.create_command_encoder(&Default::default());
        self.encode(prepared, &mut encoder, &view, &prepared.depth, COLOUR_FORMAT);
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &prepared.colour,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &prepared.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(prepared.padded_row),
                    rows_per_image: Some(prepared.height),
                },
            },
            wgpu::Extent3d { width: prepared.width, height: prepared.height, depth_or_array_layers: 1 },
        );
        self.context.queue.submit([encoder.finish()]);
        let floats = read_buffer(&self.context, &prepared.readback)?;
        self.context.take_error()?;
        let row_floats = prepared.padded_row as usize / 4;
        let mut image = Framebuffer::new(prepared.width, prepared.height, Vec3::ZERO);
        let pixels = image.pixels_mut();
        for y in 0..prepared.height as usize {
            for x in 0..prepared.width as usize {
                let i = y * row_floats + 4 * x;
                pixels[y * prepared.width as usize + x] = Vec3::new(floats[i], floats[i + 1], floats[i + 2]);
            }
        }
        Ok(if prepared.supersample { image.downsample_2x2() } else { image })
    }

    /// Uploads and draws `scene` once.
    pub fn render(&mut self, scene: &Scene) -> Result<Framebuffer, GpuError> {
        let prepared = self.prepare(scene)?;
        self.draw(&prepared)
    }
}

/// The lines, relative to the eye.
fn line_vertices(lines: &[scene::Line], eye: Vec3) -> Vec<GpuLine> {
    let eye = eye.as_dvec3();
    let relative = |p: Vec3| (p.as_dvec3() - eye).as_vec3().to_array();
    lines
        .iter()
        .map(|l| GpuLine {
            start: relative(l.start),
            start_colour: l.start_color.to_array(),
            end: relative(l.end),
            end_colour: l.end_color.to_array(),
        })
        .collect()
}

/// The scene's lights shifted so that the eye is the origin (as the CPU renderer shades).
fn relative_lights(scene: &Scene) -> Vec<Light> {
    let origin = scene.camera.eye.as_dvec3();
    scene.lights.iter().map(|l| l.relative_to(origin)).collect()
}

/// `T(−eye) · M`, computed in f64: the model matrix in the eye-centred frame.
fn relative_model(model: Mat4, scene: &Scene) -> Mat4 {
    (glam::DMat4::from_translation(-scene.camera.eye.as_dvec3()) * model.as_dmat4()).as_mat4()
}

/// Depth test "less" with writes, as both renderers use.
fn depth_less() -> Option<wgpu::DepthStencilState> {
    Some(wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(true),
        depth_compare: Some(wgpu::CompareFunction::Less),
        stencil: Default::default(),
        bias: Default::default(),
    })
}

/// The frame uniform of a scene drawn at `width × height`.
fn frame_uniform(scene: &Scene, width: u32, height: u32, summary: &LightSummary) -> GpuFrame {
    let (_, _, ambient) = light_buffers(&scene.lights);
    let c = &scene.camera;
    // The view from the eye placed at the origin (objects and lights are shifted by the eye).
    let view = glam::DMat4::look_at_rh(glam::DVec3::ZERO, (c.target - c.eye).as_dvec3(), c.up.as_dvec3());
    let projection = glam::DMat4::perspective_rh(
        (c.fov_y_degrees as f64).to_radians(),
        width as f64 / height as f64,
        c.near as f64,
        c.far as f64,
    );
    let view_projection = (projection * view).as_mat4();
    GpuFrame {
        view_projection: view_projection.to_cols_array_2d(),
        eye: [0.0; 3],
        ambient: ambient.to_array(),
        counts: [summary.points as u32, summary.spots as u32, summary.directionals as u32, 0],
        viewport: [width as f32, height as f32, 0.0, 0.0],
        ..GpuFrame::default()
    }
}

/// Maps a buffer and returns its contents as floats.
pub(crate) fn read_buffer(context: &GpuContext, buffer: &wgpu::Buffer) -> Result<Vec<f32>, GpuError> {
    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        sender.send(result).ok();
    });
    context.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::Other(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| GpuError::Other(e.to_string()))?
        .map_err(|e| GpuError::Other(format!("readback: {e}")))?;
    let view = slice.get_mapped_range().map_err(|e| GpuError::Other(format!("readback: {e}")))?;
    let floats = bytemuck::cast_slice::<u8, f32>(&view).to_vec();
    drop(view);
    buffer.unmap();
    Ok(floats)
}

/// The light arrays for the shaders (points then spots; at least one entry each) and `Σ La`.
pub(crate) fn light_buffers(lights: &[Light]) -> (Vec<GpuPositionalLight>, Vec<GpuDirectionalLight>, Vec3) {
    let mut points = Vec::new();
    let mut spots = Vec::new();
    let mut directional = Vec::new();
    let mut ambient = Vec3::ZERO;
    for light in lights {
        ambient = lighting_math::Vector3::saturate(ambient + light.la());
        match light {
            Light::Ambient(_) => {}
            Light::Point(p) => points.push(GpuPositionalLight::from(p)),
            Light::Spot(s) => spots.push(GpuPositionalLight::from(s)),
            Light::Directional(d) => directional.push(GpuDirectionalLight::from(d)),
        }
    }
    points.extend(spots);
    if points.is_empty() {
        points.push(GpuPositionalLight::default());
    }
    if directional.is_empty() {
        directional.push(GpuDirectionalLight::default());
    }
    (points, directional, ambient)
}

/// The frame bind group: uniforms and the two light arrays.
pub(crate) fn frame_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    frame: &GpuFrame,
    positional: &[GpuPositionalLight],
    directional: &[GpuDirectionalLight],
) -> wgpu::BindGroup {
    frame_bind_group_with_buffer(device, layout, frame, positional, directional).0
}

/// [`frame_bind_group`], also returning the uniform buffer (to update the camera later).
pub(crate) fn frame_bind_group_with_buffer(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    frame: &GpuFrame,
    positional: &[GpuPositionalLight],
    directional: &[GpuDirectionalLight],
) -> (wgpu::BindGroup, wgpu::Buffer, wgpu::Buffer) {
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("frame"),
        contents: bytemuck::bytes_of(frame),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    });
    let storage = |label, contents: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        })
    };
    let positional = storage("positional lights", bytemuck::cast_slice(positional));
    let directional = storage("directional lights", bytemuck::cast_slice(directional));
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("frame"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: positional.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: directional.as_entire_binding() },
        ],
    });
    (group, uniform, positional)
}

/// Uploads a texture's levels (width, height, RGBA8 bytes), largest first: the same texels,
/// and the same mip chain, the CPU renderer samples.
fn upload_texture(
    context: &GpuContext,
    levels: impl IntoIterator<Item = (u32, u32, Vec<u8>)>,
) -> wgpu::TextureView {
    let levels: Vec<(u32, u32, Vec<u8>)> = levels.into_iter().collect();
    let (width, height, _) = levels[0];
    let texture = context.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("surface texture"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, (w, h, bytes)) in levels.iter().enumerate() {
        context.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytes,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * w), rows_per_image: Some(*h) },
            wgpu::Extent3d { width: *w, height: *h, depth_or_array_layers: 1 },
        );
    }
    texture.create_view(&Default::default())
}

/// The edges of de-indexed triangles in OpenGL's polygon-mode order: 0 → 1, 1 → 2, 2 → 0
/// of each.
fn wireframe_edges(vertices: &[GpuVertex]) -> Vec<GpuEdge> {
    vertices
        .chunks_exact(3)
        .flat_map(|t| {
            [(0, 1, 2), (1, 2, 0), (2, 0, 1)].map(|(i, j, k)| GpuEdge {
                start: t[i],
                end: t[j],
                opposite: t[k].position,
            })
        })
        .collect()
}

/// One part's triangles as de-indexed vertices, each carrying its triangle's flat source
/// (SPEC §2): the centroid with the face normal (oriented by the vertex normals) and the mean
/// colour, or the last vertex (OpenGL's provoking vertex) with its normal and colour.
fn deindex(object: &scene::Object, part: &scene::Part, flat_source: FlatSource) -> Vec<GpuVertex> {
    let mesh = &object.mesh;
    let colour = |v: usize| mesh.colors.as_ref().map_or(object.color, |c| c[v]);
    let normal = |v: usize| mesh.normals.as_ref().map_or(Vec3::ZERO, |n| n[v]);
    let uv = |v: usize| mesh.uvs.as_ref().map_or([0.0, 0.0], |u| u[v].to_array());
    let mut out = Vec::with_capacity(part.indices.len());
    for t in part.indices.start / 3..part.indices.end / 3 {
        let corners = mesh.triangle(t);
        let [a, b, c] = corners.map(|v| mesh.positions[v]);
        let (flat_position, flat_normal, flat_colour) = match flat_source {
            FlatSource::Centroid => {
                let mut n = (b - a).cross(c - a);
                let sum = normal(corners[0]) + normal(corners[1]) + normal(corners[2]);
                if mesh.normals.is_some() && n.dot(sum) < 0.0 {
                    n = -n;
                }
                let mean = (colour(corners[0]) + colour(corners[1]) + colour(corners[2])) / 3.0;
                ((a + b + c) / 3.0, n, mean)
            }
            FlatSource::Provoking => {
                let last = corners[2];
                (mesh.positions[last], normal(last), colour(last))
            }
        };
        for &v in &corners {
            out.push(GpuVertex {
                position: mesh.positions[v].to_array(),
                normal: normal(v).to_array(),
                colour: colour(v).to_array(),
                uv: uv(v),
                flat_position: flat_position.to_array(),
                flat_normal: flat_normal.to_array(),
                flat_colour: flat_colour.to_array(),
            });
        }
    }
    out
}
