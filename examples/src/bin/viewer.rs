//! An interactive viewer with the lesson's keys: 1–5 pick the cube (or an object of a loaded
//! scene), Q/W/E flat/Gouraud/Phong, arrows orbit the camera, space toggles wireframe, left
//! Ctrl toggles the (unlit) axes. The title shows the model and the frame time.
//!
//! `viewer [SCENE.toml] [--backend gpu|cpu] [--frames N --screenshot FILE]`: the GPU renderer
//! (wgpu) draws into the window; without an adapter, or with `--backend cpu`, the CPU renderer
//! draws and softbuffer presents. With `--frames N` it renders N frames, saves the last one to
//! `--screenshot` and exits (for tests). Frames are throttled to the monitor's refresh rate.

use std::num::NonZeroU32;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use clap::Parser;
use examples::lesson::Backend;
use examples::{write_image, Failure};
use glam::Quat;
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
struct Arguments {
    /// A scene file; keys 1–5 then show its objects one at a time (0 shows all).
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

/// What the keys change.
struct View {
    scenes: Vec<(String, Scene)>,
    current: usize,
    shading: Shading,
    wireframe: bool,
    axes: bool,
    /// Orbit: rotation about the up axis and elevation, radians.
    azimuth: f32,
    elevation: f32,
}

impl View {
    fn scene(&self, width: u32, height: u32) -> Scene {
        let (_, base) = &self.scenes[self.current];
        let mut scene = base.clone();
        scene.shading = self.shading;
        scene.wireframe = self.wireframe;
        scene.output.width = width.max(1);
        scene.output.height = height.max(1);
        if self.axes {
            scene.lines = scene::axes(1.5);
        }
        let c = &mut scene.camera;
        let up = c.up.normalize_or_zero();
        let offset = c.eye - c.target;
        let right = offset.cross(up).normalize_or_zero();
        let rotated =
            Quat::from_axis_angle(up, self.azimuth) * (Quat::from_axis_angle(right, self.elevation) * offset);
        c.eye = c.target + rotated;
        scene
    }

    fn title(&self, milliseconds: f64, backend: &str) -> String {
        let (name, _) = &self.scenes[self.current];
        format!(
            "ilumina — {name} — {} — {milliseconds:.1} ms — {backend}{}{}",
            self.shading.name(),
            if self.wireframe { " — wireframe" } else { "" },
            if self.axes { " — axes" } else { "" }
        )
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
            KeyCode::Space => self.wireframe = !self.wireframe,
            KeyCode::ControlLeft => self.axes = !self.axes,
            KeyCode::ArrowLeft => {
                self.azimuth -= 0.1;
                return false;
            }
            KeyCode::ArrowRight => {
                self.azimuth += 0.1;
                return false;
            }
            KeyCode::ArrowUp => {
                self.elevation = (self.elevation + 0.1).min(1.2);
                return false;
            }
            KeyCode::ArrowDown => {
                self.elevation = (self.elevation - 0.1).max(-1.2);
                return false;
            }
            _ => return false,
        }
        true
    }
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

    fn redraw(&mut self, event_loop: &ActiveEventLoop, rebuild: bool) -> Result<(), String> {
        let Some(window) = self.window.clone() else { return Ok(()) };
        let size = window.inner_size();
        let scene = self.view.scene(size.width, size.height);
        let start = Instant::now();
        let backend = match self.presenter.as_mut() {
            Some(Presenter::Gpu(gpu)) => {
                if rebuild || gpu.prepared.is_none() {
                    gpu.prepared = Some(gpu.renderer.prepare(&scene).map_err(|e| e.to_string())?);
                }
                let prepared = gpu.prepared.as_ref().ok_or("no scene")?;
                gpu.renderer.update_frame(prepared, &scene);
                let frame = match gpu.surface.get_current_texture() {
                    wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
                    other => {
                        // Outdated or lost: reconfigure and try on the next frame.
                        gpu.surface.configure(&gpu.renderer.context().device, &gpu.config);
                        return Err(format!(
                            "surface texture unavailable ({:?}), reconfigured",
                            std::mem::discriminant(&other)
                        ))
                        .or(Ok(()));
                    }
                };
                let view = frame.texture.create_view(&Default::default());
                let device = gpu.renderer.context().device.clone();
                let mut encoder = device.create_command_encoder(&Default::default());
                gpu.renderer.encode(prepared, &mut encoder, &view, &gpu.depth, gpu.config.format);
                gpu.renderer.context().queue.submit([encoder.finish()]);
                gpu.renderer.context().queue.present(frame);
                gpu.renderer.context().describe()
            }
            Some(Presenter::Cpu(cpu)) => {
                cpu.renderer.render_into(&scene, &mut cpu.image);
                let (w, h) = (cpu.image.width, cpu.image.height);
                if let (Some(nw), Some(nh)) = (NonZeroU32::new(w), NonZeroU32::new(h)) {
                    cpu.surface.resize(nw, nh).map_err(|e| e.to_string())?;
                    let mut buffer = cpu.surface.buffer_mut().map_err(|e| e.to_string())?;
                    for (pixel, colour) in buffer.iter_mut().zip(&cpu.image.pixels) {
                        let [r, g, b] = colour.to_array().map(|c| lighting_math::quantize_8bit(c) as u32);
                        *pixel = (r << 16) | (g << 8) | b;
                    }
                    buffer.present().map_err(|e| e.to_string())?;
                }
                "CPU".to_string()
            }
            None => return Ok(()),
        };
        self.frame_time = start.elapsed();
        window.set_title(&self.view.title(self.frame_time.as_secs_f64() * 1e3, &backend));
        self.frames += 1;
        if let Some(limit) = self.arguments.frames {
            if self.frames >= limit {
                self.screenshot(&scene)?;
                event_loop.exit();
                return Ok(());
            }
        }
        // Throttle to the display's refresh (FIFO alone does not throttle under Xvfb).
        let refresh =
            window.current_monitor().and_then(|m| m.refresh_rate_millihertz()).unwrap_or(60_000).max(1000);
        let period = Duration::from_secs_f64(1000.0 / refresh as f64);
        let elapsed = self.last_frame.elapsed();
        if elapsed < period {
            std::thread::sleep(period - elapsed);
        }
        self.last_frame = Instant::now();
        window.request_redraw();
        Ok(())
    }

    fn screenshot(&mut self, scene: &Scene) -> Result<(), String> {
        let Some(path) = self.arguments.screenshot.clone() else { return Ok(()) };
        let image = match self.presenter.as_mut() {
            Some(Presenter::Gpu(gpu)) => {
                let prepared = gpu.renderer.prepare(scene).map_err(|e| e.to_string())?;
                gpu.renderer.draw(&prepared).map_err(|e| e.to_string())?
            }
            Some(Presenter::Cpu(cpu)) => cpu.image.clone(),
            None => return Err("no window".into()),
        };
        write_image(&image, &path, ImageFormat::Png, false).map_err(|f| f.message)?;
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
                event: KeyEvent { physical_key: PhysicalKey::Code(code), state: ElementState::Pressed, .. },
                ..
            } => {
                if code == KeyCode::Escape {
                    event_loop.exit();
                }
                if self.view.key(code) {
                    if let Some(Presenter::Gpu(gpu)) = self.presenter.as_mut() {
                        gpu.prepared = None;
                    }
                }
                Ok(())
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop, false),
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
        None => {
            Ok(examples::ex_lighting::scenes()?.into_iter().map(|(n, s)| (format!("{n} cube"), s)).collect())
        }
        Some(path) => {
            let scene = scene::load_scene(path).map_err(|e| Failure::bad_input(e.to_string()))?;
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
    }
}

fn main() -> std::process::ExitCode {
    let arguments = Arguments::parse();
    let run = || -> Result<(), Failure> {
        let list = scenes(&arguments)?;
        let view = View {
            shading: list[0].1.shading,
            scenes: list,
            current: 0,
            wireframe: false,
            axes: false,
            azimuth: 0.0,
            elevation: 0.0,
        };
        let event_loop = EventLoop::new().map_err(|e| Failure::other(format!("no display: {e}")))?;
        let mut app = App {
            arguments,
            view,
            window: None,
            presenter: None,
            frames: 0,
            last_frame: Instant::now(),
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
        let scenes =
            examples::ex_lighting::scenes().unwrap().into_iter().map(|(n, s)| (n.to_string(), s)).collect();
        View {
            scenes,
            current: 0,
            shading: Shading::Phong,
            wireframe: false,
            axes: false,
            azimuth: 0.0,
            elevation: 0.0,
        }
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
        v.key(KeyCode::ControlLeft);
        assert_eq!(v.scene(10, 10).lines.len(), 3);
        // Arrows orbit: the eye moves but keeps its distance to the target.
        let before = v.scene(10, 10).camera;
        assert!(!v.key(KeyCode::ArrowLeft));
        v.key(KeyCode::ArrowUp);
        let after = v.scene(10, 10).camera;
        assert!((before.eye - after.eye).length() > 0.1);
        assert!(((before.eye - before.target).length() - (after.eye - after.target).length()).abs() < 1e-4);
        assert!(v.title(1.5, "CPU").contains("green — phong — 1.5 ms"));
    }
}
