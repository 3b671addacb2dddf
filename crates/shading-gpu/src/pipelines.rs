//! The render pipelines: what each is specialised for ([`PipelineKey`], the override
//! constants of `render.wgsl`), the bind group layouts they share with the compare pipeline,
//! and the cache that builds each pipeline once.

use std::collections::HashMap;

use lighting_math::{LightSummary, Terms};
use scene::{Cull, Scene, Shading};

use crate::layout::{GpuEdge, GpuLine, GpuVertex};
use crate::{shaders, DEPTH_FORMAT};

/// What a pipeline is specialised for: the override constants of `render.wgsl`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// The shading model (`SHADING` is its `u8` code).
    pub shading: Shading,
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
    /// The terms compiled in: specular, attenuation, Blinn-Phong.
    pub terms: Terms,
    /// One pipeline for every scene: counts read at run time, every term evaluated.
    pub generic: bool,
    /// Discard back faces.
    pub cull_back: bool,
    /// A batch of several materials: each triangle names its own (`MANY_MATERIALS`); a
    /// batch of one reads its only material at a constant index, as before batching.
    pub many_materials: bool,
    /// Back faces lit with the negated normal (the part's material is two-sided).
    pub two_sided: bool,
    /// `E` added to every fragment (the part's material emits).
    pub emission: bool,
    /// An emission texture multiplies `E`.
    pub emission_textured: bool,
    /// The infinite viewer: one `v` for every point.
    pub infinite_viewer: bool,
}

impl PipelineKey {
    /// The key for a scene's lights and switches, for `part` drawn with `shading` (its
    /// object's, [`Scene::shading_of`]): its texture, emission and two-sidedness.
    #[must_use]
    pub fn for_scene(
        scene: &Scene,
        summary: &LightSummary,
        (shading, part): (Shading, &scene::Part),
        generic: bool,
    ) -> Self {
        Self {
            shading,
            textured: part.texture.is_some(),
            two_sided: part.material.two_sided,
            emission: part.material.has_emission(),
            emission_textured: part.material.has_emission() && part.emission_texture.is_some(),
            infinite_viewer: scene.viewer == lighting_math::Viewer::Infinite,
            wireframe: scene.wireframe,
            points: if generic { 0 } else { summary.points as u32 },
            spots: if generic { 0 } else { summary.spots as u32 },
            directionals: if generic { 0 } else { summary.directionals as u32 },
            terms: if generic { Terms::all(scene.specular) } else { Terms::of(summary, scene.specular) },
            generic,
            cull_back: scene.cull == Cull::Back,
            many_materials: false,
        }
    }

    fn constants(&self) -> Vec<(&'static str, f64)> {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        vec![
            ("SHADING", self.shading as u8 as f64),
            ("TEXTURED", flag(self.textured)),
            ("CULL_BACK", flag(self.cull_back)),
            ("POINT_COUNT", self.points as f64),
            ("SPOT_COUNT", self.spots as f64),
            ("DIRECTIONAL_COUNT", self.directionals as f64),
            ("SPECULAR", flag(self.terms.specular)),
            ("BLINN", flag(self.terms.blinn)),
            ("ATTENUATION", flag(self.terms.attenuation)),
            ("GENERIC", flag(self.generic)),
            ("MANY_MATERIALS", flag(self.many_materials)),
            ("TWO_SIDED", flag(self.two_sided)),
            ("EMISSION", flag(self.emission)),
            ("EMISSION_TEXTURED", flag(self.emission_textured)),
            ("INFINITE_VIEWER", flag(self.infinite_viewer)),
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
    pub fn new(device: &wgpu::Device) -> Self {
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
            entries: &[buffer(0, wgpu::BufferBindingType::Uniform), buffer(1, storage), buffer(2, storage)],
        });
        // The surface texture (0), its sampler (1), the emission texture (2), by the fragments.
        let image = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let sampler = wgpu::BindGroupLayoutEntry {
            binding: 1,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        };
        let texture = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("texture"),
            entries: &[image(0), sampler, image(2)],
        });
        Self { frame, object, texture }
    }
}

/// The shader modules, the pipeline layout and the pipelines built so far.
pub(crate) struct Pipelines {
    pub layouts: Layouts,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    line_module: wgpu::ShaderModule,
    render: HashMap<(PipelineKey, wgpu::TextureFormat), wgpu::RenderPipeline>,
    lines: HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>,
}

impl Pipelines {
    /// Compiles `render.wgsl` and `lines.wgsl`; builds no pipeline yet.
    pub fn new(device: &wgpu::Device) -> Self {
        let layouts = Layouts::new(device);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::render_source().into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[Some(&layouts.frame), Some(&layouts.object), Some(&layouts.texture)],
            immediate_size: 0,
        });
        let line_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lines.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::lines_source().into()),
        });
        Self { layouts, module, layout, line_module, render: HashMap::new(), lines: HashMap::new() }
    }

    /// Number of triangle pipelines built so far.
    pub fn count(&self) -> usize {
        self.render.len()
    }

    /// The pipeline for `key` and `format`, built by [`Pipelines::build`].
    pub fn get(&self, key: PipelineKey, format: wgpu::TextureFormat) -> &wgpu::RenderPipeline {
        &self.render[&(key, format)]
    }

    /// The lines' pipeline for `format`, built by [`Pipelines::build_lines`].
    pub fn lines(&self, format: wgpu::TextureFormat) -> &wgpu::RenderPipeline {
        &self.lines[&format]
    }

    /// Builds (once) the pipeline for `key` drawing into `format`.
    pub fn build(&mut self, device: &wgpu::Device, key: PipelineKey, format: wgpu::TextureFormat) {
        let (module, layout) = (&self.module, &self.layout);
        self.render.entry((key, format)).or_insert_with(|| {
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
        });
    }

    /// Builds (once) the pipeline of the scene's lines drawing into `format`.
    pub fn build_lines(&mut self, device: &wgpu::Device, format: wgpu::TextureFormat) {
        let (module, frame) = (&self.line_module, &self.layouts.frame);
        self.lines.entry(format).or_insert_with(|| {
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
