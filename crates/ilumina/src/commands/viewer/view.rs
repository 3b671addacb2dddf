//! What the viewer shows and what its keys, mouse and panel change: the open documents
//! (`document.rs`), the camera's orbit, the term shown and the view's switches; and the scene
//! file that reproduces the picture.

use glam::{Quat, Vec3};
use lighting_math::SpecularModel;
use scene::file::{CameraFile, MaterialFile, SceneFile};
use scene::{Choice, Scene, Shading};
use winit::keyboard::KeyCode;

use super::document::Document;
use super::gizmos::axes_length;

/// Which terms of the equation are shown: setting the other coefficients (`Ka`, `Kd`, `Ks`) of
/// every material to zero isolates one exactly, since the terms add.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Term {
    /// The whole equation.
    All,
    /// `Ka·La` only.
    Ambient,
    /// The diffuse term only.
    Diffuse,
    /// The specular term only.
    Specular,
}

impl Term {
    /// Every choice, in the order T cycles them.
    pub const EVERY: [Term; 4] = [Term::All, Term::Ambient, Term::Diffuse, Term::Specular];

    fn next(self) -> Term {
        match self {
            Term::All => Term::Ambient,
            Term::Ambient => Term::Diffuse,
            Term::Diffuse => Term::Specular,
            Term::Specular => Term::All,
        }
    }

    /// The panel's name for it.
    pub fn label(self) -> &'static str {
        match self {
            Term::All => "all",
            Term::Ambient => "ambient",
            Term::Diffuse => "diffuse",
            Term::Specular => "specular",
        }
    }

    fn suffix(self) -> &'static str {
        match self {
            Term::All => "",
            Term::Ambient => " — ambient only",
            Term::Diffuse => " — diffuse only",
            Term::Specular => " — specular only",
        }
    }

    /// The coefficients this term zeroes: `(Ka, Kd, Ks)`.
    fn zeroes(self) -> [bool; 3] {
        match self {
            Term::All => [false; 3],
            Term::Ambient => [false, true, true],
            Term::Diffuse => [true, false, true],
            Term::Specular => [true, true, false],
        }
    }

    /// `material` showing only this term (an isolated term shows no emission).
    fn isolate(self, material: &mut lighting_math::Material) {
        let [ka, kd, ks] = self.zeroes();
        if self != Term::All {
            material.emission = Vec3::ZERO;
        }
        for (zero, k) in [(ka, &mut material.ka), (kd, &mut material.kd), (ks, &mut material.ks)] {
            if zero {
                *k = Vec3::ZERO;
            }
        }
    }

    /// The same, as overrides of a scene file's material.
    fn isolate_file(self, material: &mut MaterialFile) {
        let [ka, kd, ks] = self.zeroes();
        if self != Term::All {
            material.emission = Some([0.0; 3]);
        }
        for (zero, k) in
            [(ka, &mut material.ambient), (kd, &mut material.diffuse), (ks, &mut material.specular)]
        {
            if zero {
                *k = Some([0.0; 3]);
            }
        }
    }
}

/// Radians the camera orbits per pixel dragged.
const DRAG_SPEED: f32 = 0.01;

/// How fast the arrows orbit, radians a second: the lesson's `camera_theta ± 2·dt`.
const ORBIT_SPEED: f32 = 2.0;

/// The arrow keys, in the order of [`View::turning`].
const ARROWS: [KeyCode; 4] = [KeyCode::ArrowLeft, KeyCode::ArrowRight, KeyCode::ArrowUp, KeyCode::ArrowDown];

/// The keys, as `H` shows them.
pub const KEY_HELP: &str = "1-5  pick the cube (or object), 0 all
Q W E R  flat, Gouraud, Phong, adaptive
arrows  orbit
space  wireframe
left Ctrl  axes
T  terms shown: all, ambient, diffuse, specular
G  light gizmos
S  screenshot
Tab  the panel
H  this help
Escape  quit
mouse: left drag orbits, right drag (or shift + left) pans, the wheel zooms
drop a scene or model file onto the window to open it";

/// What the keys, the mouse and the panel change.
pub struct View {
    /// The open documents: the lesson's five cubes, or one file.
    pub documents: Vec<Document>,
    /// The document shown.
    pub current: usize,
    /// The one object of a file shown alone (keys 1–5), or all.
    pub shown: Option<usize>,
    /// The shading model (the keys and the panel set it; objects with their own keep theirs).
    pub shading: Shading,
    /// The specular model.
    pub specular: SpecularModel,
    /// The local or the infinite viewer.
    pub viewer: lighting_math::Viewer,
    /// The sRGB transfer function on output.
    pub srgb: bool,
    /// Draw edges only.
    pub wireframe: bool,
    /// Draw the axes.
    pub axes: bool,
    /// Draw the lights as small gizmos (not part of the saved scene or the screenshot).
    pub gizmos: bool,
    /// Show the panel.
    pub panel: bool,
    /// Show the key help.
    pub help: bool,
    /// Term isolation: every term, or only the ambient, diffuse or specular one (T cycles).
    pub term: Term,
    /// Orbit: rotation about the up axis and elevation, radians.
    pub azimuth: f32,
    /// See `azimuth`.
    pub elevation: f32,
    /// Arrow keys held: left, right, up, down.
    turning: [bool; 4],
    /// The wheel's zoom: the eye's distance to the target, times this.
    pub zoom: f32,
    /// Panning: the target moved along the view's right and up, in units of the distance.
    pub pan: glam::Vec2,
    /// A drag in progress: whether it pans (right button, or shift), and the last cursor
    /// position.
    pub drag: Option<(bool, (f64, f64))>,
    /// The cursor's position, and whether shift is held.
    cursor: (f64, f64),
    /// Whether shift is held.
    pub shift: bool,
    /// Whether the scene changed in more than the camera since the last frame (the GPU
    /// renderer uploads it again).
    pub changed: bool,
}

impl View {
    /// The lesson's initial state: the first document (the red cube), flat, axes shown,
    /// filled; a scene file keeps its own shading model.
    pub fn new(documents: Vec<Document>, from_file: bool) -> Self {
        let first = &documents[0].live;
        let shading = if from_file { first.shading } else { Shading::Flat };
        Self {
            shading,
            specular: first.specular,
            viewer: first.viewer,
            srgb: first.output.srgb,
            wireframe: first.wireframe,
            axes: true,
            gizmos: true,
            panel: true,
            help: false,
            documents,
            current: 0,
            shown: None,
            azimuth: 0.0,
            elevation: 0.0,
            turning: [false; 4],
            zoom: 1.0,
            pan: glam::Vec2::ZERO,
            drag: None,
            cursor: (0.0, 0.0),
            shift: false,
            term: Term::All,
            changed: true,
        }
    }

    /// The document shown.
    pub fn document(&self) -> &Document {
        &self.documents[self.current]
    }

    /// The document shown, to edit.
    pub fn document_mut(&mut self) -> &mut Document {
        self.changed = true;
        &mut self.documents[self.current]
    }

    /// The name of what is shown.
    pub fn name(&self) -> String {
        let document = self.document();
        match self.shown {
            Some(i) => format!("object {} {}", i + 1, document.live.objects[i].name),
            None => document.name.clone(),
        }
    }

    /// A mouse button pressed or released at the cursor: left orbits, right (or shift + left)
    /// pans while held.
    pub fn button(&mut self, button: winit::event::MouseButton, pressed: bool) {
        use winit::event::MouseButton;
        let pans = match button {
            MouseButton::Left => self.shift,
            MouseButton::Right => true,
            _ => return,
        };
        self.drag = pressed.then_some((pans, self.cursor));
    }

    /// The cursor moved to `position` in a picture `height` pixels tall; returns whether the
    /// view changed.
    pub fn moved(&mut self, position: (f64, f64), height: u32) -> bool {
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
    pub fn wheel(&mut self, lines: f32) {
        self.zoom = (self.zoom * 0.9f32.powf(lines)).clamp(0.02, 50.0);
    }

    /// The camera after the orbit, pan and zoom.
    fn camera(&self, base: &scene::Camera) -> scene::Camera {
        let mut c = *base;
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
        c
    }

    /// The scene as shown, `width` × `height` pixels (without the gizmos).
    pub fn scene(&self, width: u32, height: u32) -> Scene {
        let base = &self.document().live;
        let mut scene = base.clone();
        if let Some(i) = self.shown {
            scene.objects = vec![base.objects[i].clone()];
        }
        scene.shading = self.shading;
        scene.specular = self.specular;
        scene.viewer = self.viewer;
        scene.output.srgb = self.srgb;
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
        scene.camera = self.camera(&base.camera);
        scene
    }

    /// The scene file that renders [`View::scene`] at `width` × `height`: the document's file
    /// with its paths made absolute, the view's switches, the camera as it is now, the objects
    /// shown, and the isolated term as material overrides.
    pub fn scene_file(&self, width: u32, height: u32) -> SceneFile {
        let document = self.document();
        let shown = self.scene(width, height);
        let mut file = document.file.anchored(&document.folder());
        if let Some(i) = self.shown {
            file.objects = vec![file.objects[i].clone()];
        }
        file.shading = Some(self.shading.name().to_string());
        file.specular = Some(self.specular.name().to_string());
        file.viewer = Some(self.viewer.name().to_string());
        file.wireframe = self.wireframe.then_some(true);
        file.axes = match (self.axes, file.axes) {
            (false, _) => None,
            (true, Some(length)) => Some(length),
            (true, None) => Some(short(axes_length(&shown))),
        };
        let output = file.output.get_or_insert_with(Default::default);
        output.width = Some(shown.output.width);
        output.height = Some(shown.output.height);
        output.srgb = self.srgb.then_some(true);
        let c = shown.camera;
        let vector = |v: Vec3| Some(v.to_array().map(short));
        file.camera = Some(CameraFile {
            eye: vector(c.eye),
            target: vector(c.target),
            up: vector(c.up),
            fov_y: Some(short(c.fov_y_degrees)),
            near: Some(short(c.near)),
            far: Some(short(c.far)),
        });
        if self.term != Term::All {
            for object in &mut file.objects {
                self.term.isolate_file(object.material.get_or_insert_with(Default::default));
            }
        }
        file
    }

    /// Turns the camera for the arrows held during `seconds`. The lesson's left arrow lowers
    /// its `θ` of the eye `(3 sin θ, 3 cos θ, 2)`: counter-clockwise about +z seen from above.
    pub fn advance(&mut self, seconds: f32) {
        let step = ORBIT_SPEED * seconds;
        let [left, right, up, down] = self.turning.map(|held| if held { step } else { 0.0 });
        self.azimuth += left - right;
        self.elevation = (self.elevation + up - down).clamp(-1.2, 1.2);
    }

    /// Whether the camera moves without input (an arrow held): frames are drawn until it stops.
    pub fn moving(&self) -> bool {
        self.turning.iter().any(|&held| held)
    }

    /// Records an arrow pressed or released; returns whether `code` is an arrow.
    pub fn hold(&mut self, code: KeyCode, pressed: bool) -> bool {
        match ARROWS.iter().position(|&a| a == code) {
            Some(i) => {
                self.turning[i] = pressed;
                true
            }
            None => false,
        }
    }

    /// Shows document `index` (the lesson's cubes share their lights: an edited light stays).
    pub fn pick(&mut self, index: usize) {
        if index != self.current {
            let lights = self.documents[self.current].file.lights.clone();
            self.current = index;
            let document = &mut self.documents[index];
            if document.file.lights.len() == lights.len() {
                document.file.lights = lights;
                document.refresh();
            }
            self.changed = true;
        }
    }

    /// Applies a key; returns whether it was one of the viewer's.
    pub fn key(&mut self, code: KeyCode) -> bool {
        let digit = match code {
            KeyCode::Digit0 => Some(0),
            KeyCode::Digit1 => Some(1),
            KeyCode::Digit2 => Some(2),
            KeyCode::Digit3 => Some(3),
            KeyCode::Digit4 => Some(4),
            KeyCode::Digit5 => Some(5),
            _ => None,
        };
        if let Some(k) = digit {
            if self.documents.len() > 1 {
                // The lesson: 1–5 pick a cube; 0 goes back to the first.
                self.pick(if k == 0 { 0 } else { k.min(self.documents.len()) - 1 });
            } else {
                // A file: 1–5 show one object alone (where it has several); 0 all of them.
                let count = self.document().live.objects.len();
                let shown = if k == 0 || count < 2 { None } else { Some(k.min(count) - 1) };
                self.changed |= shown != self.shown;
                self.shown = shown;
            }
            return true;
        }
        match code {
            KeyCode::KeyQ => self.shading = Shading::Flat,
            KeyCode::KeyW => self.shading = Shading::Gouraud,
            KeyCode::KeyE => self.shading = Shading::Phong,
            KeyCode::KeyR => self.shading = Shading::Adaptive,
            KeyCode::KeyT => self.term = self.term.next(),
            KeyCode::KeyG => self.gizmos = !self.gizmos,
            KeyCode::KeyH => self.help = !self.help,
            KeyCode::Tab => self.panel = !self.panel,
            KeyCode::Space => self.wireframe = !self.wireframe,
            KeyCode::ControlLeft => self.axes = !self.axes,
            _ => return false,
        }
        self.changed = true;
        true
    }

    /// The window's title.
    pub fn title(&self, milliseconds: f64, backend: &str) -> String {
        format!(
            "ilumina — {} — {} — {milliseconds:.1} ms — {backend}{}{}{}",
            self.name(),
            self.shading.name(),
            self.term.suffix(),
            if self.wireframe { " — wireframe" } else { "" },
            if self.axes { " — axes" } else { "" }
        )
    }
}

/// `x` as the f64 of its shortest decimal (`0.1`, not `0.10000000149011612`): the loader
/// narrows it back to the same f32.
fn short(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(x as f64)
}

#[cfg(test)]
mod tests {
    use super::super::document::lesson_documents;
    use super::*;

    fn view() -> View {
        View::new(lesson_documents().unwrap(), false)
    }

    #[test]
    fn it_opens_as_the_lesson_does() {
        let v = view();
        let scene = v.scene(600, 600);
        assert_eq!(v.name(), "red");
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
        assert_eq!(v.name(), "rainbow");
        v.key(KeyCode::Digit2);
        assert_eq!(v.name(), "green");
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
        let lesson = Vec3::new(3.0 * theta.sin(), 3.0 * theta.cos(), 2.0);
        assert!((after.eye - lesson).length() < 1e-4, "{} vs {lesson}", after.eye);
        assert!(((before.eye - before.target).length() - (after.eye - after.target).length()).abs() < 1e-4);
        assert!(v.title(1.5, "CPU").contains("green — phong — 1.5 ms"), "{}", v.title(1.5, "CPU"));
        v.key(KeyCode::KeyR);
        assert_eq!(v.shading, Shading::Adaptive);
        // H shows the keys on screen, Tab hides the panel, G the gizmos; each toggles.
        assert!(!v.help && v.panel && v.gizmos);
        v.key(KeyCode::KeyH);
        v.key(KeyCode::Tab);
        v.key(KeyCode::KeyG);
        assert!(v.help && !v.panel && !v.gizmos);
        v.key(KeyCode::KeyH);
        assert!(!v.help);
    }

    #[test]
    fn t_isolates_each_term_and_the_three_add_up_to_the_whole() {
        let mut v = view();
        v.key(KeyCode::KeyE);
        // The unlit axes are in every picture: hidden here.
        v.key(KeyCode::ControlLeft);
        let render = |v: &View| shading_cpu::render(&v.scene(48, 48)).unwrap();
        let whole = render(&v);
        let mut sum = vec![Vec3::ZERO; 48 * 48];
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

    /// Edits of every kind (a light moved and retyped, a material, a model, the switches, the
    /// camera, an isolated term): the saved file loads to exactly the scene shown.
    #[test]
    fn the_saved_scene_file_is_the_scene_shown() {
        use winit::event::MouseButton;
        let mut v = view();
        v.key(KeyCode::Digit4);
        v.key(KeyCode::KeyE);
        v.key(KeyCode::KeyT);
        v.key(KeyCode::KeyT);
        v.srgb = true;
        v.specular = SpecularModel::BlinnPhong;
        v.button(MouseButton::Left, true);
        v.moved((37.0, 11.0), 600);
        v.button(MouseButton::Left, false);
        v.wheel(1.5);
        let document = v.document_mut();
        document.file.lights[0].position = Some([1.25, -3.0, 4.5]);
        document.file.lights.push(scene::file::LightFile {
            kind: "spot".into(),
            color: None,
            position: Some([0.0, 0.0, 4.0]),
            direction: Some([0.0, 0.0, -1.0]),
            ambient: None,
            diffuse: Some([0.5, 0.25, 1.0]),
            specular: None,
            attenuation: None,
            cutoff: Some(25.0),
            inner: Some(17.5),
            exponent: Some(3.0),
        });
        document.file.objects[0].material.as_mut().unwrap().shininess = Some(7.5);
        document.file.objects[0].material.as_mut().unwrap().emission = Some([0.25, 0.0, 0.5]);
        document.file.objects[0].material.as_mut().unwrap().two_sided = Some(true);
        document.file.objects[0].shading = Some("gouraud".into());
        document.refresh();
        v.viewer = lighting_math::Viewer::Infinite;
        assert_eq!(v.document().error, None);
        assert_eq!(v.document().live.objects[0].parts[0].material.emission, Vec3::new(0.25, 0.0, 0.5));
        let shown = v.scene(97, 61);
        assert_eq!(shown.lights.len(), 2);
        let text = v.scene_file(97, 61).to_toml();
        let dir = std::env::temp_dir().join(format!("ilumina-view-save-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let saved = dir.join("saved.toml");
        std::fs::write(&saved, &text).unwrap();
        let mut loaded = scene::load_scene(&saved).unwrap();
        let mut expected = shown.clone();
        (loaded.inputs, expected.inputs, loaded.source, expected.source) = (vec![], vec![], None, None);
        assert_eq!(loaded, expected, "{text}");
        // The viewer model and two-sidedness are saved (the isolated term shows no emission).
        assert_eq!(loaded.viewer, lighting_math::Viewer::Infinite);
        assert!(loaded.objects[0].parts[0].material.two_sided);
        assert_eq!(
            shading_cpu::render(&loaded).unwrap().pixels(),
            shading_cpu::render(&shown).unwrap().pixels()
        );
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn a_bad_edit_is_reported_and_the_scene_keeps_its_last_good_values() {
        let mut v = view();
        let before = v.document().live.lights.clone();
        let document = v.document_mut();
        document.file.lights[0].attenuation = Some([0.0, 0.0, 0.0]);
        document.refresh();
        let error = v.document().error.clone().unwrap();
        assert!(error.contains("lights[0].attenuation"), "{error}");
        assert_eq!(v.document().live.lights, before);
    }
}
