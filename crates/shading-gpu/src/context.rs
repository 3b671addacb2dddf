//! The GPU: instance, adapter, device and queue, found headlessly.

use std::fmt;

/// Why the GPU renderer cannot run. The messages say what failed; a program adds its own
/// advice (the `render` command names its CPU renderer).
#[derive(Debug)]
#[non_exhaustive]
pub enum GpuError {
    /// The scene has a field out of its domain, or does not fit the memory budget.
    Scene(scene::InvalidScene),
    /// No adapter (no GPU and no software Vulkan/GL driver) was found.
    NoAdapter(String),
    /// The adapter refused a device.
    Device(String),
    /// The scene needs more than one of the adapter's limits allows.
    Limit {
        /// What needs it (`objects[0] (…)'s texture`).
        what: String,
        /// The limit's name in `wgpu::Limits`.
        limit: &'static str,
        /// The value needed.
        needed: u64,
        /// The adapter's limit.
        allowed: u64,
    },
    /// The adapter lacks a capability the renderer needs.
    Unsupported(String),
    /// wgpu reported a validation error (collected, not panicked on).
    Validation(String),
    /// The image could not be read back (a lost device, a failed map).
    Readback(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::Scene(invalid) => write!(f, "the scene cannot be rendered: {invalid}"),
            GpuError::NoAdapter(detail) => write!(
                f,
                "no GPU adapter found (a Vulkan driver, such as Mesa's lavapipe, or a GL driver is needed) [{detail}]"
            ),
            GpuError::Device(detail) => write!(f, "the GPU adapter refused a device: {detail}"),
            GpuError::Limit { what, limit, needed, allowed } => write!(
                f,
                "{what} needs {needed}, over the GPU adapter's {limit} of {allowed}"
            ),
            GpuError::Unsupported(detail) => write!(f, "the GPU adapter cannot render this: {detail}"),
            GpuError::Validation(detail) => write!(f, "GPU validation error: {detail}"),
            GpuError::Readback(detail) => write!(f, "cannot read the image back from the GPU: {detail}"),
        }
    }
}

impl std::error::Error for GpuError {}

/// Checks `needed` against an adapter limit.
pub fn check_limit(
    what: impl FnOnce() -> String,
    limit: &'static str,
    needed: u64,
    allowed: u64,
) -> Result<(), GpuError> {
    if needed > allowed {
        return Err(GpuError::Limit { what: what(), limit, needed, allowed });
    }
    Ok(())
}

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
    /// Validation errors wgpu reported outside an error scope (instead of panicking).
    errors: std::sync::Arc<std::sync::Mutex<Vec<String>>>,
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
        // wgpu panics on an uncaptured validation error by default: collect them instead, so
        // that a failure becomes an error the caller reports.
        let errors = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(std::sync::Arc::new(move |error: wgpu::Error| {
            if let Ok(mut list) = sink.lock() {
                list.push(error.to_string());
            }
        }));
        Ok(Self { instance, adapter, device, queue, errors })
    }

    /// The first validation error wgpu reported since the last call, as a [`GpuError`].
    pub fn take_error(&self) -> Result<(), GpuError> {
        let mut list =
            self.errors.lock().map_err(|_| GpuError::Validation("the error list is poisoned".into()))?;
        let first = list.drain(..).next();
        match first {
            Some(first) => Err(GpuError::Validation(first)),
            None => Ok(()),
        }
    }

    /// Whether the adapter can render to `format` (GL adapters cannot render to
    /// `Rgba32Float`, for one).
    #[must_use]
    pub fn can_render_to(&self, format: wgpu::TextureFormat) -> bool {
        self.adapter
            .get_texture_format_features(format)
            .allowed_usages
            .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
    }

    /// The adapter's name and backend, for messages.
    #[must_use]
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?})", info.name, info.backend)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_reported_by_name() {
        assert!(check_limit(|| "x".into(), "max_buffer_size", 10, 10).is_ok());
        let e = check_limit(|| "objects[0]'s vertices".into(), "max_buffer_size", 11, 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            "objects[0]'s vertices needs 11, over the GPU adapter's max_buffer_size of 10"
        );
    }
}
