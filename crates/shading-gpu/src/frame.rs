//! What a draw binds at group 0: the frame uniform (view-projection, eye, `Σ La`, light
//! counts, viewport) and the two light arrays, all relative to a centre: each object's
//! ([`scene::Object::center`]) as the CPU renderer shades it, the eye for the lines.

use glam::{DMat4, DVec3, Mat4, Vec3};
use lighting_math::{Light, LightSummary};
use scene::Scene;
use wgpu::util::DeviceExt;

use crate::layout::{GpuDirectionalLight, GpuFrame, GpuLine, GpuPositionalLight};

/// The frame bind group and the buffers a viewer rewrites when the camera moves.
pub(crate) struct FrameBindings {
    /// Group 0: the uniform and the two light arrays.
    pub group: wgpu::BindGroup,
    /// The [`GpuFrame`] uniform.
    pub uniform: wgpu::Buffer,
    /// The point and spot lights.
    pub positional: wgpu::Buffer,
}

impl FrameBindings {
    /// Uploads the uniform and the light arrays and binds them with `layout`.
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        frame: &GpuFrame,
        positional: &[GpuPositionalLight],
        directional: &[GpuDirectionalLight],
    ) -> Self {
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
        Self { group, uniform, positional }
    }
}

/// The frame uniform of a scene drawn at `width × height`, in the frame centred on `origin`
/// (world coordinates): its `view_projection` takes positions relative to `origin`
/// (`P · V · T(origin − e)`, formed in f64) and its eye is `e − origin`.
pub(crate) fn frame_uniform(
    scene: &Scene,
    width: u32,
    height: u32,
    summary: &LightSummary,
    origin: DVec3,
) -> GpuFrame {
    let (_, _, ambient) = light_buffers(&scene.lights);
    let c = &scene.camera;
    let eye = c.eye.as_dvec3();
    // The view from the eye placed at the origin, after the shift from `origin` to the eye.
    let view = DMat4::look_at_rh(DVec3::ZERO, c.target.as_dvec3() - eye, c.up.as_dvec3())
        * DMat4::from_translation(origin - eye);
    let projection = DMat4::perspective_rh(
        (c.fov_y_degrees as f64).to_radians(),
        width as f64 / height as f64,
        c.near as f64,
        c.far as f64,
    );
    let view_projection = (projection * view).as_mat4();
    let rays = c.pixel_rays(width, height);
    let ray = |v: DVec3| v.as_vec3().extend(0.0).to_array();
    GpuFrame {
        ray_start: ray(rays.start),
        ray_across: ray(rays.across),
        ray_down: ray(rays.down),
        view_projection: view_projection.to_cols_array_2d(),
        eye: (eye - origin).as_vec3().to_array(),
        ambient: ambient.to_array(),
        counts: [summary.points as u32, summary.spots as u32, summary.directionals as u32, 0],
        viewport: [width as f32, height as f32, 0.0, 0.0],
        view_direction: match scene.eye() {
            lighting_math::Eye::Toward(v) => v.extend(0.0).to_array(),
            _ => [0.0; 4],
        },
        ..GpuFrame::default()
    }
}

/// Everything group 0 holds for a draw shaded relative to `origin`: the uniform and the
/// light arrays (points and spots shifted to `origin` in f64, then rounded).
/// `summary` is `scene.needs().lights`, found once by the caller (it reads every part).
pub(crate) fn frame_contents(
    scene: &Scene,
    summary: &LightSummary,
    width: u32,
    height: u32,
    origin: DVec3,
) -> (GpuFrame, Vec<GpuPositionalLight>, Vec<GpuDirectionalLight>) {
    let frame = frame_uniform(scene, width, height, summary, origin);
    let (positional, directional, _) = light_buffers(&relative_lights(scene, origin));
    (frame, positional, directional)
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

/// The scene's lights shifted so that `origin` is the origin (as the CPU renderer shades).
pub(crate) fn relative_lights(scene: &Scene, origin: DVec3) -> Vec<Light> {
    scene.lights.iter().map(|l| l.relative_to(origin)).collect()
}

/// `T(−origin) · M`, computed in f64: the model matrix in the frame centred on `origin`.
pub(crate) fn relative_model(model: Mat4, origin: DVec3) -> Mat4 {
    (DMat4::from_translation(-origin) * model.as_dmat4()).as_mat4()
}

/// The lines, relative to the eye.
pub(crate) fn line_vertices(lines: &[scene::Line], eye: Vec3) -> Vec<GpuLine> {
    let eye = eye.as_dvec3();
    let relative = |p: Vec3| (p.as_dvec3() - eye).as_vec3().to_array();
    lines
        .iter()
        .map(|l| GpuLine {
            start: relative(l.start),
            start_color: l.start_color.to_array(),
            end: relative(l.end),
            end_color: l.end_color.to_array(),
        })
        .collect()
}
