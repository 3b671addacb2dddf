//! An interactive viewer with the lesson's keys, opening as the lesson's `ex_lighting.py` does
//! (the red cube, flat, axes shown, filled): 1–5 pick the cube (or an object of a loaded
//! scene), Q/W/E flat/Gouraud/Phong, left and right arrows orbit the camera about the up axis
//! at 2 radians a second while held (up and down tilt it, an addition), space toggles
//! wireframe, left Ctrl the (unlit) axes, Escape quits. The title shows the model and the
//! frame time. Additions: R adaptive shading, T the terms shown (all, ambient, diffuse,
//! specular only), S a screenshot, H the keys on standard output;
//! the mouse: left drag orbits, right drag (or shift + left) pans, the wheel zooms; a scene or
//! model file (`.obj`, `.gltf`, `.glb`) dropped onto the window opens; the window resizes.
//!
//! `viewer [SCENE.toml] [--backend gpu|cpu] [--frames N --screenshot FILE]`: the GPU renderer
//! (wgpu) draws into the window; without an adapter, or with `--backend cpu`, the CPU renderer
//! draws and softbuffer presents. With `--frames N` it renders N frames, saves the last one to
//! `--screenshot` and exits (for tests). Frames are throttled to the monitor's refresh rate.

use std::num::NonZeroU32;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::lesson::Backend;
use crate::{write_image, Failure};
use clap::Parser;
use glam::Quat;
use scene::Choice;
use scene::{Scene, Shading};
use shading_cpu::{Framebuffer, ImageFormat};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

/// Views a scene (default: the lesson's five cubes) with the lesson's keys.
#[derive(Parser, Debug)]
#[command(about)]
pub struct Arguments {
    /// A scene file, or a model file (framed and lit); keys 1–5 then show its objects one at a
    /// time (0 shows all).
    scene: Option<PathBuf>,
    /// Which renderer draws the window (the CPU one is also the fallback without an adapter).
    #[arg(long, value_enum, default_value = "gpu")]
    backend: Backend,
    /// Render this many frames, then save the last (see --screenshot) and exit.
    #[arg(long)]
    frames: Option<u64>,
    /// Where --frames saves the last frame (PNG).
    #[arg(long)]
    screenshot: Option<PathBuf>,
}

/// What the keys and the mouse change.
struct View {
    scenes: Vec<(String, Scene)>,
    current: usize,
    shading: Shading,
    wireframe: bool,
    axes: bool,
    /// Orbit: rotation about the up axis and elevation, radians.
    azimuth: f32,
    elevation: f32,
    /// Arrow keys held: left, right, up, down.
    turning: [bool; 4],
    /// The wheel's zoom: the eye's distance to the target, times this.
    zoom: f32,
    /// Panning: the target moved along the view's right and up, in units of the distance.
    pan: glam::Vec2,
    /// A drag in progress: whether it pans (right button, or shift), and the last cursor
    /// position.
    drag: Option<(bool, (f64, f64))>,
    /// The cursor's position, and whether shift is held.
    cursor: (f64, f64),
    shift: bool,
    /// Term isolation: every term, or only the ambient, diffuse or specular one (T cycles).
    term: Term,
}

/// Which terms of the equation are shown: setting the other coefficients (`Ka`, `Kd`, `Ks`) of
/// every material to zero isolates one exactly, since the terms add.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Term {
    All,
    Ambient,
    Diffuse,
    Specular,
}

impl Term {
    fn next(self) -> Term {
        match self {
            Term::All => Term::Ambient,
            Term::Ambient => Term::Diffuse,
            Term::Diffuse => Term::Specular,
            Term::Specular => Term::All,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Term::All => "",
            Term::Ambient => " — ambient only",
            Term::Diffuse => " — diffuse only",
            Term::Specular => " — specular only",
        }
    }

    /// `material` showing only this term.
    fn isolate(self, material: &mut lighting_math::Material) {
        let zero = glam::Vec3::ZERO;
        match self {
            Term::All => {}
            Term::Ambient => (material.kd, material.ks) = (zero, zero),
            Term::Diffuse => (material.ka, material.ks) = (zero, zero),
            Term::Specular => (material.ka, material.kd) = (zero, zero),
        }
    }
}

/// Radians the camera orbits per pixel dragged.
const DRAG_SPEED: f32 = 0.01;

/// The keys, as `H` prints them.
const KEY_HELP: &str = "keys: 1-5 pick the cube (or object), 0 all; Q/W/E/R flat/Gouraud/Phong/adaptive;
      arrows orbit; space wireframe; left Ctrl axes; T cycles the terms shown (all, ambient,
      diffuse, specular); S screenshot; H this help; Escape quits
mouse: left drag orbits, right drag (or shift + left) pans, the wheel zooms;
       drop a scene or model file onto the window to open it";

/// How fast the arrows orbit, radians a second: the lesson's `camera_theta ± 2·dt`.
const ORBIT_SPEED: f32 = 2.0;

/// The arrow keys, in the order of [`View::turning`].
const ARROWS: [KeyCode; 4] = [KeyCode::ArrowLeft, KeyCode::ArrowRight, KeyCode::ArrowUp, KeyCode::ArrowDown];

impl View {
    /// The lesson's initial state: the first scene (the red cube), flat, axes shown, filled;
    /// a scene file keeps its own shading model.
    fn new(scenes: Vec<(String, Scene)>, from_file: bool) -> Self {
        let shading = if from_file { scenes[0].1.shading } else { Shading::Flat };
        Self {
            shading,
            scenes,
            current: 0,
            wireframe: false,
            axes: true,
            azimuth: 0.0,
            elevation: 0.0,
            turning: [false; 4],
            zoom: 1.0,
            pan: glam::Vec2::ZERO,
            drag: None,
            cursor: (0.0, 0.0),
            shift: false,
            term: Term::All,
        }
    }

    /// A mouse button pressed or released at the cursor: left orbits, right (or shift + left)
    /// pans while held.
    fn button(&mut self, button: winit::event::MouseButton, pressed: bool) {
        use winit::event::MouseButton;
        let pans = match button {
            MouseButton::Left => self.shift,
            MouseButton::Right => true,
            _ => return,
        };
        self.drag = pressed.then_some((pans, self.cursor));
    }

    /// The cursor moved to `position` in a window `height` pixels tall; returns whether the
    /// view changed.
    fn moved(&mut self, position: (f64, f64), height: u32) -> bool {
        self.cursor = position;
        let Some((pans, last)) = self.drag else { return false };
        let (dx, dy) = ((position.0 - last.0) as f32, (position.1 - last.1) as f32);
        if pans {
            let scale = 1.0 / height.max(1) as f32;
            self.pan += glam::Vec2::new(-dx, dy) * scale;
        } else {
            self.azimuth -= dx * DRAG_SPEED;
            self.elevation = (self.elevation + dy * DRAG_SPEED).clamp(-1.2, 1.2);
        }
        self.drag = Some((pans, position));
        true
    }

    /// The wheel turned `lines` (up, positive, zooms in).
    fn wheel(&mut self, lines: f32) {
        self.zoom = (self.zoom * 0.9f32.powf(lines)).clamp(0.02, 50.0);
    }

    fn scene(&self, width: u32, height: u32) -> Scene {
        let (_, base) = &self.scenes[self.current];
        let mut scene = base.clone();
        scene.shading = self.shading;
        scene.wireframe = self.wireframe;
        scene.output.width = width.max(1);
        scene.output.height = height.max(1);
        if !self.axes {
            scene.lines.clear();
        } else if scene.lines.is_empty() {
            scene.lines = scene::axes(axes_length(&scene));
        }
        for part in scene.objects.iter_mut().flat_map(|o| o.parts.iter_mut()) {
            self.term.isolate(&mut part.material);
        }
        let c = &mut scene.camera;
        let up = c.up.normalize_or_zero();
        let offset = c.eye - c.target;
        let right = offset.cross(up).normalize_or_zero();
        let rotated =
            Quat::from_axis_angle(up, self.azimuth) * (Quat::from_axis_angle(right, self.elevation) * offset);
        let offset = rotated * self.zoom;
        // Panning moves the target (and the eye with it) across the view.
        let forward = (-offset).normalize_or_zero();
        let across = forward.cross(up).normalize_or_zero();
        let upward = across.cross(forward);
        c.target += (across * self.pan.x + upward * self.pan.y) * offset.length();
        c.eye = c.target + offset;
        scene
    }

    fn title(&self, milliseconds: f64, backend: &str) -> String {
        let (name, _) = &self.scenes[self.current];
        format!(
            "ilumina — {name} — {} — {milliseconds:.1} ms — {backend}{}{}{}",
            self.shading.name(),
            self.term.name(),
            if self.wireframe { " — wireframe" } else { "" },
            if self.axes { " — axes" } else { "" }
        )
    }

    /// Turns the camera for the arrows held during `seconds`. The lesson's left arrow lowers
    /// its `θ` of the eye `(3 sin θ, 3 cos θ, 2)`: counter-clockwise about +z seen from above.
    fn advance(&mut self, seconds: f32) {
        let step = ORBIT_SPEED * seconds;
        let [left, right, up, down] = self.turning.map(|held| if held { step } else { 0.0 });
        self.azimuth += left - right;
        self.elevation = (self.elevation + up - down).clamp(-1.2, 1.2);
    }

    /// Records an arrow pressed or released; returns whether `code` is an arrow.
    fn hold(&mut self, code: KeyCode, pressed: bool) -> bool {
        match ARROWS.iter().position(|&a| a == code) {
            Some(i) => {
                self.turning[i] = pressed;
                true
            }
            None => false,
        }
    }

    /// Applies a key; returns whether the scene's geometry or pipelines changed.
    fn key(&mut self, code: KeyCode) -> bool {
        let pick = |k: usize| -> Option<usize> { Some(k) };
        let digit = match code {
            KeyCode::Digit0 => pick(0),
            KeyCode::Digit1 => pick(1),
            KeyCode::Digit2 => pick(2),
            KeyCode::Digit3 => pick(3),
            KeyCode::Digit4 => pick(4),
            KeyCode::Digit5 => pick(5),
            _ => None,
        };
        if let Some(k) = digit {
            // 1–5 pick (an object of) a scene; 0 goes back to the first (the whole scene).
            let index = if k == 0 { 0 } else { k.min(self.scenes.len()) - 1 };
            let changed = index != self.current;
            self.current = index;
            return changed;
        }
        match code {
            KeyCode::KeyQ => self.shading = Shading::Flat,
            KeyCode::KeyW => self.shading = Shading::Gouraud,
            KeyCode::KeyE => self.shading = Shading::Phong,
            KeyCode::KeyR => self.shading = Shading::Adaptive,
            KeyCode::KeyT => self.term = self.term.next(),
            KeyCode::KeyH => println!("{KEY_HELP}"),
            KeyCode::Space => self.wireframe = !self.wireframe,
            KeyCode::ControlLeft => self.axes = !self.axes,
            _ => return false,
        }
        true
    }
}

/// The length of axes for a scene without its own: twice the largest coordinate of its
/// objects' world bounds, at least the lesson's 4.
fn axes_length(scene: &Scene) -> f32 {
    let extent = scene
        .objects
        .iter()
        .flat_map(|o| [o.model.transform_point3(o.bounds.0), o.model.transform_point3(o.bounds.1)])
        .map(|p| p.abs().max_element())
        .fold(0.0f32, f32::max);
    (2.0 * extent).max(4.0)
}

/// The GPU path: a wgpu surface.
struct GpuWindow {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: shading_gpu::GpuRenderer,
    prepared: Option<shading_gpu::GpuScene>,
    depth: wgpu::TextureView,
}

/// The CPU path: softbuffer.
struct CpuWindow {
    surface: softbuffer::Surface<Arc<Window>, Arc<Window>>,
    renderer: shading_cpu::Renderer,
    image: Framebuffer,
}

impl GpuWindow {
    /// Draws `scene` into the surface (uploading it again where `rebuild`), and names the
    /// adapter; `None` where the surface was lost or outdated and is reconfigured for the
    /// next frame.
    fn present(&mut self, scene: &Scene, rebuild: bool) -> Result<Option<String>, String> {
        if rebuild || self.prepared.is_none() {
            self.prepared = Some(self.renderer.prepare(scene).map_err(|e| e.to_string())?);
        }
        let prepared = self.prepared.as_ref().ok_or("no scene")?;
        self.renderer.update_frame(prepared, scene);
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            _ => {
                self.surface.configure(&self.renderer.context().device, &self.config);
                return Ok(None);
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let device = self.renderer.context().device.clone();
        let mut encoder = device.create_command_encoder(&Default::default());
        self.renderer.encode(prepared, &mut encoder, &view, &self.depth, self.config.format);
        self.renderer.context().queue.submit([encoder.finish()]);
        self.renderer.context().queue.present(frame);
        Ok(Some(self.renderer.context().describe()))
    }
}

impl CpuWindow {
    /// Renders `scene` and copies it, quantized, into the window's buffer.
    fn present(&mut self, scene: &Scene) -> Result<String, String> {
        self.renderer.render_into(scene, &mut self.image);
        let (w, h) = (self.image.width(), self.image.height());
        if let (Some(nw), Some(nh)) = (NonZeroU32::new(w), NonZeroU32::new(h)) {
            self.surface.resize(nw, nh).map_err(|e| e.to_string())?;
            let mut buffer = self.surface.buffer_mut().map_err(|e| e.to_string())?;
            for (pixel, color) in buffer.iter_mut().zip(self.image.pixels()) {
                let [r, g, b] = color.to_array().map(|c| lighting_math::quantize_8bit(c) as u32);
                *pixel = (r << 16) | (g << 8) | b;
            }
            buffer.present().map_err(|e| e.to_string())?;
        }
        Ok("CPU".to_string())
    }
}

enum Presenter {
    Gpu(Box<GpuWindow>),
    Cpu(Box<CpuWindow>),
}

struct App {
    arguments: Arguments,
    view: View,
    window: Option<Arc<Window>>,
    presenter: Option<Presenter>,
    frames: u64,
    last_frame: Instant,
    /// When the camera last turned (the arrows turn it by elapsed time).
    last_turn: Instant,
    frame_time: Duration,
    failure: Option<Failure>,
}

fn depth_view(device: &wgpu::Device, width: u32, height: u32) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("window depth"),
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

impl App {
    fn open_gpu(&self, window: &Arc<Window>) -> Result<GpuWindow, String> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::VULKAN | wgpu::Backends::GL,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let surface = instance.create_surface(window.clone()).map_err(|e| e.to_string())?;
        let context =
            shading_gpu::GpuContext::with_instance(instance, Some(&surface)).map_err(|e| e.to_string())?;
        let size = window.inner_size();
        let capabilities = surface.get_capabilities(&context.adapter);
        // The lesson writes linear values: prefer a non-sRGB format.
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
        let depth = depth_view(&context.device, config.width, config.height);
        let renderer = shading_gpu::GpuRenderer::with_context(context);
        Ok(GpuWindow { surface, config, renderer, prepared: None, depth })
    }

    fn open_cpu(&self, window: &Arc<Window>) -> Result<CpuWindow, String> {
        let context = softbuffer::Context::new(window.clone()).map_err(|e| e.to_string())?;
        let surface = softbuffer::Surface::new(&context, window.clone()).map_err(|e| e.to_string())?;
        Ok(CpuWindow { surface, renderer: shading_cpu::Renderer::new(), image: Framebuffer::default() })
    }

    /// One frame: the camera turned by the time elapsed, the scene drawn by the presenter,
    /// the title updated, the screenshot taken after `--frames`, then the next frame asked for
    /// at the display's rate.
    fn redraw(&mut self, event_loop: &ActiveEventLoop, rebuild: bool) -> Result<(), String> {
        let Some(window) = self.window.clone() else { return Ok(()) };
        let now = Instant::now();
        self.view.advance(now.duration_since(self.last_turn).as_secs_f32().min(0.25));
        self.last_turn = now;
        let size = window.inner_size();
        let scene = self.view.scene(size.width, size.height);
        let start = Instant::now();
        let backend = match self.presenter.as_mut() {
            Some(Presenter::Gpu(gpu)) => gpu.present(&scene, rebuild)?,
            Some(Presenter::Cpu(cpu)) => Some(cpu.present(&scene)?),
            None => None,
        };
        // No frame this time (no presenter yet, or the surface was reconfigured).
        let Some(backend) = backend else { return Ok(()) };
        self.frame_time = start.elapsed();
        window.set_title(&self.view.title(self.frame_time.as_secs_f64() * 1e3, &backend));
        self.frames += 1;
        if self.arguments.frames.is_some_and(|limit| self.frames >= limit) {
            self.screenshot(&scene)?;
            event_loop.exit();
            return Ok(());
        }
        self.throttle(&window);
        window.request_redraw();
        Ok(())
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

    fn screenshot(&mut self, scene: &Scene) -> Result<(), String> {
        let Some(path) = self.arguments.screenshot.clone() else { return Ok(()) };
        self.save(scene, &path)
    }

    /// Renders `scene` as the window shows it and saves it to `path` (PNG).
    fn save(&mut self, scene: &Scene, path: &std::path::Path) -> Result<(), String> {
        let image = match self.presenter.as_mut() {
            Some(Presenter::Gpu(gpu)) => {
                let prepared = gpu.renderer.prepare(scene).map_err(|e| e.to_string())?;
                gpu.renderer.draw(&prepared).map_err(|e| e.to_string())?
            }
            Some(Presenter::Cpu(cpu)) => cpu.image.clone(),
            None => return Err("no window".into()),
        };
        write_image(&image, path, ImageFormat::Png, false).map_err(|f| f.message)?;
        println!("wrote {} after {} frames", path.display(), self.frames);
        Ok(())
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let (_, first) = &self.view.scenes[0];
        let attributes = Window::default_attributes()
            .with_title("ilumina")
            .with_inner_size(winit::dpi::PhysicalSize::new(first.output.width, first.output.height));
        let window = match event_loop.create_window(attributes) {
            Ok(w) => Arc::new(w),
            Err(e) => {
                self.failure = Some(Failure::other(format!("cannot open a window: {e}")));
                event_loop.exit();
                return;
            }
        };
        let presenter = match self.arguments.backend {
            Backend::Gpu => match self.open_gpu(&window) {
                Ok(gpu) => Ok(Presenter::Gpu(Box::new(gpu))),
                Err(e) => {
                    eprintln!("warning: GPU renderer unavailable ({e}); falling back to the CPU renderer");
                    self.open_cpu(&window).map(|c| Presenter::Cpu(Box::new(c)))
                }
            },
            Backend::Cpu => self.open_cpu(&window).map(|c| Presenter::Cpu(Box::new(c))),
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
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Resized(size) => {
                if let Some(Presenter::Gpu(gpu)) = self.presenter.as_mut() {
                    gpu.config.width = size.width.max(1);
                    gpu.config.height = size.height.max(1);
                    let device = &gpu.renderer.context().device;
                    gpu.surface.configure(device, &gpu.config);
                    gpu.depth = depth_view(device, gpu.config.width, gpu.config.height);
                    gpu.prepared = None;
                }
                Ok(())
            }
            WindowEvent::KeyboardInput {
                event: KeyEvent { physical_key: PhysicalKey::Code(code), state, .. },
                ..
            } => {
                let pressed = state == ElementState::Pressed;
                if self.view.hold(code, pressed) || !pressed {
                    return;
                }
                if code == KeyCode::Escape {
                    event_loop.exit();
                }
                if code == KeyCode::KeyS {
                    let size = self.window.as_ref().map(|w| w.inner_size()).unwrap_or_default();
                    let scene = self.view.scene(size.width, size.height);
                    let saved = self.arguments.screenshot.clone().unwrap_or_else(|| {
                        let seconds = std::time::SystemTime::now()
                            .duration_since(std::time::UNIX_EPOCH)
                            .map_or(0, |d| d.as_secs());
                        PathBuf::from(format!("ilumina-{seconds}.png"))
                    });
                    if let Err(e) = self.save(&scene, &saved) {
                        eprintln!("warning: cannot save the screenshot: {e}");
                    }
                }
                if self.view.key(code) {
                    if let Some(Presenter::Gpu(gpu)) = self.presenter.as_mut() {
                        gpu.prepared = None;
                    }
                }
                Ok(())
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop, false),
            WindowEvent::ModifiersChanged(modifiers) => {
                self.view.shift = modifiers.state().shift_key();
                Ok(())
            }
            WindowEvent::MouseInput { state, button, .. } => {
                self.view.button(button, state == ElementState::Pressed);
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                let height = self.window.as_ref().map_or(1, |w| w.inner_size().height);
                self.view.moved((position.x, position.y), height);
                Ok(())
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let lines = match delta {
                    winit::event::MouseScrollDelta::LineDelta(_, y) => y,
                    winit::event::MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.view.wheel(lines);
                Ok(())
            }
            WindowEvent::DroppedFile(path) => {
                match load(&path) {
                    Ok(list) => {
                        self.view = View::new(list, true);
                        if let Some(Presenter::Gpu(gpu)) = self.presenter.as_mut() {
                            gpu.prepared = None;
                        }
                    }
                    Err(e) => eprintln!("warning: cannot open the dropped file: {}", e.message),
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

fn scenes(arguments: &Arguments) -> Result<Vec<(String, Scene)>, Failure> {
    match &arguments.scene {
        None => Ok(crate::ex_lighting::scenes(crate::lesson::Style::Lesson)?
            .into_iter()
            .map(|(n, s)| (format!("{n} cube"), s))
            .collect()),
        Some(path) => load(path),
    }
}

/// A scene file, or a model file framed and lit (`scene::model`), with its objects one by one
/// (keys 1–5).
fn load(path: &std::path::Path) -> Result<Vec<(String, Scene)>, Failure> {
    let loaded = if scene::is_model_file(path) {
        scene::load_model(path).map(|m| m.scene)
    } else {
        scene::load_scene(path)
    };
    let scene = loaded.map_err(|e| Failure::bad_input(e.to_string()))?;
    let mut list = vec![("all objects".to_string(), scene.clone())];
    // 1–5 show one object each.
    for (i, object) in scene.objects.iter().enumerate().take(5) {
        let mut one = scene.clone();
        one.objects = vec![object.clone()];
        list.push((format!("object {} {}", i + 1, object.name), one));
    }
    if list.len() == 2 {
        list.truncate(1);
    }
    Ok(list)
}

/// Runs the viewer with the process's arguments.
pub fn main() -> std::process::ExitCode {
    execute(Arguments::parse())
}

/// Runs the viewer with parsed `arguments`.
pub fn execute(arguments: Arguments) -> std::process::ExitCode {
    let run = || -> Result<(), Failure> {
        let view = View::new(scenes(&arguments)?, arguments.scene.is_some());
        let event_loop = EventLoop::new().map_err(|e| Failure::other(format!("no display: {e}")))?;
        let mut app = App {
            arguments,
            view,
            window: None,
            presenter: None,
            frames: 0,
            last_frame: Instant::now(),
            last_turn: Instant::now(),
            frame_time: Duration::ZERO,
            failure: None,
        };
        event_loop.run_app(&mut app).map_err(|e| Failure::other(e.to_string()))?;
        app.failure.map_or(Ok(()), Err)
    };
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            std::process::ExitCode::from(f.code as u8)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view() -> View {
        let scenes = crate::ex_lighting::scenes(crate::lesson::Style::Lesson)
            .unwrap()
            .into_iter()
            .map(|(n, s)| (n.to_string(), s))
            .collect();
        View::new(scenes, false)
    }

    #[test]
    fn it_opens_as_the_lesson_does() {
        let v = view();
        let scene = v.scene(600, 600);
        assert_eq!(v.scenes[v.current].0, "red");
        assert_eq!(scene.shading, Shading::Flat);
        assert!(!scene.wireframe);
        assert_eq!(scene.lines, scene::axes(4.0));
    }

    #[test]
    fn the_lessons_keys() {
        let mut v = view();
        assert!(v.key(KeyCode::KeyQ));
        assert_eq!(v.shading, Shading::Flat);
        v.key(KeyCode::KeyW);
        assert_eq!(v.shading, Shading::Gouraud);
        v.key(KeyCode::KeyE);
        assert_eq!(v.shading, Shading::Phong);
        v.key(KeyCode::Digit5);
        assert_eq!(v.scenes[v.current].0, "rainbow");
        v.key(KeyCode::Digit2);
        assert_eq!(v.scenes[v.current].0, "green");
        v.key(KeyCode::Space);
        assert!(v.scene(10, 10).wireframe);
        // The lesson starts with its axes shown; left Ctrl hides them.
        assert_eq!(v.scene(10, 10).lines.len(), 3);
        v.key(KeyCode::ControlLeft);
        assert!(v.scene(10, 10).lines.is_empty());
        // The left arrow held for half a second: the lesson's θ − 2·0.5, the eye
        // (3 sin θ, 3 cos θ, 2) from θ = π/4 to π/4 − 1.
        let before = v.scene(10, 10).camera;
        assert!(v.hold(KeyCode::ArrowLeft, true));
        v.advance(0.5);
        assert!(v.hold(KeyCode::ArrowLeft, false));
        v.advance(0.5);
        let after = v.scene(10, 10).camera;
        let theta = std::f32::consts::FRAC_PI_4 - 1.0;
        let lesson = glam::Vec3::new(3.0 * theta.sin(), 3.0 * theta.cos(), 2.0);
        assert!((after.eye - lesson).length() < 1e-4, "{} vs {lesson}", after.eye);
        assert!(((before.eye - before.target).length() - (after.eye - after.target).length()).abs() < 1e-4);
        assert!(v.title(1.5, "CPU").contains("green — phong — 1.5 ms"), "{}", v.title(1.5, "CPU"));
        v.key(KeyCode::KeyR);
        assert_eq!(v.shading, Shading::Adaptive);
    }

    #[test]
    fn t_isolates_each_term_and_the_three_add_up_to_the_whole() {
        let mut v = view();
        v.key(KeyCode::KeyE);
        // The unlit axes are in every picture: hidden here.
        v.key(KeyCode::ControlLeft);
        let render = |v: &View| shading_cpu::render(&v.scene(48, 48));
        let whole = render(&v);
        let mut sum = vec![glam::Vec3::ZERO; 48 * 48];
        for term in ["ambient", "diffuse", "specular"] {
            v.key(KeyCode::KeyT);
            assert!(v.title(1.0, "CPU").contains(&format!("{term} only")));
            for (s, p) in sum.iter_mut().zip(render(&v).pixels()) {
                *s += *p;
            }
        }
        v.key(KeyCode::KeyT);
        assert_eq!(v.term, Term::All);
        // Where the cube is (not the background, counted three times), the terms add up.
        let background = v.scene(48, 48).output.background;
        for (s, w) in sum.iter().zip(whole.pixels()) {
            if (*w - background).abs().max_element() > 1e-6 {
                assert!((*s - *w).abs().max_element() < 1e-4, "{s} vs {w}");
            }
        }
    }

    #[test]
    fn the_mouse_orbits_pans_and_zooms() {
        use winit::event::MouseButton;
        let mut v = view();
        let start = v.scene(600, 600).camera;
        let distance = |c: &scene::Camera| (c.eye - c.target).length();
        // A drag without a button held changes nothing.
        assert!(!v.moved((100.0, 100.0), 600));
        // Left drag 100 pixels to the right: an orbit of 1 radian about the up axis, same distance.
        v.button(MouseButton::Left, true);
        assert!(v.moved((200.0, 100.0), 600));
        v.button(MouseButton::Left, false);
        let orbited = v.scene(600, 600).camera;
        assert!((v.azimuth + 1.0).abs() < 1e-6);
        assert!((distance(&orbited) - distance(&start)).abs() < 1e-4);
        assert_eq!(orbited.target, start.target);
        // Right drag: the target and the eye move together.
        v.button(MouseButton::Right, true);
        v.moved((260.0, 130.0), 600);
        v.button(MouseButton::Right, false);
        let panned = v.scene(600, 600).camera;
        assert!((panned.target - start.target).length() > 0.1);
        assert!(((panned.eye - panned.target) - (orbited.eye - orbited.target)).length() < 1e-4);
        // Shift + left drag pans too.
        v.shift = true;
        v.button(MouseButton::Left, true);
        assert_eq!(v.drag.map(|(pans, _)| pans), Some(true));
        v.button(MouseButton::Left, false);
        // Two lines of the wheel up: 0.81 of the distance.
        v.wheel(2.0);
        let zoomed = v.scene(600, 600).camera;
        assert!((distance(&zoomed) / distance(&start) - 0.81).abs() < 1e-4);
    }
}
