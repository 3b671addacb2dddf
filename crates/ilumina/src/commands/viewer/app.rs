//! The application: the window's events (keys, mouse, resizes, dropped files) turned into
//! changes of the view, and one frame drawn at a time.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use super::document::open;
use super::gizmos;
use super::panel::{self, Status, PANEL_WIDTH};
use super::present::{PanelWindow, PlainWindow, Presenter};
use super::view::{View, KEY_HELP};
use crate::lesson::Backend;
use crate::Failure;

/// What the command line asks of the viewer (see `Arguments`).
pub(super) struct Options {
    /// Which renderer draws the picture.
    pub backend: Backend,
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
        if let Some(Presenter::Plain(_)) = self.presenter {
            let size = window.inner_size();
            self.picture_size = (size.width.max(1), size.height.max(1));
        }
        let (width, height) = self.picture_size;
        let scene = self.view.scene(width, height);
        let mut display = scene.clone();
        if self.view.gizmos {
            display.lines.extend(gizmos::gizmos(&scene));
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
        if self.options.frames.is_some_and(|limit| self.frames >= limit) {
            if let Some(path) = self.options.screenshot.clone() {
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
        let (Some(path), Some(Presenter::Panel(p))) = (&self.options.layout, &self.presenter) else {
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
        let presenter = match PanelWindow::open(&window, event_loop, self.options.backend == Backend::Cpu) {
            Ok(p) => Ok(Presenter::Panel(Box::new(p))),
            Err(e) => {
                if self.options.backend == Backend::Gpu {
                    crate::complain(&format!(
                        "warning: GPU renderer unavailable ({}); falling back to the CPU renderer",
                        crate::bounded(&e.to_string())
                    ));
                }
                PlainWindow::open(&window).map(|c| Presenter::Plain(Box::new(c)))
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
        let (consumed, typing) = match self.presenter.as_mut() {
            Some(Presenter::Panel(p)) => p.handle_event(&event, self.view.panel),
            _ => (false, false),
        };
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Resized(size) => {
                if let Some(Presenter::Panel(p)) = self.presenter.as_mut() {
                    p.resize(size.width, size.height);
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
