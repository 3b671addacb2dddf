//! The application: the window's events (keys, mouse, resizes, dropped files) turned into
//! changes of the view, and one frame drawn at a time.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, StartCause, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use super::document::open;
use super::gizmos;
use super::panel::{Status, PANEL_WIDTH};
use super::present::{FrameTimes, PanelWindow, Presenter, SoftwareWindow};
use super::view::{View, KEY_HELP};
use crate::lesson::Backend;
use crate::Failure;

/// What the command line asks of the viewer (see `Arguments`).
pub(super) struct Options {
    /// Which renderer draws the picture; `None`: the fastest on the machine (the GPU one on a
    /// real GPU, else the CPU one, presented without a GPU round trip).
    pub backend: Option<Backend>,
    /// Sleep this long in every frame (tests: a slow frame must lose no input).
    pub slow_frame: Option<Duration>,
    /// Print the frame times and the camera at exit (as `--frames` does).
    pub report: bool,
    /// Render this many frames, save the last and exit.
    pub frames: Option<u64>,
    /// Where screenshots go.
    pub screenshot: Option<PathBuf>,
    /// Where "Save scene" writes.
    pub save_scene: Option<PathBuf>,
    /// Where the panel's layout is written (tests).
    pub layout: Option<PathBuf>,
}

/// The viewer: its options, the view, the window and what draws into it.
pub(super) struct App {
    /// What the command line asked.
    pub(super) options: Options,
    /// What is shown and how.
    pub(super) view: View,
    /// The window, once open.
    window: Option<Arc<Window>>,
    /// What draws into the window.
    pub(super) presenter: Option<Presenter>,
    /// The picture's size in pixels (the window less the panel).
    pub(super) picture_size: (u32, u32),
    /// Frames drawn so far.
    pub(super) frames: u64,
    /// When the last frame ended (for the throttle).
    last_frame: Instant,
    /// When the camera last turned (the arrows turn it by elapsed time).
    last_turn: Instant,
    /// How long the last frame took to draw.
    frame_time: Duration,
    /// Where the frames' time went, frame by frame (for `--frames`'s report).
    times: Vec<FrameTimes>,
    /// The left button's press on the picture, where it was (a release there is a click).
    press: Option<(f64, f64)>,
    /// The last pixel clicked, explained.
    probe: String,
    /// Where the cursor is, window pixels.
    cursor: (f64, f64),
    /// What the panel says of the last save.
    pub(super) message: String,
    /// The layout last written to `--layout`.
    written_layout: String,
    /// Why the viewer stopped, where it failed.
    pub(super) failure: Option<Failure>,
}

impl App {
    /// The viewer of `view`, before its window opens.
    pub(super) fn new(options: Options, view: View) -> App {
        App {
            options,
            view,
            window: None,
            presenter: None,
            picture_size: (1, 1),
            frames: 0,
            last_frame: Instant::now(),
            last_turn: Instant::now(),
            frame_time: Duration::ZERO,
            times: Vec::new(),
            press: None,
            cursor: (0.0, 0.0),
            probe: String::new(),
            message: String::new(),
            written_layout: String::new(),
            failure: None,
        }
    }

    /// One frame: the camera turned by the time elapsed, the scene drawn, the panel's actions
    /// done, the title updated, the screenshot taken after `--frames`, then the next frame
    /// asked for at the display's rate.
    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), String> {
        let Some(window) = self.window.clone() else { return Ok(()) };
        let now = Instant::now();
        self.view.advance(now.duration_since(self.last_turn).as_secs_f32().min(0.25));
        self.last_turn = now;
        let (width, height) = self.picture_size;
        let scene = self.view.scene(width, height);
        let mut display = scene.clone();
        if self.view.gizmos {
            display.lines.extend(gizmos::gizmos(&scene));
        }
        let start = Instant::now();
        let last = self.times.last().copied().unwrap_or_default();
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let status = Status {
            milliseconds: ms(self.frame_time),
            breakdown: [ms(last.picture), ms(last.panel), ms(last.present)],
            probe: self.probe.clone(),
            backend: self.presenter.as_ref().map_or_else(String::new, Presenter::backend),
            gpu_available: matches!(self.presenter, Some(Presenter::Panel(_))),
            message: self.message.clone(),
        };
        let size = &mut self.picture_size;
        let actions = match self.presenter.as_mut() {
            Some(Presenter::Panel(p)) => p.frame(&mut self.view, &display, &status, size)?,
            Some(Presenter::Software(p)) => p.frame(&mut self.view, &display, &status, size)?,
            None => return Ok(()),
        };
        let Some(actions) = actions else {
            window.request_redraw();
            return Ok(());
        };
        if let Some(slow) = self.options.slow_frame {
            std::thread::sleep(slow);
        }
        self.frame_time = start.elapsed();
        if let Some(presenter) = &self.presenter {
            self.times.push(presenter.times());
        }
        window.set_title(&self.view.title(self.frame_time.as_secs_f64() * 1e3, &status.backend));
        self.frames += 1;
        self.write_layout();
        if actions.screenshot {
            self.screenshot(&scene);
        }
        if actions.save_scene {
            self.save_scene(width, height);
        }
        if self.options.frames.is_some_and(|limit| self.frames >= limit) {
            if let Some(path) = self.options.screenshot.clone() {
                self.save(&scene, &path)?;
            }
            event_loop.exit();
            return Ok(());
        }
        // The next frame only while something moves, egui animates, or frames are counted:
        // an idle window draws nothing.
        let repaint = self.presenter.as_ref().and_then(Presenter::repaint);
        if self.options.frames.is_some() || self.view.moving() || repaint == Some(Duration::ZERO) {
            self.throttle(&window);
            window.request_redraw();
        } else if let Some(delay) = repaint.filter(|d| *d < Duration::from_secs(10)) {
            event_loop.set_control_flow(ControlFlow::WaitUntil(Instant::now() + delay));
        }
        Ok(())
    }

    /// A click on the picture at `(x, y)` (window pixels): the pixel explained, printed and
    /// shown on the panel.
    fn click(&mut self, (x, y): (f64, f64)) {
        let (width, height) = self.picture_size;
        let (px, py) = (x.max(0.0) as u32, y.max(0.0) as u32);
        if px >= width || py >= height {
            return;
        }
        let scene = self.view.scene(width, height);
        let drawn = self.presenter.as_mut().and_then(|p| p.render(&scene).ok());
        let drawn = drawn.map(|image| image.to_rgb8(scene.output.srgb));
        self.probe = match crate::probe::probe(&scene, px, py) {
            Some(probe) => probe.text(&scene, drawn.map(|d| d.get_pixel(px, py).0)),
            None => format!("pixel ({px}, {py}): the background\n"),
        };
        let _ = crate::say(self.probe.trim_end());
    }

    /// Writes the panel's layout to `--layout` where it changed (atomically: a reader never
    /// sees half of it).
    fn write_layout(&mut self) {
        let (Some(path), Some(p)) = (&self.options.layout, &self.presenter) else {
            return;
        };
        let entries: Vec<String> = p
            .layout()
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
                if !self.view.panel {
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
        event_loop.set_control_flow(ControlFlow::Wait);
        let presenter = match self.options.backend {
            // The CPU renderer, asked for: drawn without a GPU at all.
            Some(Backend::Cpu) => Err(None),
            backend => match PanelWindow::open(&window, event_loop, false) {
                // A CPU-emulated GPU draws slower than the CPU renderer, and presenting through
                // it costs more than the picture: unless the GPU is asked for, the CPU draws.
                Ok(p) if backend.is_none() && p.emulated() => Err(None),
                Ok(p) => Ok(Presenter::Panel(Box::new(p))),
                Err(e) => Err(Some(e)),
            },
        };
        let presenter = presenter.or_else(|error| {
            if let (Some(e), Some(Backend::Gpu)) = (error, self.options.backend) {
                crate::complain(&format!(
                    "warning: GPU renderer unavailable ({}); falling back to the CPU renderer",
                    crate::bounded(&e.to_string())
                ));
            }
            SoftwareWindow::open(&window, event_loop).map(|c| Presenter::Software(Box::new(c)))
        });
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
        let (consumed, typing) = match self.presenter.as_mut() {
            Some(p) => p.handle_event(&event, self.view.panel),
            None => (false, false),
        };
        // Input is applied as it arrives, whatever the frame rate; a frame is asked for where
        // it may change the picture or the panel.
        let redraw = match &event {
            WindowEvent::RedrawRequested => false,
            // The cursor over the picture changes nothing unless it drags.
            WindowEvent::CursorMoved { position, .. } => {
                self.view.drag.is_some() || position.x >= self.picture_size.0 as f64 || consumed
            }
            _ => true,
        };
        // Where the cursor is: over the picture (not the panel, nor the key window over it).
        let over_picture = {
            let (x, y) = self.cursor;
            x < self.picture_size.0 as f64 && y < self.picture_size.1 as f64 && !self.view.help
        };
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Resized(size) => {
                if let Some(Presenter::Panel(p)) = self.presenter.as_mut() {
                    p.resize(size.width, size.height);
                }
                let panel = if self.view.panel { PANEL_WIDTH as u32 } else { 0 };
                self.picture_size = (size.width.saturating_sub(panel).max(1), size.height.max(1));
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
                // A press over the picture is the view's, whatever egui knew of the cursor at
                // its last frame (it may be many events old); a release always ends a drag.
                if !pressed || over_picture || !consumed {
                    self.view.button(button, pressed);
                }
                if button == winit::event::MouseButton::Left {
                    match (pressed, self.press) {
                        (true, _) if over_picture => self.press = Some(self.cursor),
                        // A release where it was pressed is a click: that pixel explained.
                        (false, Some((x, y))) => {
                            let (cx, cy) = self.cursor;
                            if (cx - x).abs() + (cy - y).abs() < 3.0 && !self.view.shift {
                                self.click((cx, cy));
                            }
                            self.press = None;
                        }
                        _ => self.press = None,
                    }
                }
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = (position.x, position.y);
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
            return;
        }
        if redraw {
            if let Some(window) = &self.window {
                window.request_redraw();
            }
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        // `--frames` (and `--report`) say where the frames' time went and where the camera is.
        if self.options.frames.is_some() || self.options.report {
            let backend = self.presenter.as_ref().map_or_else(String::new, Presenter::backend);
            let _ = crate::say(breakdown(&self.times, &backend));
            let v = &self.view;
            let _ = crate::say(format_args!(
                "view azimuth={:.6} elevation={:.6} zoom={:.6}",
                v.azimuth, v.elevation, v.zoom
            ));
        }
    }

    fn new_events(&mut self, event_loop: &ActiveEventLoop, cause: StartCause) {
        // The time egui asked to be drawn again came.
        if let StartCause::ResumeTimeReached { .. } = cause {
            event_loop.set_control_flow(ControlFlow::Wait);
            if let Some(window) = &self.window {
                window.request_redraw();
            }
        }
    }
}

/// `frame_ms` of the frames drawn, and where their time went: the median of each part.
fn breakdown(times: &[FrameTimes], backend: &str) -> String {
    let median = |part: fn(&FrameTimes) -> Duration| {
        let mut ms: Vec<f64> = times.iter().map(|t| part(t).as_secs_f64() * 1e3).collect();
        ms.sort_by(f64::total_cmp);
        ms.get(ms.len() / 2).copied().unwrap_or(0.0)
    };
    format!(
        "frame_ms median={:.3} picture={:.3} panel={:.3} present={:.3} frames={} renderer={backend}",
        median(FrameTimes::total),
        median(|t| t.picture),
        median(|t| t.panel),
        median(|t| t.present),
        times.len()
    )
}
