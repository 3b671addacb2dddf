//! An interactive viewer that teaches: it opens as the lesson's `ex_lighting.py` does (the red
//! cube, flat, axes shown, filled) with the lesson's keys (1–5 pick the cube or an object of a
//! loaded scene, Q/W/E flat/Gouraud/Phong, the arrows orbit at 2 radians a second while held,
//! space wireframe, left Ctrl the unlit axes, Escape quits), and adds:
//!
//! - a side panel (egui) with every parameter of the equation live: per light its type,
//!   position or direction, La/Ld/Ls, attenuation and cone; per object Ka, Kd, Ks, α and its
//!   shading model; the shading and specular models, sRGB; the frame time; the renderer (GPU
//!   or CPU); buttons that save a screenshot or the scene as a scene file that `render`
//!   reproduces pixel for pixel. Each edit passes the scene loader's own checks; an invalid one
//!   is shown in red and the picture keeps the last valid values;
//! - the lights drawn as small gizmos (G), term isolation (T: ambient, diffuse or specular only),
//!   R adaptive shading, S a screenshot, H the keys on screen, Tab hides the panel;
//! - the mouse: left drag orbits, right drag (or shift + left) pans, the wheel zooms; a scene or
//!   model file (`.obj`, `.gltf`, `.glb`) dropped onto the window opens; the window resizes.
//!
//! `viewer [SCENE] [--backend gpu|cpu] [--no-panel] [--frames N --screenshot FILE]
//! [--save-scene FILE]`: the window is a wgpu surface; the GPU renderer draws the picture into a
//! texture, or the CPU renderer into an image, and egui shows it beside the panel. Without an
//! adapter the CPU renderer draws through softbuffer, without the panel. With `--frames N` it
//! renders N frames, saves the last one to `--screenshot` and exits (for tests). Frames are
//! throttled to the monitor's refresh rate.

mod panel;
mod view;

use std::num::NonZeroU32;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::lesson::Backend;
use crate::{write_atomically, write_image, Failure};
use clap::Parser;
use scene::Scene;
use shading_cpu::{Framebuffer, ImageFormat};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use panel::{Layout, Status, PANEL_WIDTH};
pub use view::{Document, Term, View, KEY_HELP};

/// Views a scene (default: the lesson's five cubes) with the lesson's keys and a panel of
/// every parameter of the lighting equation.
#[derive(Parser, Debug)]
#[command(about)]
pub struct Arguments {
    /// A scene file, or a model file (framed and lit); keys 1–5 then show its objects one at a
    /// time (0 shows all).
    scene: Option<PathBuf>,
    /// Which renderer draws the picture (the CPU one is also the fallback without an adapter).
    #[arg(long, value_enum, default_value = "gpu")]
    backend: Backend,
    /// Start with the panel hidden (Tab shows it).
    #[arg(long)]
    no_panel: bool,
    /// Render this many frames, then save the last (see --screenshot) and exit.
    #[arg(long)]
    frames: Option<u64>,
    /// Where screenshots go (PNG): S, the panel's button and --frames (default: a new
    /// ilumina-SECONDS.png in the working folder).
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Where the panel's "Save scene" writes the scene file (default: a new
    /// ilumina-SECONDS.toml in the working folder).
    #[arg(long)]
    save_scene: Option<PathBuf>,
    /// Writes where the panel's named widgets are (JSON, pixels) after each frame that moved
    /// them: for tests that click them.
    #[arg(long, hide = true)]
    layout: Option<PathBuf>,
}

/// The 3D picture as a texture egui shows: drawn through `target` (raw bytes) or `encoded`
/// (the sRGB transfer function applied by the hardware), sampled as raw bytes.
struct Picture {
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
struct PanelWindow {
    window: Arc<Window>,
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
    egui: egui::Context,
    state: egui_winit::State,
    painter: egui_wgpu::Renderer,
    layout: Layout,
}

/// The window without an adapter: the CPU renderer through softbuffer, no panel.
struct PlainWindow {
    surface: softbuffer::Surface<Arc<Window>, Arc<Window>>,
    renderer: shading_cpu::Renderer,
    image: Framebuffer,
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
    /// One frame: the picture of `scene` plus the gizmos (`display`) drawn at the picture's
    /// size, then the panel and the picture by egui. Returns the panel's actions, or `None`
    /// where the surface was lost and is reconfigured for the next frame.
    fn frame(
        &mut self,
        view: &mut View,
        display: &Scene,
        status: &Status,
        picture_size: &mut (u32, u32),
    ) -> Result<Option<panel::Actions>, String> {
        let device = self.gpu.context().device.clone();
        let queue = self.gpu.context().queue.clone();
        let mut encoder = device.create_command_encoder(&Default::default());
        let (width, height) = (display.output.width, display.output.height);
        if !self.use_cpu && (view.changed || self.prepared.is_none()) {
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
        let texture = if self.use_cpu {
            self.cpu.render_into(display, &mut self.cpu_image);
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
                        Some(self.egui.load_texture("picture", image, egui::TextureOptions::NEAREST))
                }
            }
            self.cpu_texture.as_ref().map(|t| t.id())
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
            self.gpu.encode(prepared, &mut encoder, target, &picture.depth, format);
            self.picture_id
        };
        view.changed = false;

        let input = self.state.take_egui_input(&self.window);
        self.layout.clear();
        let mut actions = panel::Actions::default();
        let mut area = None;
        let (use_cpu, layout) = (&mut self.use_cpu, &mut self.layout);
        let output = self.egui.run_ui(input, |ui| {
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
        self.state.handle_platform_output(&self.window, output.platform_output);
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
        let primitives = self.egui.tessellate(output.shapes, ppp);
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
                return Ok(None);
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
        Ok(Some(actions))
    }

    /// The backend's name for the title and the panel.
    fn backend(&self) -> String {
        if self.use_cpu {
            "CPU".into()
        } else {
            self.gpu.context().describe()
        }
    }
}

impl PlainWindow {
    /// Renders `scene` and copies it, quantized, into the window's buffer.
    fn present(&mut self, scene: &Scene) -> Result<(), String> {
        self.renderer.render_into(scene, &mut self.image);
        let (w, h) = (self.image.width(), self.image.height());
        if let (Some(nw), Some(nh)) = (NonZeroU32::new(w), NonZeroU32::new(h)) {
            self.surface.resize(nw, nh).map_err(|e| e.to_string())?;
            let mut buffer = self.surface.buffer_mut().map_err(|e| e.to_string())?;
            for (pixel, &color) in buffer.iter_mut().zip(self.image.pixels()) {
                let [r, g, b] = display_pixel(color, scene.output.srgb).map(u32::from);
                *pixel = (r << 16) | (g << 8) | b;
            }
            buffer.present().map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

enum Presenter {
    Panel(Box<PanelWindow>),
    Plain(Box<PlainWindow>),
}

struct App {
    arguments: Arguments,
    view: View,
    window: Option<Arc<Window>>,
    presenter: Option<Presenter>,
    /// The picture's size in pixels (the window less the panel).
    picture_size: (u32, u32),
    frames: u64,
    last_frame: Instant,
    /// When the camera last turned (the arrows turn it by elapsed time).
    last_turn: Instant,
    frame_time: Duration,
    /// What the panel says of the last save.
    message: String,
    /// The layout last written to `--layout`.
    written_layout: String,
    failure: Option<Failure>,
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

/// `path`, or where it exists, the first of `stem-1.ext`, `stem-2.ext`, … that does not: a
/// save never overwrites a file.
fn unused(path: PathBuf) -> PathBuf {
    if !path.exists() {
        return path;
    }
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let extension = path.extension().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    (1..)
        .map(|n| path.with_file_name(format!("{stem}-{n}.{extension}")))
        .find(|p| !p.exists())
        .unwrap_or(path)
}

/// `ilumina-SECONDS.EXTENSION` in the working folder, not yet taken.
fn default_name(extension: &str) -> PathBuf {
    let seconds =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    unused(PathBuf::from(format!("ilumina-{seconds}.{extension}")))
}

impl App {
    fn open_panel(&self, window: &Arc<Window>, event_loop: &ActiveEventLoop) -> Result<PanelWindow, String> {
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
        let egui = egui::Context::default();
        let state = egui_winit::State::new(
            egui.clone(),
            egui::ViewportId::ROOT,
            event_loop,
            Some(window.scale_factor() as f32),
            None,
            Some(context.device.limits().max_texture_dimension_2d as usize),
        );
        Ok(PanelWindow {
            window: window.clone(),
            surface,
            config,
            gpu: shading_gpu::GpuRenderer::with_context(context),
            prepared: None,
            picture: None,
            picture_id: None,
            cpu: shading_cpu::Renderer::new(),
            cpu_image: Framebuffer::default(),
            cpu_texture: None,
            use_cpu: self.arguments.backend == Backend::Cpu,
            egui,
            state,
            painter,
            layout: Layout::new(),
        })
    }

    fn open_plain(&self, window: &Arc<Window>) -> Result<PlainWindow, String> {
        let context = softbuffer::Context::new(window.clone()).map_err(|e| e.to_string())?;
        let surface = softbuffer::Surface::new(&context, window.clone()).map_err(|e| e.to_string())?;
        Ok(PlainWindow { surface, renderer: shading_cpu::Renderer::new(), image: Framebuffer::default() })
    }

    /// One frame: the camera turned by the time elapsed, the scene drawn, the panel's actions
    /// done, the title updated, the screenshot taken after `--frames`, then the next frame
    /// asked for at the display's rate.
    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), String> {
        let Some(window) = self.window.clone() else { return Ok(()) };
        let now = Instant::now();
        self.view.advance(now.duration_since(self.last_turn).as_secs_f32().min(0.25));
        self.last_turn = now;
        if let Some(Presenter::Plain(_)) = self.presenter {
            let size = window.inner_size();
            self.picture_size = (size.width.max(1), size.height.max(1));
        }
        let (width, height) = self.picture_size;
        let scene = self.view.scene(width, height);
        let mut display = scene.clone();
        if self.view.gizmos {
            display.lines.extend(view::gizmos(&scene));
        }
        let start = Instant::now();
        let status = Status {
            milliseconds: self.frame_time.as_secs_f64() * 1e3,
            backend: match &self.presenter {
                Some(Presenter::Panel(p)) => p.backend(),
                _ => "CPU".into(),
            },
            gpu_available: matches!(self.presenter, Some(Presenter::Panel(_))),
            message: self.message.clone(),
        };
        let actions = match self.presenter.as_mut() {
            Some(Presenter::Panel(p)) => {
                match p.frame(&mut self.view, &display, &status, &mut self.picture_size)? {
                    Some(actions) => actions,
                    None => return Ok(()),
                }
            }
            Some(Presenter::Plain(p)) => {
                p.present(&display)?;
                panel::Actions::default()
            }
            None => return Ok(()),
        };
        self.frame_time = start.elapsed();
        window.set_title(&self.view.title(self.frame_time.as_secs_f64() * 1e3, &status.backend));
        self.frames += 1;
        self.write_layout();
        if actions.screenshot {
            self.screenshot(&scene);
        }
        if actions.save_scene {
            self.save_scene(width, height);
        }
        if self.arguments.frames.is_some_and(|limit| self.frames >= limit) {
            if let Some(path) = self.arguments.screenshot.clone() {
                self.save(&scene, &path)?;
            }
            event_loop.exit();
            return Ok(());
        }
        self.throttle(&window);
        window.request_redraw();
        Ok(())
    }

    /// Writes the panel's layout to `--layout` where it changed (atomically: a reader never
    /// sees half of it).
    fn write_layout(&mut self) {
        let (Some(path), Some(Presenter::Panel(p))) = (&self.arguments.layout, &self.presenter) else {
            return;
        };
        let entries: Vec<String> = p
            .layout
            .iter()
            .map(|(name, r)| format!("{name:?}: [{}, {}, {}, {}]", r.min.x, r.min.y, r.max.x, r.max.y))
            .collect();
        let text = format!("{{{}}}\n", entries.join(", "));
        if text != self.written_layout {
            let partial = path.with_extension("partial");
            if std::fs::write(&partial, &text).and_then(|()| std::fs::rename(&partial, path)).is_ok() {
                self.written_layout = text;
            }
        }
    }

    /// Sleeps to the display's refresh (FIFO alone does not throttle under Xvfb).
    fn throttle(&mut self, window: &Window) {
        let refresh =
            window.current_monitor().and_then(|m| m.refresh_rate_millihertz()).unwrap_or(60_000).max(1000);
        let period = Duration::from_secs_f64(1000.0 / refresh as f64);
        let elapsed = self.last_frame.elapsed();
        if elapsed < period {
            std::thread::sleep(period - elapsed);
        }
        self.last_frame = Instant::now();
    }

    /// S or the panel's button: a screenshot where `--screenshot` says, else a new file.
    fn screenshot(&mut self, scene: &Scene) {
        let path = self.arguments.screenshot.clone().unwrap_or_else(|| default_name("png"));
        if let Err(e) = self.save(scene, &path) {
            self.message = format!("cannot save the screenshot: {e}");
            crate::complain(&format!("warning: {}", crate::bounded(&self.message)));
        }
    }

    /// Renders `scene` as the window shows it (without the gizmos) and saves it to `path` (PNG).
    fn save(&mut self, scene: &Scene, path: &Path) -> Result<(), String> {
        let image = match self.presenter.as_mut() {
            Some(Presenter::Panel(p)) if !p.use_cpu => {
                // The window's copy of the scene goes first: one copy at a time.
                p.prepared = None;
                let prepared = p.gpu.prepare(scene).map_err(|e| e.to_string())?;
                p.gpu.draw(&prepared).map_err(|e| e.to_string())?
            }
            // The window's own renderer: its buffers are reused, not doubled (a scene of
            // 100,000 objects would otherwise hold two renderers' worth at once).
            Some(Presenter::Panel(p)) => p.cpu.render(scene),
            Some(Presenter::Plain(p)) => p.renderer.render(scene),
            None => return Err("no window".into()),
        };
        write_image(&image, path, ImageFormat::Png, scene.output.srgb).map_err(|f| f.message)?;
        self.message = format!("wrote {}", path.display());
        let _ = crate::say(format_args!("wrote {} after {} frames", crate::shown_path(path), self.frames));
        Ok(())
    }

    /// The panel's "Save scene": the scene file of what the picture shows.
    fn save_scene(&mut self, width: u32, height: u32) {
        let path = match &self.arguments.save_scene {
            Some(path) => path.clone(),
            None => default_name("toml"),
        };
        let text = format!(
            "# Saved by ilumina's viewer: `render {}` draws the picture it showed.\n{}",
            path.display(),
            self.view.scene_file(width, height).to_toml()
        );
        let written = write_atomically(&path, |writer| {
            use std::io::Write;
            writer.write_all(text.as_bytes()).map_err(image::ImageError::IoError)
        });
        match written {
            Ok(()) => {
                self.message = format!("wrote {}", path.display());
                let _ = crate::say(format_args!("wrote the scene {}", crate::shown_path(&path)));
            }
            Err(e) => {
                self.message = format!("cannot save the scene: {}", e.message);
                crate::complain(&format!("warning: {}", crate::bounded(&self.message)));
            }
        }
    }

    /// A key pressed (not taken by the panel).
    fn key(&mut self, event_loop: &ActiveEventLoop, code: KeyCode) {
        match code {
            KeyCode::Escape => event_loop.exit(),
            KeyCode::KeyS => {
                let (width, height) = self.picture_size;
                let scene = self.view.scene(width, height);
                self.screenshot(&scene);
            }
            KeyCode::KeyH => {
                self.view.key(code);
                if matches!(self.presenter, Some(Presenter::Plain(_))) {
                    let _ = crate::say(KEY_HELP);
                }
            }
            _ => {
                self.view.key(code);
            }
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let output = &self.view.document().live.output;
        // The scene's size beside the panel; with the panel, at least 640 pixels tall so that
        // the panel has room.
        let (width, height, panel) = match self.view.panel {
            true => (output.width.max(400), output.height.max(640), PANEL_WIDTH as u32),
            false => (output.width, output.height, 0),
        };
        self.picture_size = (width, height);
        let attributes = Window::default_attributes()
            .with_title("ilumina")
            .with_inner_size(winit::dpi::PhysicalSize::new(width + panel, height));
        let window = match event_loop.create_window(attributes) {
            Ok(w) => Arc::new(w),
            Err(e) => {
                self.failure = Some(Failure::other(format!("cannot open a window: {e}")));
                event_loop.exit();
                return;
            }
        };
        let presenter = match self.open_panel(&window, event_loop) {
            Ok(p) => Ok(Presenter::Panel(Box::new(p))),
            Err(e) => {
                if self.arguments.backend == Backend::Gpu {
                    crate::complain(&format!(
                        "warning: GPU renderer unavailable ({}); falling back to the CPU renderer",
                        crate::bounded(&e.to_string())
                    ));
                }
                self.open_plain(&window).map(|c| Presenter::Plain(Box::new(c)))
            }
        };
        match presenter {
            Ok(p) => self.presenter = Some(p),
            Err(e) => {
                self.failure = Some(Failure::other(format!("cannot draw into the window: {e}")));
                event_loop.exit();
                return;
            }
        }
        window.request_redraw();
        self.window = Some(window);
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        // The panel sees every event first; what it takes (a click on a widget, typing into a
        // field) does not reach the view.
        // Keys go to the view unless the user is typing into one of the panel's fields.
        let (consumed, typing) = match (self.presenter.as_mut(), self.view.panel) {
            (Some(Presenter::Panel(p)), true) => {
                let consumed = p.state.on_window_event(&p.window, &event).consumed;
                (consumed, p.egui.text_edit_focused())
            }
            (Some(Presenter::Panel(p)), false) => {
                let _ = p.state.on_window_event(&p.window, &event);
                (false, false)
            }
            _ => (false, false),
        };
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Resized(size) => {
                if let Some(Presenter::Panel(p)) = self.presenter.as_mut() {
                    p.config.width = size.width.max(1);
                    p.config.height = size.height.max(1);
                    p.surface.configure(&p.gpu.context().device, &p.config);
                    let panel = if self.view.panel { PANEL_WIDTH as u32 } else { 0 };
                    self.picture_size = (size.width.saturating_sub(panel).max(1), size.height.max(1));
                }
                Ok(())
            }
            WindowEvent::KeyboardInput {
                event: KeyEvent { physical_key: PhysicalKey::Code(code), state, .. },
                ..
            } => {
                let pressed = state == ElementState::Pressed;
                if !self.view.hold(code, pressed && !typing) && pressed && !typing {
                    self.key(event_loop, code);
                }
                Ok(())
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::ModifiersChanged(modifiers) => {
                self.view.shift = modifiers.state().shift_key();
                Ok(())
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let pressed = state == ElementState::Pressed;
                // A release always ends the view's drag.
                if !pressed || !consumed {
                    self.view.button(button, pressed);
                }
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.view.moved((position.x, position.y), self.picture_size.1);
                Ok(())
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed => {
                let lines = match delta {
                    winit::event::MouseScrollDelta::LineDelta(_, y) => y,
                    winit::event::MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.view.wheel(lines);
                Ok(())
            }
            WindowEvent::DroppedFile(path) => {
                match open(&path) {
                    Ok(documents) => {
                        let panel = self.view.panel;
                        self.view = View::new(documents, true);
                        self.view.panel = panel;
                    }
                    Err(e) => {
                        self.message = format!("cannot open the dropped file: {}", e.message);
                        crate::complain(&format!("warning: {}", crate::bounded(&self.message)));
                    }
                }
                Ok(())
            }
            _ => Ok(()),
        };
        if let Err(e) = result {
            self.failure = Some(Failure::other(e));
            event_loop.exit();
        }
    }
}

/// The documents the viewer opens: the lesson's cubes, or the scene or model file at `path`.
fn open(path: &Path) -> Result<Vec<Document>, Failure> {
    Ok(vec![view::load(path)?])
}

/// Runs the viewer with the process's arguments.
pub fn main() -> std::process::ExitCode {
    match crate::parse_arguments::<Arguments>() {
        Ok(arguments) => execute(arguments),
        Err(code) => code,
    }
}

/// Runs the viewer with parsed `arguments`.
pub fn execute(arguments: Arguments) -> std::process::ExitCode {
    let run = || -> Result<(), Failure> {
        let documents = match &arguments.scene {
            None => view::lesson_documents()?,
            Some(path) => open(path)?,
        };
        let mut view = View::new(documents, arguments.scene.is_some());
        view.panel = !arguments.no_panel;
        let event_loop = EventLoop::new().map_err(|e| Failure::other(format!("no display: {e}")))?;
        let mut app = App {
            arguments,
            view,
            window: None,
            presenter: None,
            picture_size: (1, 1),
            frames: 0,
            last_frame: Instant::now(),
            last_turn: Instant::now(),
            frame_time: Duration::ZERO,
            message: String::new(),
            written_layout: String::new(),
            failure: None,
        };
        event_loop.run_app(&mut app).map_err(|e| Failure::other(e.to_string()))?;
        app.failure.map_or(Ok(()), Err)
    };
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(f) => f.report(),
    }
}
