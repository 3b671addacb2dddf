//! Runs the WGSL `shade` (from `shaders/shade.wgsl`) in a compute shader over a list of
//! cases, so tests can compare it with lighting-math's f32 `shade`.

use glam::Vec3;
use lighting_math::{Light, LightSummary, Material, SpecularModel};
use wgpu::util::DeviceExt;

use crate::frame::{light_buffers, FrameBindings};
use crate::layout::{GpuCase, GpuFrame};
use crate::targets::read_buffer;
use crate::{shaders, GpuError, GpuRenderer};

/// One evaluation: material, surface point, normal (any length), surface color `C`.
#[derive(Clone, Copy, Debug)]
pub struct ShadeCase {
    /// The material.
    pub material: Material,
    /// `p`.
    pub point: Vec3,
    /// `n`.
    pub normal: Vec3,
    /// `C`.
    pub color: Vec3,
}

impl GpuRenderer {
    /// Evaluates `shade` on the GPU for every case under `lights`, seen from `eye`, with
    /// every term compiled in (specular, attenuation) and the light counts as constants.
    pub fn evaluate(
        &self,
        lights: &[Light],
        eye: Vec3,
        model: SpecularModel,
        cases: &[ShadeCase],
    ) -> Result<Vec<Vec3>, GpuError> {
        if cases.is_empty() {
            return Ok(Vec::new());
        }
        let context = self.context();
        let device = &context.device;
        let summary = LightSummary::of(lights, &[]);
        let (positional, directional, ambient) = light_buffers(lights);
        let frame = GpuFrame {
            eye: eye.to_array(),
            ambient: ambient.to_array(),
            counts: [summary.points as u32, summary.spots as u32, summary.directionals as u32, 0],
            ..GpuFrame::default()
        };
        let layouts = self.layouts();
        let frame_group = FrameBindings::new(device, &layouts.frame, &frame, &positional, &directional).group;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("compare.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::compare_source().into()),
        });
        let cases_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cases"),
            entries: &[0, 1].map(|binding| wgpu::BindGroupLayoutEntry {
                binding,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: binding == 0 },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("compare"),
            bind_group_layouts: &[Some(&layouts.frame), Some(&cases_layout)],
            immediate_size: 0,
        });
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let constants = [
            ("POINT_COUNT", summary.points as f64),
            ("SPOT_COUNT", summary.spots as f64),
            ("DIRECTIONAL_COUNT", summary.directionals as f64),
            ("SPECULAR", 1.0),
            ("ATTENUATION", 1.0),
            ("BLINN", flag(model == SpecularModel::BlinnPhong)),
        ];
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("compare"),
            layout: Some(&layout),
            module: &module,
            entry_point: Some("cs_main"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &constants,
                zero_initialize_workgroup_memory: true,
            },
            cache: None,
        });
        let records: Vec<GpuCase> = cases
            .iter()
            .map(|c| GpuCase {
                material: (&c.material).into(),
                point: c.point.to_array(),
                normal: c.normal.to_array(),
                color: c.color.to_array(),
                ..GpuCase::default()
            })
            .collect();
        let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cases"),
            contents: bytemuck::cast_slice(&records),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let size = (cases.len() * 16) as u64;
        let output = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("results"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("results readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let cases_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cases"),
            layout: &cases_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
            ],
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &frame_group, &[]);
            pass.set_bind_group(1, &cases_group, &[]);
            pass.dispatch_workgroups((cases.len() as u32).div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, size);
        context.queue.submit([encoder.finish()]);
        let floats = read_buffer(context, &readback)?;
        Ok(floats.chunks_exact(4).map(|c| Vec3::new(c[0], c[1], c[2])).collect())
    }
}
