//! The offscreen render targets (color and depth, at the output size or twice it) and the
//! readback of the color target into a [`Framebuffer`] (rows padded to 256 bytes).

use glam::Vec3;
use scene::Framebuffer;

use crate::{GpuContext, GpuError};

/// The color target: linear, unclamped floats (like the CPU framebuffer).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// The depth buffer.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A color texture, its depth buffer and the mappable buffer the color is copied into.
pub(crate) struct Targets {
    width: u32,
    height: u32,
    color: wgpu::Texture,
    /// The depth buffer's view.
    pub depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    /// Bytes per row of the copy: `16 · width` rounded up to 256.
    padded_row: u32,
}

impl Targets {
    /// Creates the targets at `width × height`.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            "color",
            COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = texture("depth", DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT)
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
        Self { width, height, color, depth, readback, padded_row }
    }

    /// A view of the color target to render into.
    pub fn color_view(&self) -> wgpu::TextureView {
        self.color.create_view(&Default::default())
    }

    /// Records the copy of the color target into the readback buffer.
    pub fn copy_to_readback(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d { width: self.width, height: self.height, depth_or_array_layers: 1 },
        );
    }

    /// Maps the readback buffer (after the copy was submitted) and unpads its rows.
    pub fn read(&self, context: &GpuContext) -> Result<Framebuffer, GpuError> {
        let floats = read_buffer(context, &self.readback)?;
        let row_floats = self.padded_row as usize / 4;
        let width = self.width as usize;
        let mut image = Framebuffer::new(self.width, self.height, Vec3::ZERO);
        for (y, row) in image.pixels_mut().chunks_exact_mut(width).enumerate() {
            let start = y * row_floats;
            for (x, pixel) in row.iter_mut().enumerate() {
                let i = start + 4 * x;
                *pixel = Vec3::new(floats[i], floats[i + 1], floats[i + 2]);
            }
        }
        Ok(image)
    }
}

/// Maps a buffer and returns its contents as floats.
pub(crate) fn read_buffer(context: &GpuContext, buffer: &wgpu::Buffer) -> Result<Vec<f32>, GpuError> {
    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        sender.send(result).ok();
    });
    context
        .device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    let view = slice.get_mapped_range().map_err(|e| GpuError::Readback(e.to_string()))?;
    let floats = bytemuck::cast_slice::<u8, f32>(&view).to_vec();
    drop(view);
    buffer.unmap();
    Ok(floats)
}
