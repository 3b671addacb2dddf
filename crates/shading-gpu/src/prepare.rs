//! Preparation: a scene uploaded once ([`GpuRenderer::prepare`]) into a [`GpuScene`]:
//! geometry de-indexed with each triangle's flat source, materials, textures with their mip
//! chains, lights and render targets, every device limit checked before anything is created.

use glam::{DVec3, Mat4, Vec3};
use lighting_math::LightSummary;
use scene::{FlatSource, Scene, Shading, ShadingOrigin};
use wgpu::util::DeviceExt;

use crate::context::check_limit;
use crate::frame::{frame_contents, line_vertices, relative_model, FrameBindings};
use crate::layout::{GpuEdge, GpuObject, GpuVertex, BATCH_MATERIALS};
use crate::pipelines::PipelineKey;
use crate::targets::Targets;
use crate::{GpuContext, GpuError, GpuRenderer, COLOR_FORMAT};

/// A scene uploaded to the GPU, ready to draw.
pub struct GpuScene {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) supersample: bool,
    pub(crate) background: Vec3,
    /// The lines' frame (relative to the eye).
    pub(crate) frame: FrameBindings,
    /// Each object's shading origin and frame (relative to that origin).
    pub(crate) objects: Vec<(ShadingOrigin, FrameBindings)>,
    pub(crate) lines: Option<(wgpu::Buffer, u32)>,
    pub(crate) parts: Vec<GpuPart>,
    pub(crate) targets: Targets,
}

/// A batch: a run of an object's consecutive parts that share a pipeline and a texture,
/// drawn at once from shared buffers (a file of 20,000 one-triangle objects is one draw, not
/// 20,000 draws, buffers and bind groups), with at most [`BATCH_MATERIALS`] materials.
pub(crate) struct GpuPart {
    /// Its object's index (in [`GpuScene::objects`]).
    pub object: usize,
    /// Its parts' indices among its object's parts (consecutive).
    pub parts: std::ops::Range<usize>,
    /// Shaded from the eye: the triangles' planes, rewritten when the eye moves.
    pub planes: Option<wgpu::Buffer>,
    /// Per triangle, its material's index in the batch and (adaptive) whether it is shaded
    /// per pixel; rewritten when the view or the lights move, for adaptive shading.
    pub triangles: wgpu::Buffer,
    pub object_buffer: wgpu::Buffer,
    pub model: Mat4,
    pub materials: Vec<lighting_math::Material>,
    pub vertices: wgpu::Buffer,
    pub count: u32,
    /// Wireframe: one instance per triangle edge.
    pub edges: Option<wgpu::Buffer>,
    pub object_group: wgpu::BindGroup,
    pub texture_group: wgpu::BindGroup,
    pub key: PipelineKey,
    /// Adaptive: per-pixel decisions are rewritten in `update_frame`.
    pub adaptive: bool,
}

/// The memory a draw (a batch, or an object's frame) takes in the GPU stack besides its
/// vertices, lights and textures: its buffers, bind groups and the driver's descriptors
/// (measured on lavapipe: 5,000 one-cube objects take about 1 GB, 200 KiB an object).
pub const GPU_DRAW_BYTES: u64 = 100 << 10;

/// The memory [`GpuRenderer::prepare`] will take for `scene`, in bytes, without touching the
/// GPU: per object its frame and light arrays, per batch of parts ([`GPU_DRAW_BYTES`] each)
/// its vertices (edges for wireframe), triangle data and uniform, the textures with their
/// mip chains, and the render targets. A program compares it with its memory budget before
/// preparing (a scene of 100,000 objects would exhaust a CPU-emulated GPU).
#[must_use]
pub fn memory_estimate(scene: &Scene) -> u64 {
    let summary = scene.needs().lights;
    let factor: u64 = if scene.output.samples >= 4 { 4 } else { 1 };
    let pixels = scene.output.width as u64 * scene.output.height as u64 * factor;
    // Color, depth and the read-back copy.
    let targets = pixels.saturating_mul(16 + 4 + 16);
    let positional = (summary.points + summary.spots).max(1) as u64
        * std::mem::size_of::<crate::layout::GpuPositionalLight>() as u64;
    let directional =
        summary.directionals.max(1) as u64 * std::mem::size_of::<crate::layout::GpuDirectionalLight>() as u64;
    let vertex = std::mem::size_of::<GpuVertex>() as u64
        * if scene.wireframe { 1 + std::mem::size_of::<GpuEdge>() as u64 / 80 } else { 1 };
    let mut total = targets;
    // The lines' frame.
    total = total.saturating_add(GPU_DRAW_BYTES + positional + directional);
    for object in &scene.objects {
        total = total.saturating_add(GPU_DRAW_BYTES + positional + directional);
        let triangles = object.mesh.triangle_count() as u64;
        total = total.saturating_add(triangles.saturating_mul(3 * vertex + 4 + 16));
        for batch in batches(scene, &summary, object, false) {
            total = total.saturating_add(GPU_DRAW_BYTES + std::mem::size_of::<GpuObject>() as u64);
            // Each batch uploads its texture (RGBA, with its mip chain).
            let part = &object.parts[batch.start];
            for t in part.texture.iter().chain(&part.emission_texture) {
                total = total.saturating_add(mesh::Texture::bytes_for(t.width(), t.height(), true) / 3 * 4);
            }
        }
    }
    total
}

impl GpuRenderer {
    /// Uploads `scene`: geometry (de-indexed, with each triangle's flat source), materials,
    /// textures, lights, and the render targets at the output size (twice it for 4 samples),
    /// once [`Scene::validate_within`] the renderer's memory budget accepts it
    /// ([`GpuError::Scene`] where not: nothing is uploaded).
    pub fn prepare(&mut self, scene: &Scene) -> Result<GpuScene, GpuError> {
        scene.validate_within(self.memory_budget).map_err(GpuError::Scene)?;
        let supersample = scene.output.samples >= 4;
        let factor = if supersample { 2 } else { 1 };
        let (width, height) = (scene.output.width * factor, scene.output.height * factor);
        // Every limit is checked before anything is created: wgpu would fail validation.
        let limits = self.context.device.limits();
        check_limit(
            || format!("a {width}x{height} render target"),
            "max_texture_dimension_2d",
            width.max(height) as u64,
            limits.max_texture_dimension_2d as u64,
        )?;
        let summary = scene.needs().lights;
        // The lines are drawn relative to the eye; each object relative to its centre.
        let eye = scene.camera.eye.as_dvec3();
        let (frame, positional, directional) = frame_contents(scene, &summary, width, height, eye);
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
        let device = &self.context.device;
        let layout = &self.pipelines.layouts.frame;
        let frame = FrameBindings::new(device, layout, &frame, &positional, &directional);
        let objects = scene
            .objects
            .iter()
            .map(|object| {
                // As the CPU renderer shades: relative to the object's centre, or to the eye
                // when it is near (see `Object::shading_origin`).
                let origin = object.shading_origin(eye);
                let (frame, positional, directional) =
                    frame_contents(scene, &summary, width, height, origin.point);
                (origin, FrameBindings::new(device, layout, &frame, &positional, &directional))
            })
            .collect::<Vec<_>>();
        let lines = (!scene.lines.is_empty()).then(|| {
            let vertices = line_vertices(&scene.lines, scene.camera.eye);
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("lines"),
                contents: bytemuck::cast_slice(&vertices),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            });
            (buffer, vertices.len() as u32)
        });
        let mut parts = Vec::new();
        for (index, object) in scene.objects.iter().enumerate() {
            let origin = objects[index].0;
            for batch in batches(scene, &summary, object, self.generic) {
                parts.extend(self.prepare_batch(
                    scene,
                    &summary,
                    (index, origin),
                    (object, batch),
                    &limits,
                )?);
            }
        }
        let targets = Targets::new(&self.context.device, width, height);
        self.context.take_error()?;
        Ok(GpuScene {
            width,
            height,
            supersample,
            background: scene.output.background,
            frame,
            objects,
            lines,
            parts,
            targets,
        })
    }

    /// Uploads one batch of an object's parts (none for parts without triangles) and builds
    /// its pipeline.
    fn prepare_batch(
        &mut self,
        scene: &Scene,
        summary: &LightSummary,
        (object_index, origin): (usize, ShadingOrigin),
        (object, batch): (&scene::Object, std::ops::Range<usize>),
        limits: &wgpu::Limits,
    ) -> Result<Option<GpuPart>, GpuError> {
        let parts = &object.parts[batch.clone()];
        let first = &parts[0];
        let triangle_count: usize = parts.iter().map(|p| p.indices.len() / 3).sum();
        if triangle_count == 0 {
            return Ok(None);
        }
        let vertex_bytes = (3 * triangle_count * std::mem::size_of::<GpuVertex>()) as u64;
        let buffer_bytes =
            vertex_bytes * if scene.wireframe { 1 + std::mem::size_of::<GpuEdge>() as u64 / 80 } else { 1 };
        check_limit(
            || format!("{}'s vertices", object.name),
            "max_buffer_size",
            buffer_bytes,
            limits.max_buffer_size,
        )?;
        if let Some(t) = &first.texture {
            check_limit(
                || format!("{}'s {}x{} texture", object.name, t.width(), t.height()),
                "max_texture_dimension_2d",
                t.width().max(t.height()) as u64,
                limits.max_texture_dimension_2d as u64,
            )?;
        }
        let mut vertices = Vec::with_capacity(3 * triangle_count);
        for part in parts {
            vertices.extend(deindex(object, part, scene.flat_source));
        }
        let device = &self.context.device;
        let layouts = &self.pipelines.layouts;
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let (materials, _) = batch_materials(parts);
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("object"),
            contents: bytemuck::bytes_of(&object_uniform(object.model, &materials, origin)),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let shading = scene.shading_of(object);
        let rebuilds = rebuilds_positions(scene, shading, origin);
        let triangles = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("triangles"),
            contents: bytemuck::cast_slice(&batch_triangles(scene, object, batch.clone(), origin.point)),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let planes = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("triangle planes"),
            contents: bytemuck::cast_slice(&batch_planes(object, batch.clone(), origin.point, rebuilds)),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let object_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object"),
            layout: &layouts.object,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: planes.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: triangles.as_entire_binding() },
            ],
        });
        let trilinear = scene.texture_filter == scene::TextureFilter::Trilinear;
        let view_of = |texture: &Option<mesh::Texture>| match texture {
            Some(t) => {
                let rgba = |level: &mesh::MipLevel| {
                    let bytes = level.texels.iter().flat_map(|&[r, g, b]| [r, g, b, 255]).collect();
                    (level.width, level.height, bytes)
                };
                if trilinear {
                    upload_texture(&self.context, t.levels().map(rgba))
                } else {
                    // The base level only, as the lesson's GL_LINEAR samples.
                    upload_texture(&self.context, t.levels().take(1).map(rgba))
                }
            }
            None => self.white.clone(),
        };
        let texture_view = view_of(&first.texture);
        let emission_view = view_of(&first.emission_texture);
        let texture_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("texture"),
            layout: &layouts.texture,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&texture_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.samplers[trilinear as usize]),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&emission_view),
                },
            ],
        });
        let edges = scene.wireframe.then(|| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("edges"),
                contents: bytemuck::cast_slice(&wireframe_edges(&vertices)),
                usage: wgpu::BufferUsages::VERTEX,
            })
        });
        let key = PipelineKey {
            many_materials: materials.len() > 1,
            ..PipelineKey::for_scene(scene, summary, (shading, first), self.generic)
        };
        self.pipelines.build(&self.context.device, key, COLOR_FORMAT);
        Ok(Some(GpuPart {
            object: object_index,
            parts: batch,
            planes: rebuilds.then_some(planes),
            triangles,
            object_buffer: uniform,
            model: object.model,
            materials,
            vertices: buffer,
            count: vertices.len() as u32,
            edges,
            object_group,
            texture_group,
            key,
            adaptive: shading == Shading::Adaptive,
        }))
    }
}

/// An object's parts as batches: runs of consecutive parts with the same pipeline and the
/// same texture (the same decoded image, not merely equal texels), at most
/// [`BATCH_MATERIALS`] a run. Consecutive, so the draw order, and which of two triangles at
/// the same depth wins, stays the submission order.
pub(crate) fn batches(
    scene: &Scene,
    summary: &LightSummary,
    object: &scene::Object,
    generic: bool,
) -> Vec<std::ops::Range<usize>> {
    let shading = scene.shading_of(object);
    let key = |part: &scene::Part| PipelineKey::for_scene(scene, summary, (shading, part), generic);
    let same = |a: &Option<mesh::Texture>, b: &Option<mesh::Texture>| match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => a.same_image(b),
        _ => false,
    };
    let same_texture = |a: &scene::Part, b: &scene::Part| {
        same(&a.texture, &b.texture) && same(&a.emission_texture, &b.emission_texture)
    };
    let mut out: Vec<std::ops::Range<usize>> = Vec::new();
    // The distinct materials of the run being built.
    let mut materials: Vec<lighting_math::Material> = Vec::new();
    for (index, part) in object.parts.iter().enumerate() {
        let fits = |materials: &[lighting_math::Material]| {
            materials.len() < BATCH_MATERIALS || materials.contains(&part.material)
        };
        match out.last_mut() {
            Some(run)
                if fits(&materials)
                    && key(&object.parts[run.start]) == key(part)
                    && same_texture(&object.parts[run.start], part) =>
            {
                run.end = index + 1
            }
            _ => {
                out.push(index..index + 1);
                materials.clear();
            }
        }
        if !materials.contains(&part.material) {
            materials.push(part.material);
        }
    }
    out
}

/// The distinct materials of a batch, in order of first use, and each part's slot among them.
pub(crate) fn batch_materials(parts: &[scene::Part]) -> (Vec<lighting_math::Material>, Vec<u32>) {
    let mut materials: Vec<lighting_math::Material> = Vec::new();
    let slots = parts
        .iter()
        .map(|part| match materials.iter().position(|m| *m == part.material) {
            Some(slot) => slot as u32,
            None => {
                materials.push(part.material);
                (materials.len() - 1) as u32
            }
        })
        .collect();
    (materials, slots)
}

/// Per triangle of a batch: its material's slot in the batch (shifted left by one) and, for
/// adaptive shading, bit 0 set where it is shaded per pixel ([`per_pixel`]); one entry for a
/// batch without triangles.
pub(crate) fn batch_triangles(
    scene: &Scene,
    object: &scene::Object,
    batch: std::ops::Range<usize>,
    origin: DVec3,
) -> Vec<u32> {
    let (_, slots) = batch_materials(&object.parts[batch.clone()]);
    // The lights relative to the origin, once for the batch (not once a part).
    let adaptive = (scene.shading_of(object) == Shading::Adaptive).then(|| {
        lighting_math::LightSet::new(&scene.lights.iter().map(|l| l.relative_to(origin)).collect::<Vec<_>>())
    });
    let mut out = Vec::new();
    for (&slot, part) in slots.iter().zip(&object.parts[batch]) {
        match &adaptive {
            Some(lights) => {
                out.extend(per_pixel(scene, object, part, lights, origin).map(|flag| slot << 1 | flag as u32))
            }
            None => out.extend(std::iter::repeat_n(slot << 1, part.indices.len() / 3)),
        }
    }
    if out.is_empty() {
        out.push(0);
    }
    out
}

/// The planes `n · p = d` of a batch's triangles relative to `origin`, formed in f64, as
/// `[n, d]` (the CPU renderer's), where Phong rebuilds positions from them; one unused entry
/// elsewhere.
pub(crate) fn batch_planes(
    object: &scene::Object,
    batch: std::ops::Range<usize>,
    origin: DVec3,
    rebuilds: bool,
) -> Vec<[f32; 4]> {
    if !rebuilds {
        return vec![[0.0; 4]];
    }
    let model = object.model.as_dmat4();
    let mesh = &object.mesh;
    object.parts[batch]
        .iter()
        .flat_map(|part| part.indices.start / 3..part.indices.end / 3)
        .map(|t| {
            let corners =
                mesh.triangle(t).map(|v| model.transform_point3(mesh.positions[v].as_dvec3()) - origin);
            mesh::triangle_plane(corners)
        })
        .collect()
}

/// Uploads a texture's levels (width, height, RGBA8 bytes), largest first: the same texels,
/// and the same mip chain, the CPU renderer samples.
pub(crate) fn upload_texture(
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
/// ([the flat model](scene::schema#the-shading-models)): the centroid with the face normal (oriented by the vertex normals) and the mean
/// color, or the last vertex (OpenGL's provoking vertex) with its normal and color.
fn deindex(object: &scene::Object, part: &scene::Part, flat_source: FlatSource) -> Vec<GpuVertex> {
    let mesh = &object.mesh;
    let color = |v: usize| mesh.colors.as_ref().map_or(object.color, |c| c[v]);
    let normal = |v: usize| mesh.normals.as_ref().map_or(Vec3::ZERO, |n| n[v]);
    let uv = |v: usize| mesh.uvs.as_ref().map_or([0.0, 0.0], |u| u[v].to_array());
    let mut out = Vec::with_capacity(part.indices.len());
    for t in part.indices.start / 3..part.indices.end / 3 {
        let corners = mesh.triangle(t);
        let [a, b, c] = corners.map(|v| mesh.positions[v]);
        let (flat_position, flat_normal, flat_color) = match flat_source {
            FlatSource::Centroid => {
                let normals = mesh.normals.is_some().then(|| corners.map(normal));
                let (centroid, n) = mesh::centroid_face([a, b, c], normals);
                let mean = (color(corners[0]) + color(corners[1]) + color(corners[2])) / 3.0;
                (centroid, n, mean)
            }
            FlatSource::Provoking => {
                let last = corners[2];
                (mesh.positions[last], normal(last), color(last))
            }
        };
        for &v in &corners {
            out.push(GpuVertex {
                position: mesh.positions[v].to_array(),
                normal: normal(v).to_array(),
                color: color(v).to_array(),
                uv: uv(v),
                flat_position: flat_position.to_array(),
                flat_normal: flat_normal.to_array(),
                flat_color: flat_color.to_array(),
            });
        }
    }
    out
}

/// The object uniform of a part shaded relative to `origin`.
pub(crate) fn object_uniform(
    model: Mat4,
    materials: &[lighting_math::Material],
    origin: ShadingOrigin,
) -> GpuObject {
    let mut uniform = GpuObject::new(relative_model(model, origin.point), materials);
    uniform.flags[0] = origin.at_eye as u32;
    uniform
}

/// Whether Phong rebuilds positions from the view rays: shaded from the eye, triangles
/// filled, some pixels shaded per pixel (`shading`, the object's model).
pub(crate) fn rebuilds_positions(scene: &Scene, shading: Shading, origin: ShadingOrigin) -> bool {
    origin.at_eye && shading.is_per_pixel() && !scene.wireframe
}

/// For an adaptive object: per triangle of `part`, whether it is shaded per pixel, where
/// [`lighting_math::gouraud_within`] does not keep Gouraud within the scene's budget (the
/// CPU renderer's decision, from the same inputs: positions and `lights` relative to `origin`,
/// unit world normals).
fn per_pixel<'a>(
    scene: &'a Scene,
    object: &'a scene::Object,
    part: &'a scene::Part,
    lights: &'a lighting_math::LightSet,
    origin: DVec3,
) -> impl Iterator<Item = bool> + 'a {
    let mesh = &object.mesh;
    let model = object.model.as_dmat4();
    let normal_matrix = mesh::normal_matrix(object.model);
    let eye = (scene.camera.eye.as_dvec3() - origin).as_vec3();
    let view = scene.eye().map_position(|_| eye);
    let color = move |v: usize| mesh.colors.as_ref().map_or(object.color, |c| c[v]);
    let normal = move |v: usize| {
        let n = mesh.normals.as_ref().map_or(Vec3::ZERO, |n| n[v]);
        lighting_math::normalize(normal_matrix * n).unwrap_or(Vec3::ZERO)
    };
    (part.indices.start / 3..part.indices.end / 3).map(move |t| {
        let corners = mesh.triangle(t);
        let positions =
            corners.map(|v| (model.transform_point3(mesh.positions[v].as_dvec3()) - origin).as_vec3());
        // A back face of a two-sided material is bounded with the normals it is lit with.
        let [a, b, c] = positions;
        let back = (b - a).cross(c - a).dot(eye - a) < 0.0;
        let triangle = lighting_math::ShadedTriangle {
            positions,
            normals: corners.map(|v| part.material.facing_normal(normal(v), back)),
            colors: corners.map(color),
        };
        !lighting_math::gouraud_within(
            &triangle,
            &part.material,
            lights,
            scene.specular,
            view,
            scene.error_budget,
        )
    })
}
