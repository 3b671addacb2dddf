//! The GPU: instance, adapter, device and queue, found headlessly.

use std::fmt;

/// Why the GPU renderer cannot run.
#[derive(Debug)]
pub enum GpuError {
    /// No adapter (no GPU and no software Vulkan/GL driver) was found.
    NoAdapter(String),
    /// The adapter refused a device.
    Device(String),
    /// Anything else wgpu reported (a validation error, a lost device, a failed readback).
    Other(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(detail) => write!(
                f,
                "no GPU adapter found; use --backend cpu, or install a Vulkan driver (e.g. `apt-get install mesa-vulkan-drivers` for lavapipe) [{detail}]"
            ),
            GpuError::Device(detail) => write!(f, "the GPU adapter refused a device: {detail}"),
            GpuError::Other(detail) => write!(f, "GPU error: {detail}"),
        }
    }
}

impl std::error::Error for GpuError {}

/// An adapter with its device and queue.
pub struct GpuContext {
    /// The instance the adapter came from (kept for surfaces).
    pub instance: wgpu::Instance,
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl GpuContext {
    /// Finds an adapter (Vulkan, then GL; software drivers such as lavapipe count; the
    /// `WGPU_BACKEND` environment variable restricts the choice) and opens a device on it.
    pub fn new() -> Result<Self, GpuError> {
        let instance = |backends| {
            wgpu::Instance::new(wgpu::InstanceDescriptor {
                backends,
                ..wgpu::InstanceDescriptor::new_without_display_handle()
            })
        };
        // WGPU_BACKEND (e.g. `vulkan`, `gl`) restricts the search, as in wgpu's examples.
        if let Some(backends) = wgpu::Backends::from_env() {
            return Self::with_instance(instance(backends), None);
        }
        // Vulkan first (lavapipe where there is no GPU); GL only if Vulkan finds nothing.
        match Self::with_instance(instance(wgpu::Backends::VULKAN), None) {
            Ok(context) => Ok(context),
            Err(vulkan) => Self::with_instance(instance(wgpu::Backends::GL), None)
                .map_err(|gl| GpuError::NoAdapter(format!("Vulkan: {vulkan}; GL: {gl}"))),
        }
    }

    /// Opens a device on an adapter of `instance` (compatible with `surface`, if given).
    pub fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, GpuError> {
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: surface,
            apply_limit_buckets: false,
        }))
        .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let limits = wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("ilumina"),
            required_limits: wgpu::Limits { max_storage_buffers_per_shader_stage: 4, ..limits },
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Self { instance, adapter, device, queue })
    }

    /// The adapter's name and backend, for messages.
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?})", info.name, info.backend)
    }
}
