//! Presentation, two ways, each with the panel:
//! - a wgpu surface where egui-wgpu draws the panel and the picture, drawn by the GPU or the
//!   CPU renderer (a real GPU);
//! - softbuffer, where the CPU renderer's picture and egui's panel, rasterized on the CPU
//!   (`ui_raster.rs`), reach the window without a GPU round trip (the only adapter a
//!   CPU-emulated one, or none): there a present through the emulated GPU costs more than the
//!   picture.

use std::num::NonZeroU32;
use std::sync::Arc;
use std::time::{Duration, Instant};

use scene::Scene;
use shading_cpu::Framebuffer;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::panel::{self, Layout, Status, PANEL_WIDTH};
use super::ui_raster::{Target, UiRasterizer};
use super::view::{View, KEY_HELP};

/// Where a frame's time went.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct FrameTimes {
    /// Drawing the picture (the CPU renderer's frame, or the GPU's commands recorded).
    pub picture: Duration,
    /// Laying the panel out and painting it.
    pub panel: Duration,
    /// Handing the frame to the window (the GPU's work too, where it draws).
    pub present: Duration,
}

impl FrameTimes {
    /// The three together.
    pub fn total(&self) -> Duration {
        self.picture + self.panel + self.present
    }
}

/// The panel's state, whichever way it is painted: egui, its window input and the widgets'
/// places.
struct PanelUi {
    window: Arc<Window>,
    egui: egui::Context,
    state: egui_winit::State,
    layout: Layout,
    /// When egui asks to be drawn again without input (an animation, a tooltip).
    repaint: Option<Duration>,
}

impl PanelUi {
    fn new(window: &Arc<Window>, event_loop: &ActiveEventLoop, max_texture_side: Option<usize>) -> PanelUi {
        let egui = egui::Context::default();
        let state = egui_winit::State::new(
            egui.clone(),
            egui::ViewportId::ROOT,
            event_loop,
            Some(window.scale_factor() as f32),
            None,
            max_texture_side,
        );
        PanelUi { window: window.clone(), egui, state, layout: Layout::new(), repaint: None }
    }

    /// Lays the panel and the picture out with egui: the panel's actions and egui's output;
    /// `picture_size` becomes the room left for the picture. `texture`: the picture, where
    /// egui paints it.
    fn run(
        &mut self,
        view: &mut View,
        (display, texture): (&Scene, Option<egui::TextureId>),
        (status, use_cpu): (&Status, &mut bool),
        picture_size: &mut (u32, u32),
    ) -> (panel::Actions, egui::FullOutput) {
        let (width, height) = (display.output.width, display.output.height);
        let input = self.state.take_egui_input(&self.window);
        self.layout.clear();
        let mut actions = panel::Actions::default();
        let mut area = None;
        let layout = &mut self.layout;
        let mut output = self.egui.run_ui(input, |ui| {
            if view.panel {
                egui::Panel::right("parameters")
                    .default_size(PANEL_WIDTH)
                    .show(ui, |ui| actions = panel::show(ui, view, status, use_cpu, layout));
            }
            let available = ui.available_rect_before_wrap();
            let ppp = ui.ctx().pixels_per_point();
            if let Some(id) = texture {
                let shown = egui::Rect::from_min_size(
                    available.min,
                    egui::vec2(width as f32 / ppp, height as f32 / ppp),
                );
                let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                ui.painter().image(id, shown, uv, egui::Color32::WHITE);
            }
            area = Some(available);
            if view.help {
                egui::Window::new("Keys")
                    .open(&mut view.help)
                    .collapsible(false)
                    .show(ui.ctx(), |ui| ui.monospace(KEY_HELP));
            }
        });
        self.state.handle_platform_output(&self.window, std::mem::take(&mut output.platform_output));
        self.repaint = output.viewport_output.get(&egui::ViewportId::ROOT).map(|v| v.repaint_delay);
        let ppp = output.pixels_per_point;
        if let Some(area) = area {
            let pixels = |points: f32| ((points * ppp).round() as u32).max(1);
            *picture_size = (pixels(area.width()), pixels(area.height()));
        }
        for rect in self.layout.values_mut() {
            *rect = egui::Rect::from_min_max(
                (rect.min.to_vec2() * ppp).to_pos2(),
                (rect.max.to_vec2() * ppp).to_pos2(),
            );
        }
        (actions, output)
    }

    /// Gives `event` to the panel first: whether it took it (a click on a widget), and whether
    /// the user is typing into one of its fields. A hidden panel takes nothing.
    fn handle_event(&mut self, event: &winit::event::WindowEvent, shown: bool) -> (bool, bool) {
        let consumed = self.state.on_window_event(&self.window, event).consumed;
        match shown {
            true => (consumed, self.egui.text_edit_focused()),
            false => (false, false),
        }
    }
}

/// The 3D picture as a texture egui shows: drawn through `target` (raw bytes) or `encoded`
/// (the sRGB transfer function applied by the hardware), sampled as raw bytes.
pub(super) struct Picture {
    target: wgpu::TextureView,
    encoded: wgpu::TextureView,
    depth: wgpu::TextureView,
    size: (u32, u32),
}

/// The format of the picture's texture (and its `encoded` view's, with sRGB).
const PICTURE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl Picture {
    fn new(device: &wgpu::Device, (width, height): (u32, u32)) -> Picture {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("picture"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: PICTURE_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[PICTURE_FORMAT.add_srgb_suffix()],
        });
        let encoded = texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(PICTURE_FORMAT.add_srgb_suffix()),
            ..Default::default()
        });
        Picture {
            target: texture.create_view(&Default::default()),
            encoded,
            depth: depth_view(device, width, height),
            size: (width, height),
        }
    }
}

/// The window with the panel: a wgpu surface where egui draws the panel and the picture.
pub(super) struct PanelWindow {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    gpu: shading_gpu::GpuRenderer,
    prepared: Option<shading_gpu::GpuScene>,
    picture: Option<Picture>,
    picture_id: Option<egui::TextureId>,
    cpu: shading_cpu::Renderer,
    cpu_image: Framebuffer,
    cpu_texture: Option<egui::TextureHandle>,
    /// Draw with the CPU renderer (the panel switches).
    use_cpu: bool,
    ui: PanelUi,
    painter: egui_wgpu::Renderer,
    /// Where the last frame's time went.
    pub(super) times: FrameTimes,
}

/// The window without a GPU round trip: the CPU renderer's picture and the panel rasterized
/// on the CPU, through softbuffer.
pub(super) struct SoftwareWindow {
    surface: softbuffer::Surface<Arc<Window>, Arc<Window>>,
    renderer: shading_cpu::Renderer,
    image: shading_cpu::Rgba8Framebuffer,
    ui: PanelUi,
    raster: UiRasterizer,
    /// Where the last frame's time went.
    pub(super) times: FrameTimes,
}

/// The most lights the viewer shades on a CPU-emulated GPU (lavapipe) before it draws with
/// the CPU renderer instead.
const MAX_EMULATED_LIGHTS: usize = 64;

/// A pixel of a linear framebuffer as the screen shows it: encoded where `srgb`, 8-bit.
fn display_pixel(color: glam::Vec3, srgb: bool) -> [u8; 3] {
    color.to_array().map(|c| {
        let c = if srgb { lighting_math::srgb_encode(c) } else { c };
        lighting_math::quantize_8bit(c)
    })
}

impl PanelWindow {
    /// The window with the panel on `window`'s wgpu surface; the CPU renderer draws the
    /// picture where `use_cpu`.
    pub(super) fn open(
        window: &Arc<Window>,
        event_loop: &ActiveEventLoop,
        use_cpu: bool,
    ) -> Result<PanelWindow, String> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::VULKAN | wgpu::Backends::GL,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let surface = instance.create_surface(window.clone()).map_err(|e| e.to_string())?;
        let context =
            shading_gpu::GpuContext::with_instance(instance, Some(&surface)).map_err(|e| e.to_string())?;
        let size = window.inner_size();
        let capabilities = surface.get_capabilities(&context.adapter);
        // egui draws in gamma space into a non-sRGB format; prefer one.
        let format = capabilities
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| capabilities.formats.first().copied())
            .ok_or("the surface offers no format")?;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode: capabilities.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: Default::default(),
        };
        surface.configure(&context.device, &config);
        let painter = egui_wgpu::Renderer::new(
            &context.device,
            format,
            egui_wgpu::RendererOptions { dithering: false, ..Default::default() },
        );
        let ui =
            PanelUi::new(window, event_loop, Some(context.device.limits().max_texture_dimension_2d as usize));
        Ok(PanelWindow {
            surface,
            config,
            gpu: shading_gpu::GpuRenderer::with_context(context),
            prepared: None,
            picture: None,
            picture_id: None,
            cpu: shading_cpu::Renderer::new(),
            cpu_image: Framebuffer::default(),
            cpu_texture: None,
            use_cpu,
            ui,
            painter,
            times: FrameTimes::default(),
        })
    }

    /// Whether the adapter is a CPU-emulated GPU (lavapipe, llvmpipe, SwiftShader).
    pub(super) fn emulated(&self) -> bool {
        self.gpu.context().adapter.get_info().device_type == wgpu::DeviceType::Cpu
    }

    /// How long until egui wants another frame without input (`None`: never).
    pub(super) fn repaint(&self) -> Option<Duration> {
        self.ui.repaint
    }

    /// One frame: the picture of `display` (the scene plus the gizmos) drawn at the picture's
    /// size, then the panel and the picture by egui. Returns the panel's actions, or `None`
    /// where the surface was lost and is reconfigured for the next frame.
    pub(super) fn frame(
        &mut self,
        view: &mut View,
        display: &Scene,
        status: &Status,
        picture_size: &mut (u32, u32),
    ) -> Result<Option<panel::Actions>, String> {
        let device = self.gpu.context().device.clone();
        let start = Instant::now();
        let mut encoder = device.create_command_encoder(&Default::default());
        self.choose_renderer(view, display);
        let texture = self.draw_picture(view, display, &mut encoder)?;
        view.changed = false;
        let drawn = Instant::now();
        let (actions, output) =
            self.ui.run(view, (display, texture), (status, &mut self.use_cpu), picture_size);
        let laid_out = Instant::now();
        let presented = self.paint(output, display, encoder)?;
        self.times =
            FrameTimes { picture: drawn - start, panel: laid_out - drawn, present: laid_out.elapsed() };
        Ok(presented.then_some(actions))
    }

    /// Where the GPU's copy of `display` would pass the memory budget, or a CPU-emulated GPU
    /// would shade too many lights, the CPU renderer draws from now on (said once).
    fn choose_renderer(&mut self, view: &View, display: &Scene) {
        if self.use_cpu || !(view.changed || self.prepared.is_none()) {
            return;
        }
        {
            // The GPU's copy of the scene within the budget (two may live at once: the
            // window's and a screenshot's); past it, the CPU renderer draws.
            let needed = shading_gpu::memory_estimate(display);
            if needed.saturating_mul(2) > scene::DEFAULT_MEMORY_BUDGET {
                self.use_cpu = true;
                self.prepared = None;
                crate::complain(&format!(
                    "warning: the GPU renderer would need about {} for this scene, over the memory budget; drawing with the CPU renderer",
                    mesh::input::mebibytes(needed)
                ));
            }
            // A CPU-emulated GPU shades every light of every pixel in its one shader: past a few
            // dozen lights a frame takes minutes there, where the CPU renderer takes seconds.
            let emulated = self.gpu.context().adapter.get_info().device_type == wgpu::DeviceType::Cpu;
            if !self.use_cpu && emulated && display.lights.len() > MAX_EMULATED_LIGHTS {
                self.use_cpu = true;
                self.prepared = None;
                crate::complain(&format!(
                    "warning: {} lights on a CPU-emulated GPU ({}); drawing with the CPU renderer",
                    display.lights.len(),
                    self.gpu.context().describe()
                ));
            }
        }
    }

    /// Draws the picture of `display` (into `encoder` on the GPU, or on the CPU into a texture
    /// egui uploads): the texture egui shows, if any.
    fn draw_picture(
        &mut self,
        view: &View,
        display: &Scene,
        encoder: &mut wgpu::CommandEncoder,
    ) -> Result<Option<egui::TextureId>, String> {
        let device = self.gpu.context().device.clone();
        let (width, height) = (display.output.width, display.output.height);
        if self.use_cpu {
            self.cpu.render_into(display, &mut self.cpu_image).map_err(|e| e.to_string())?;
            let pixels = self
                .cpu_image
                .pixels()
                .iter()
                .map(|&c| {
                    let [r, g, b] = display_pixel(c, display.output.srgb);
                    egui::Color32::from_rgb(r, g, b)
                })
                .collect();
            let image = egui::ColorImage::new([width as usize, height as usize], pixels);
            match &mut self.cpu_texture {
                Some(texture) => texture.set(image, egui::TextureOptions::NEAREST),
                None => {
                    self.cpu_texture =
                        Some(self.ui.egui.load_texture("picture", image, egui::TextureOptions::NEAREST))
                }
            }
            Ok(self.cpu_texture.as_ref().map(|t| t.id()))
        } else {
            if self.picture.as_ref().is_none_or(|p| p.size != (width, height)) {
                let picture = Picture::new(&device, (width, height));
                match self.picture_id {
                    Some(id) => self.painter.update_egui_texture_from_wgpu_texture(
                        &device,
                        &picture.target,
                        wgpu::FilterMode::Nearest,
                        id,
                    ),
                    None => {
                        self.picture_id = Some(self.painter.register_native_texture(
                            &device,
                            &picture.target,
                            wgpu::FilterMode::Nearest,
                        ))
                    }
                }
                self.picture = Some(picture);
                self.prepared = None;
            }
            if view.changed || self.prepared.is_none() {
                // The old copy goes before the new one is made.
                self.prepared = None;
                self.prepared = Some(self.gpu.prepare(display).map_err(|e| e.to_string())?);
            }
            let (Some(prepared), Some(picture)) = (&self.prepared, &self.picture) else { return Ok(None) };
            self.gpu.update_frame(prepared, display);
            let (target, format) = if display.output.srgb {
                (&picture.encoded, PICTURE_FORMAT.add_srgb_suffix())
            } else {
                (&picture.target, PICTURE_FORMAT)
            };
            self.gpu.encode(prepared, encoder, target, &picture.depth, format);
            Ok(self.picture_id)
        }
    }

    /// Uploads egui's textures and shapes and presents the frame, the picture's commands in
    /// `encoder` first: `false` where the surface was lost (reconfigured for the next frame).
    fn paint(
        &mut self,
        output: egui::FullOutput,
        display: &Scene,
        mut encoder: wgpu::CommandEncoder,
    ) -> Result<bool, String> {
        let device = self.gpu.context().device.clone();
        let queue = self.gpu.context().queue.clone();
        let ppp = output.pixels_per_point;
        let primitives = self.ui.egui.tessellate(output.shapes, ppp);
        let mut textures = output.textures_delta;
        for (id, deltas) in &textures.set {
            for delta in deltas {
                self.painter.update_texture(&device, &queue, *id, delta);
            }
        }
        for id in &textures.free {
            self.painter.free_texture(id);
        }
        // Applied: what egui asked is done (a texture freed here is no longer drawn).
        textures.clear();
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point: ppp,
        };
        let commands = self.painter.update_buffers(&device, &queue, &mut encoder, &primitives, &screen);
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            _ => {
                self.surface.configure(&device, &self.config);
                return Ok(false);
            }
        };
        let target = frame.texture.create_view(&Default::default());
        {
            let background = display.output.background.as_dvec3();
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("panel"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: background.x,
                            g: background.y,
                            b: background.z,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.painter.render(&mut pass.forget_lifetime(), &primitives, &screen);
        }
        queue.submit(commands.into_iter().chain([encoder.finish()]));
        queue.present(frame);
        Ok(true)
    }

    /// Where the panel's named widgets are (pixels), as the last frame laid them out.
    pub(super) fn layout(&self) -> &Layout {
        &self.ui.layout
    }

    /// Gives `event` to the panel first (see [`PanelUi::handle_event`]).
    pub(super) fn handle_event(&mut self, event: &winit::event::WindowEvent, shown: bool) -> (bool, bool) {
        self.ui.handle_event(event, shown)
    }

    /// Fits the surface to a window of `width × height` pixels.
    pub(super) fn resize(&mut self, width: u32, height: u32) {
        self.config.width = width.max(1);
        self.config.height = height.max(1);
        self.surface.configure(&self.gpu.context().device, &self.config);
    }

    /// The backend's name for the title and the panel.
    pub(super) fn backend(&self) -> String {
        if self.use_cpu {
            "CPU".into()
        } else {
            self.gpu.context().describe()
        }
    }
}

impl SoftwareWindow {
    /// The window drawn on the CPU: softbuffer on `window`.
    pub(super) fn open(window: &Arc<Window>, event_loop: &ActiveEventLoop) -> Result<SoftwareWindow, String> {
        let context = softbuffer::Context::new(window.clone()).map_err(|e| e.to_string())?;
        let surface = softbuffer::Surface::new(&context, window.clone()).map_err(|e| e.to_string())?;
        Ok(SoftwareWindow {
            surface,
            renderer: shading_cpu::Renderer::new(),
            image: shading_cpu::Rgba8Framebuffer::default(),
            ui: PanelUi::new(window, event_loop, None),
            raster: UiRasterizer::default(),
            times: FrameTimes::default(),
        })
    }

    /// One frame: the picture of `display` by the CPU renderer (8-bit, as the window shows
    /// it), the panel laid out by egui and rasterized over it, the whole presented. Returns
    /// the panel's actions.
    pub(super) fn frame(
        &mut self,
        view: &mut View,
        display: &Scene,
        status: &Status,
        picture_size: &mut (u32, u32),
    ) -> Result<Option<panel::Actions>, String> {
        let start = Instant::now();
        self.renderer.render_rgba8_into(display, &mut self.image).map_err(|e| e.to_string())?;
        view.changed = false;
        let drawn = Instant::now();
        let mut use_cpu = true;
        let (actions, output) = self.ui.run(view, (display, None), (status, &mut use_cpu), picture_size);
        let size = self.ui.window.inner_size();
        let (Some(width), Some(height)) = (NonZeroU32::new(size.width), NonZeroU32::new(size.height)) else {
            return Ok(Some(actions));
        };
        self.surface.resize(width, height).map_err(|e| e.to_string())?;
        let mut buffer = self.surface.buffer_mut().map_err(|e| e.to_string())?;
        let (w, h) = (width.get() as usize, height.get() as usize);
        let [r, g, b] = display_pixel(display.output.background, false).map(u32::from);
        buffer.fill((r << 16) | (g << 8) | b);
        // The picture at the top left, as egui lays it out.
        let (pw, ph) = (self.image.width() as usize, self.image.height() as usize);
        for (y, row) in self.image.pixels().chunks_exact(pw.max(1)).take(h.min(ph)).enumerate() {
            for (out, &[r, g, b, _]) in buffer[y * w..y * w + w.min(pw)].iter_mut().zip(row) {
                *out = (u32::from(r) << 16) | (u32::from(g) << 8) | u32::from(b);
            }
        }
        let ppp = output.pixels_per_point;
        let primitives = self.ui.egui.tessellate(output.shapes, ppp);
        self.raster.update(&output.textures_delta);
        self.raster.paint(&primitives, ppp, &mut Target { pixels: &mut buffer, width: w, height: h });
        self.raster.free(output.textures_delta);
        let painted = Instant::now();
        buffer.present().map_err(|e| e.to_string())?;
        self.times =
            FrameTimes { picture: drawn - start, panel: painted - drawn, present: painted.elapsed() };
        Ok(Some(actions))
    }

    /// How long until egui wants another frame without input (`None`: never).
    pub(super) fn repaint(&self) -> Option<Duration> {
        self.ui.repaint
    }

    /// Where the panel's named widgets are (pixels), as the last frame laid them out.
    pub(super) fn layout(&self) -> &Layout {
        &self.ui.layout
    }

    /// Gives `event` to the panel first (see [`PanelUi::handle_event`]).
    pub(super) fn handle_event(&mut self, event: &winit::event::WindowEvent, shown: bool) -> (bool, bool) {
        self.ui.handle_event(event, shown)
    }
}

/// What draws into the window.
pub(super) enum Presenter {
    /// The window with the panel.
    Panel(Box<PanelWindow>),
    /// The window drawn on the CPU.
    Software(Box<SoftwareWindow>),
}

impl Presenter {
    /// `scene` rendered as the window shows it, at the scene's size (for a screenshot).
    pub(super) fn render(&mut self, scene: &Scene) -> Result<Framebuffer, String> {
        Ok(match self {
            Presenter::Panel(p) if !p.use_cpu => {
                // The window's copy of the scene goes first: one copy at a time.
                p.prepared = None;
                let prepared = p.gpu.prepare(scene).map_err(|e| e.to_string())?;
                p.gpu.draw(&prepared).map_err(|e| e.to_string())?
            }
            // The window's own renderer: its buffers are reused, not doubled (a scene of
            // 100,000 objects would otherwise hold two renderers' worth at once).
            Presenter::Panel(p) => p.cpu.render(scene).map_err(|e| e.to_string())?,
            Presenter::Software(p) => p.renderer.render(scene).map_err(|e| e.to_string())?,
        })
    }

    /// Where the last frame's time went.
    pub(super) fn times(&self) -> FrameTimes {
        match self {
            Presenter::Panel(p) => p.times,
            Presenter::Software(p) => p.times,
        }
    }

    /// Where the panel's named widgets are.
    pub(super) fn layout(&self) -> &Layout {
        match self {
            Presenter::Panel(p) => p.layout(),
            Presenter::Software(p) => p.layout(),
        }
    }

    /// Gives `event` to the panel first: whether it took it, and whether the user is typing.
    pub(super) fn handle_event(&mut self, event: &winit::event::WindowEvent, shown: bool) -> (bool, bool) {
        match self {
            Presenter::Panel(p) => p.handle_event(event, shown),
            Presenter::Software(p) => p.handle_event(event, shown),
        }
    }

    /// How long until egui wants another frame without input (`None`: never).
    pub(super) fn repaint(&self) -> Option<Duration> {
        match self {
            Presenter::Panel(p) => p.repaint(),
            Presenter::Software(p) => p.repaint(),
        }
    }

    /// The renderer's name, for the title and the panel.
    pub(super) fn backend(&self) -> String {
        match self {
            Presenter::Panel(p) => p.backend(),
            Presenter::Software(_) => "CPU".into(),
        }
    }
}

fn depth_view(device: &wgpu::Device, width: u32, height: u32) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("picture depth"),
            size: wgpu::Extent3d { width: width.max(1), height: height.max(1), depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: shading_gpu::DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default())
}
