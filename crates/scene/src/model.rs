//! A model file (`.obj`, `.gltf`, `.glb`) as a scene: the camera frames its bounding box, and it
//! is lit by its own glTF lights or, without any, by the default rig ([`DEFAULT_RIG`]). The
//! scene is written as scene-file text first and loaded from it, so the text a user saves
//! (`render MODEL --write-scene scene.toml`) renders the same picture.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::{Choice, LoadOptions, Scene, SceneError, Shading};

/// The lights of a model file without lights of its own: an ambient light and a white key
/// light from above, to the left and in front (a directional light travelling along
/// `(0.6, −1.0, −0.8)`, normalized).
pub const DEFAULT_RIG: &str = r#"[[lights]]
type = "ambient"
color = [0.2, 0.2, 0.2]

[[lights]]
type = "directional"
direction = [0.6, -1.0, -0.8]
diffuse = [0.9, 0.9, 0.9]
specular = [0.6, 0.6, 0.6]
"#;

/// Where the camera looks from: the direction from the model's centre to the eye (a
/// three-quarter view from the front, right and above).
const VIEW_DIRECTION: [f32; 3] = [0.55, 0.35, 1.0];

/// Whether `path` names a model file rather than a scene file: `.obj`, `.gltf` or `.glb`.
pub fn is_model_file(path: &Path) -> bool {
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    matches!(extension.as_deref(), Some("obj" | "gltf" | "glb"))
}

/// Settings of a model's scene that the command line may choose (the scene file's defaults
/// otherwise).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ModelSettings {
    /// `shading`.
    pub shading: Option<Shading>,
    /// `specular`.
    pub specular: Option<lighting_math::SpecularModel>,
    /// `[output] width` and `height`.
    pub size: Option<(u32, u32)>,
    /// `[output] samples`.
    pub samples: Option<u32>,
    /// `wireframe`.
    pub wireframe: bool,
    /// `viewer`.
    pub viewer: Option<lighting_math::Viewer>,
}

/// A model file's scene: the scene-file text (the model named by its absolute path) and the
/// scene loaded from it.
#[derive(Clone, Debug)]
pub struct ModelScene {
    /// The scene file's text.
    pub text: String,
    /// The scene loaded from it.
    pub scene: Scene,
}

/// Loads the model file at `path` as a scene (see the [module docs](self)): its mesh, materials,
/// textures and lights as a scene file would load them (the same rules: nothing read outside
/// the model's folder, within the memory budget), framed by the camera.
pub fn load_model_with(
    path: &Path,
    settings: &ModelSettings,
    options: &LoadOptions,
) -> Result<ModelScene, SceneError> {
    let model = std::path::absolute(path).map_err(|e| SceneError::in_file(path, e.to_string()))?;
    // The scene's own path: beside the model, so that the model is its only file. It is never
    // read or written, and errors name the model instead.
    let anchor = scene_path_beside(&model);
    // The text names the model by its absolute path (what `--write-scene` saves); the load
    // reads the model's own path, which need not be UTF-8.
    let spelled = model.to_string_lossy().into_owned();
    let object = format!("[[objects]]\nmesh = {}\n", quoted(&spelled));
    let named = |e: SceneError| model_error(e, path, &model, &anchor);
    // The model is read once, in a scene of the final output's size (so that the memory budget
    // counts its framebuffer as the final scene's does); the framed scene reuses its objects.
    let loading = scene_text(&object, glam::Vec3::ZERO, 1.0, false, settings);
    let probe =
        crate::load::parse_model_scene(&loading, &anchor, options, (&spelled, &model)).map_err(named)?;
    let (low, high) =
        probe.objects.iter().fold((glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY), |b, o| {
            let (l, h) = o.bounds;
            let (l, h) = (o.model.transform_point3(l).as_dvec3(), o.model.transform_point3(h).as_dvec3());
            (b.0.min(l).min(h), b.1.max(h).max(l))
        });
    let (center, radius) = if low.cmple(high).all() {
        // In f64: a box from -3e38 to 3e38 has an extent past f32's range.
        let center = (low + high) * 0.5;
        let radius = ((high - low).length() * 0.5).max(1e-6);
        (center, radius)
    } else {
        (glam::DVec3::ZERO, 1.0)
    };
    // The camera must stand outside the bounding sphere in 32-bit floats.
    let fits = |x: f64| x.is_finite() && x.abs() < f32::MAX as f64 / 16.0;
    if !(fits(center.x) && fits(center.y) && fits(center.z) && fits(radius * 4.0)) {
        return Err(SceneError::in_file(
            path,
            format!(
                "the model spans from {:e} to {:e}, too large to frame with a 32-bit camera (a scene file can place one)",
                low.min_element(),
                high.max_element()
            ),
        ));
    }
    let rig = probe.lights.is_empty();
    let text = scene_text(&object, center.as_vec3(), radius as f32, rig, settings);
    // The framed scene without its object (nothing to read), then the object as loaded: what
    // loading `text` gives, without reading the model twice.
    let frame = scene_text("", center.as_vec3(), radius as f32, rig, settings);
    let mut scene =
        crate::load::parse_model_scene(&frame, &anchor, options, (&spelled, &model)).map_err(named)?;
    scene.objects = probe.objects;
    scene.lights.extend(probe.lights);
    scene.warnings.extend(probe.warnings);
    scene.inputs.extend(probe.inputs);
    scene.validate_within(options.memory_budget).map_err(|e| crate::load::invalid(path, e))?;
    scene.source = Some(path.to_path_buf());
    scene.inputs.insert(0, path.to_path_buf());
    Ok(ModelScene { text, scene })
}

/// An error of a model's scene, named as the user gave the model: the scene beside it is
/// made up, so its key (`objects[0].mesh`) and the model's absolute path give way to the
/// path given, with the line or element inside the model (or another file it names, such as
/// an MTL library) the message gives.
fn model_error(mut error: SceneError, given: &Path, model: &Path, anchor: &Path) -> SceneError {
    if error.file != anchor {
        return error;
    }
    let absolute = model.display().to_string();
    let message = std::mem::take(&mut error.message);
    let (position, message) = match message.strip_prefix(&absolute) {
        Some(rest) => {
            // `:LINE: …` or `: element: …`.
            let rest = rest.strip_prefix(':').unwrap_or(rest);
            match rest.split_once(':') {
                Some((line, after)) if line.parse::<usize>().is_ok() => {
                    // Column 0: the line only.
                    (Some((line.parse().unwrap_or(0), 0)), after.trim_start().to_string())
                }
                _ => (None, rest.trim_start().to_string()),
            }
        }
        None => (None, message),
    };
    SceneError { file: given.to_path_buf(), key: None, position, message, kind: error.kind }
}

/// [`load_model_with`] with the default budget and settings.
pub fn load_model(path: &Path) -> Result<ModelScene, SceneError> {
    load_model_with(path, &ModelSettings::default(), &LoadOptions::default())
}

/// A scene file's path in the model's folder (it is never read).
fn scene_path_beside(model: &Path) -> PathBuf {
    let stem = model.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    model.with_file_name(format!("{stem}.scene.toml"))
}

/// `text` as a TOML basic string.
fn quoted(text: &str) -> String {
    toml::Value::String(text.to_string()).to_string()
}

/// The scene file: settings, output, the camera framing the sphere of `radius` around
/// `center`, the default rig where the model has no lights, and `object`.
fn scene_text(object: &str, center: glam::Vec3, radius: f32, rig: bool, settings: &ModelSettings) -> String {
    let mut out =
        String::from("# A model file's scene, written by ilumina: the camera frames its bounding box.\n");
    if let Some(shading) = settings.shading {
        let _ = writeln!(out, "shading = \"{}\"", shading.name());
    }
    if let Some(specular) = settings.specular {
        let _ = writeln!(out, "specular = \"{}\"", specular.name());
    }
    if settings.wireframe {
        out.push_str("wireframe = true\n");
    }
    if let Some(viewer) = settings.viewer {
        let _ = writeln!(out, "viewer = \"{}\"", viewer.name());
    }
    let fov_y = 45.0_f32;
    // Far enough that the bounding sphere fits the vertical field of view, with a margin.
    let distance = radius / (fov_y.to_radians() * 0.5).sin() * 1.1;
    let eye = center + glam::Vec3::from(VIEW_DIRECTION).normalize() * distance;
    let near = ((distance - radius) * 0.5).max(distance * 1e-4);
    let far = distance + radius * 2.0;
    let vector = |v: glam::Vec3| format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z);
    out.push_str("\n[output]\n");
    if let Some((width, height)) = settings.size {
        let _ = writeln!(out, "width = {width}\nheight = {height}");
    }
    if let Some(samples) = settings.samples {
        let _ = writeln!(out, "samples = {samples}");
    }
    out.push_str("background = [0.85, 0.85, 0.85]\n");
    let _ = write!(
        out,
        "\n[camera]\neye = {}\ntarget = {}\nup = [0.0, 1.0, 0.0]\nfov_y = {fov_y:?}\nnear = {near:?}\nfar = {far:?}\n\n",
        vector(eye),
        vector(center)
    );
    if rig {
        out.push_str(DEFAULT_RIG);
        out.push('\n');
    }
    out.push_str(object);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_files_are_known_by_their_extension() {
        for name in ["a.obj", "b.GLB", "dir/c.gltf"] {
            assert!(is_model_file(Path::new(name)), "{name}");
        }
        for name in ["a.toml", "b", "c.obj.toml", "d.png"] {
            assert!(!is_model_file(Path::new(name)), "{name}");
        }
    }

    #[test]
    fn the_written_text_is_a_valid_scene_file_with_the_settings() {
        let settings = ModelSettings {
            shading: Some(Shading::Adaptive),
            size: Some((64, 48)),
            samples: Some(4),
            ..Default::default()
        };
        let text = scene_text(
            "[[objects]]\nmesh = \"cube\"\n",
            glam::Vec3::new(1.0, 2.0, 3.0),
            0.5,
            true,
            &settings,
        );
        let scene = crate::parse_scene(&text, Path::new("x.scene.toml")).unwrap();
        assert_eq!(scene.shading, Shading::Adaptive);
        assert_eq!((scene.output.width, scene.output.height, scene.output.samples), (64, 48, 4));
        assert_eq!(scene.camera.target, glam::Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(scene.lights.len(), 2);
        // The eye sees the whole bounding sphere.
        let distance = (scene.camera.eye - scene.camera.target).length();
        assert!(0.5 / distance < (22.5_f32).to_radians().sin());
        assert!(scene.camera.near < distance - 0.5 && scene.camera.far > distance + 0.5);
    }

    /// A model's scene is what its written text loads to: the model read once gives the same
    /// scene as the text that names it (with its own lights, and with the default rig).
    #[test]
    fn the_model_read_once_is_the_scene_its_text_loads() {
        let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets");
        for model in ["gltf/lights/bevy_Cubes.glb", "obj/cornell_box/cornell_box.obj"] {
            let path = assets.join(model);
            let settings = ModelSettings { size: Some((64, 48)), ..Default::default() };
            let loaded = load_model_with(&path, &settings, &LoadOptions::default()).unwrap();
            let anchor = scene_path_beside(&std::path::absolute(&path).unwrap());
            let spelled = std::path::absolute(&path).unwrap();
            let again = crate::load::parse_model_scene(
                &loaded.text,
                &anchor,
                &LoadOptions::default(),
                (&spelled.to_string_lossy(), &spelled),
            )
            .unwrap();
            let mut scene = loaded.scene.clone();
            (scene.source, scene.inputs) = (None, Vec::new());
            let again = Scene { source: None, inputs: Vec::new(), ..again };
            assert_eq!(scene, again, "{model}");
            assert!(!loaded.scene.objects.is_empty() && !loaded.scene.lights.is_empty());
        }
    }
}
