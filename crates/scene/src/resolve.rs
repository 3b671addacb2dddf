//! Resolution: the parsed [`SceneFile`] turned into a [`Scene`], table by table (output,
//! camera, lights, objects with their meshes, textures and materials), every rule of the [schema](crate::schema)
//! checked through the [`Context`].

use glam::{Mat4, Quat, Vec3};
use lighting_math::{
    AmbientLight, Attenuation, DirectionalLight, Light, LightColors, Material, PointLight, SpotCone,
    SpotLight,
};
use mesh::{Mesh, NormalOptions, Texture};

use crate::budget::{check_budget, framebuffer_bytes, triangle_bytes};
use crate::context::{scene_key, Context};
use crate::file::{CameraFile, LightFile, MaterialFile, ObjectFile, OutputFile, ScaleFile, SceneFile};
use crate::{Camera, Normals, Object, Output, Scene, SceneError};

pub(crate) fn resolve_scene(context: &Context, raw: SceneFile) -> Result<Scene, SceneError> {
    let mut scene = Scene { source: Some(context.file.to_path_buf()), ..Scene::default() };
    scene.shading = context.choice("shading", raw.shading.as_deref(), scene.shading)?;
    if let Some(budget) = raw.error_budget {
        let budget = context.scalar("error_budget", Some(budget), 0.0)?;
        if !(budget > 0.0) {
            return Err(context.error("error_budget", "must be finite and greater than 0"));
        }
        scene.error_budget = budget;
    }
    scene.specular = context.choice("specular", raw.specular.as_deref(), scene.specular)?;
    scene.flat_source = context.choice("flat_source", raw.flat_source.as_deref(), scene.flat_source)?;
    scene.cull = context.choice("cull", raw.cull.as_deref(), scene.cull)?;
    scene.texture_filter =
        context.choice("texture_filter", raw.texture_filter.as_deref(), scene.texture_filter)?;
    scene.wireframe = raw.wireframe.unwrap_or(false);
    scene.viewer = context.choice("viewer", raw.viewer.as_deref(), scene.viewer)?;
    if let Some(length) = raw.axes {
        let length = context.scalar("axes", Some(length), 0.0)?;
        if !(length > 0.0) {
            return Err(context.error("axes", "the axes' length must be finite and greater than 0"));
        }
        scene.lines = crate::axes(length);
    }
    scene.output = resolve_output(context, raw.output.unwrap_or_default())?;
    // The framebuffer first: refuse an absurd size before loading any mesh.
    let (o, limit) = (&scene.output, context.budget.limit());
    check_budget(o.width, o.height, o.samples, 0, limit)
        .map_err(|e| context.error("output", e.to_string()))?;
    context.reserve("output", framebuffer_bytes(o.width, o.height, o.samples), "the framebuffer")?;
    scene.camera = resolve_camera(context, raw.camera.unwrap_or_default())?;
    for (i, light) in raw.lights.iter().enumerate() {
        scene.lights.push(resolve_light(context, &format!("lights[{i}]"), light)?);
    }
    for (i, object) in raw.objects.iter().enumerate() {
        let key = format!("objects[{i}]");
        let (object, lights, warnings) = resolve_object(context, &key, object)?;
        // A file of lights only (a glTF scene without meshes) brings its lights, no object.
        if object.mesh.triangle_count() > 0 {
            scene.objects.push(object);
        }
        scene.lights.extend(lights);
        scene.warnings.extend(warnings);
    }
    Ok(scene)
}

fn resolve_output(context: &Context, raw: OutputFile) -> Result<Output, SceneError> {
    let defaults = Output::default();
    let width = raw.width.unwrap_or(defaults.width);
    let height = raw.height.unwrap_or(defaults.height);
    if width == 0 {
        return Err(context.error("output.width", "must be at least 1"));
    }
    if height == 0 {
        return Err(context.error("output.height", "must be at least 1"));
    }
    let output = Output {
        width,
        height,
        background: context.color("output.background", raw.background, defaults.background)?,
        srgb: raw.srgb.unwrap_or(false),
        samples: raw.samples.unwrap_or(1),
    };
    output.validate().map_err(|e| context.error(e.field(), e.problem()))?;
    Ok(output)
}

fn resolve_camera(context: &Context, raw: CameraFile) -> Result<Camera, SceneError> {
    let d = Camera::default();
    let camera = Camera {
        eye: context.vector("camera.eye", raw.eye, d.eye)?,
        target: context.vector("camera.target", raw.target, d.target)?,
        up: context.vector("camera.up", raw.up, d.up)?,
        fov_y_degrees: context.scalar("camera.fov_y", raw.fov_y, d.fov_y_degrees)?,
        near: context.scalar("camera.near", raw.near, d.near)?,
        far: context.scalar("camera.far", raw.far, d.far)?,
    };
    camera.validate().map_err(|e| context.error(e.field(), e.problem()))?;
    Ok(camera)
}

pub(crate) fn resolve_light(context: &Context, key: &str, raw: &LightFile) -> Result<Light, SceneError> {
    let k = |name: &str| format!("{key}.{name}");
    let kind = raw.kind.as_str();
    // Which keys each type accepts; the others are errors (a misspelt or misplaced key must
    // not be silently ignored).
    let allowed: &[&str] = match kind {
        "ambient" => &["color"],
        "point" => &["position", "ambient", "diffuse", "specular", "attenuation"],
        "directional" => &["direction", "ambient", "diffuse", "specular"],
        "spot" => &[
            "position",
            "direction",
            "ambient",
            "diffuse",
            "specular",
            "attenuation",
            "cutoff",
            "inner",
            "exponent",
        ],
        other => {
            return Err(context.error(
                k("type"),
                format!("`{other}` is not one of \"ambient\", \"point\", \"directional\", \"spot\""),
            ))
        }
    };
    let present = [
        ("color", raw.color.is_some()),
        ("position", raw.position.is_some()),
        ("direction", raw.direction.is_some()),
        ("ambient", raw.ambient.is_some()),
        ("diffuse", raw.diffuse.is_some()),
        ("specular", raw.specular.is_some()),
        ("attenuation", raw.attenuation.is_some()),
        ("cutoff", raw.cutoff.is_some()),
        ("inner", raw.inner.is_some()),
        ("exponent", raw.exponent.is_some()),
    ];
    for (name, is_present) in present {
        if is_present && !allowed.contains(&name) {
            return Err(context.error(k(name), format!("is not a key of a {kind} light")));
        }
    }
    let require = |name: &str, value: Option<[f64; 3]>| {
        value.ok_or_else(|| context.error(k(name), format!("is required for a {kind} light")))
    };
    let fail = |e: lighting_math::ParameterError| {
        context.error(k(scene_key(e.parameter, kind == "ambient")), e.problem)
    };
    let la = context.color(&k("ambient"), raw.ambient, Vec3::ZERO)?;
    let ld = context.color(&k("diffuse"), raw.diffuse, Vec3::ONE)?;
    let ls = context.color(&k("specular"), raw.specular, Vec3::ONE)?;
    let attenuation = || -> Result<Attenuation, SceneError> {
        let [kc, kl, kq] = context.finite(&k("attenuation"), raw.attenuation.unwrap_or([1.0, 0.0, 0.0]))?;
        Attenuation::new(kc, kl, kq).map_err(fail)
    };
    Ok(match kind {
        "ambient" => {
            AmbientLight::new(context.color(&k("color"), raw.color, Vec3::ONE)?).map_err(fail)?.into()
        }
        "point" => {
            let position =
                Vec3::from_array(context.finite(&k("position"), require("position", raw.position)?)?);
            PointLight::new(position, LightColors { la, ld, ls }, attenuation()?).map_err(fail)?.into()
        }
        "directional" => {
            let direction =
                Vec3::from_array(context.finite(&k("direction"), require("direction", raw.direction)?)?);
            DirectionalLight::new(direction, LightColors { la, ld, ls }).map_err(fail)?.into()
        }
        _ => {
            let position =
                Vec3::from_array(context.finite(&k("position"), require("position", raw.position)?)?);
            let direction =
                Vec3::from_array(context.finite(&k("direction"), require("direction", raw.direction)?)?);
            let cutoff =
                raw.cutoff.ok_or_else(|| context.error(k("cutoff"), "is required for a spot light"))?;
            let cutoff = context.scalar(&k("cutoff"), Some(cutoff), 0.0)?;
            let inner = context.scalar(&k("inner"), raw.inner, cutoff)?;
            let exponent = context.scalar(&k("exponent"), raw.exponent, 0.0)?;
            SpotLight::new(
                position,
                direction,
                LightColors { la, ld, ls },
                attenuation()?,
                SpotCone::from_degrees(cutoff, inner, exponent).map_err(fail)?,
            )
            .map_err(fail)?
            .into()
        }
    })
}

/// The primitive a mesh name denotes, with its parameters checked.
fn primitive(context: &Context, key: &str, raw: &ObjectFile) -> Result<Option<Mesh>, SceneError> {
    let k = |name: &str| format!("{key}.{name}");
    let parameters: [(&str, bool); 6] = [
        ("segments", raw.segments.is_some()),
        ("rings", raw.rings.is_some()),
        ("subdivisions", raw.subdivisions.is_some()),
        ("major_radius", raw.major_radius.is_some()),
        ("minor_radius", raw.minor_radius.is_some()),
        ("sides", raw.sides.is_some()),
    ];
    let allowed: &[&str] = match raw.mesh.as_str() {
        "cube" | "rainbow-cube" | "dice" | "lesson-cube" | "lesson-rainbow-cube" | "lesson-dice" => &[],
        "sphere" => &["segments", "rings"],
        "icosphere" => &["subdivisions"],
        "plane" => &["segments"],
        "torus" => &["segments", "sides", "major_radius", "minor_radius"],
        _ => {
            if let Some((name, _)) = parameters.iter().find(|(_, present)| *present) {
                return Err(context.error(k(name), "is a primitive parameter, but the mesh is a file"));
            }
            return Ok(None);
        }
    };
    for (name, present) in parameters {
        if present && !allowed.contains(&name) {
            return Err(context.error(k(name), format!("is not a parameter of the `{}` primitive", raw.mesh)));
        }
    }
    let count =
        |name: &str, value: Option<u32>, default: u32, low: u32, high: u32| -> Result<u32, SceneError> {
            let v = value.unwrap_or(default);
            if v < low || v > high {
                return Err(context.error(k(name), format!("must be in [{low}, {high}], got {v}")));
            }
            Ok(v)
        };
    // Refuse a primitive over the memory budget before building it.
    let count_of = |value: Option<u32>, default: u32| value.unwrap_or(default) as u64;
    let triangles = match raw.mesh.as_str() {
        "sphere" => 2 * count_of(raw.segments, 32) * count_of(raw.rings, 16),
        "plane" => 2 * count_of(raw.segments, 1).pow(2),
        "torus" => 2 * count_of(raw.segments, 48) * count_of(raw.sides, 24),
        "icosphere" => 20 * 4u64.pow(raw.subdivisions.unwrap_or(3).min(8)),
        _ => 12,
    };
    // The mesh (about 100 bytes a triangle: a vertex per two, with every attribute), and its
    // triangles to render.
    // The key that sets the count; a cube has none, so its error names the mesh.
    let key = match raw.mesh.as_str() {
        "icosphere" => "subdivisions",
        "sphere" | "plane" | "torus" => "segments",
        _ => "mesh",
    };
    let bytes = triangles.saturating_mul(100).saturating_add(triangle_bytes(triangles));
    context.reserve(&k(key), bytes, format!("the {} of {triangles} triangles", raw.mesh))?;
    Ok(Some(match raw.mesh.as_str() {
        // Without vertex colors, so that the object's `color` is its C.
        "cube" => Mesh { colors: None, ..mesh::primitives::cube(Vec3::ONE) },
        "rainbow-cube" => mesh::primitives::rainbow_cube(),
        "dice" => mesh::primitives::dice(),
        "lesson-cube" => Mesh { colors: None, ..mesh::lesson::color_normals_cube(Vec3::ONE) },
        "lesson-rainbow-cube" => mesh::lesson::rainbow_normals_cube(),
        "lesson-dice" => mesh::lesson::dice(),
        "sphere" => mesh::primitives::sphere(
            count("segments", raw.segments, 32, 3, 4096)?,
            count("rings", raw.rings, 16, 2, 4096)?,
        ),
        "icosphere" => mesh::primitives::icosphere(count("subdivisions", raw.subdivisions, 3, 0, 8)?),
        "plane" => mesh::primitives::plane(count("segments", raw.segments, 1, 1, 4096)?),
        _ => {
            let major = context.scalar(&k("major_radius"), raw.major_radius, 1.0)?;
            let minor = context.scalar(&k("minor_radius"), raw.minor_radius, 0.25)?;
            if !(major > 0.0) || !(minor > 0.0) {
                return Err(context.error(k("minor_radius"), "torus radii must be greater than 0"));
            }
            mesh::primitives::torus(
                major,
                minor,
                count("segments", raw.segments, 48, 3, 4096)?,
                count("sides", raw.sides, 24, 3, 4096)?,
            )
        }
    }))
}

fn resolve_object(
    context: &Context,
    key: &str,
    raw: &ObjectFile,
) -> Result<(Object, Vec<Light>, Vec<String>), SceneError> {
    let k = |name: &str| format!("{key}.{name}");
    let mut warnings = Vec::new();
    let (mut mesh, lights) = match primitive(context, key, raw)? {
        Some(mesh) => (mesh, Vec::new()),
        None => {
            let path = context.resolve(&raw.mesh);
            // The loader counts what it reads and allocates in the budget as it goes.
            let loaded = mesh::load_with(&path, &context.budget)
                .map_err(|e| context.error(k("mesh"), e.to_string()))?;
            warnings.extend(loaded.warnings);
            context.inputs.borrow_mut().extend(loaded.files);
            (loaded.mesh, loaded.lights)
        }
    };
    // The scene's own texture must be an image (else bad input).
    let scene_texture = match &raw.texture {
        Some(name) => {
            let path = context.resolve(name);
            let texture = Texture::load(&path, &context.budget)
                .map_err(|e| context.error(k("texture"), e.to_string()))?;
            context.inputs.borrow_mut().push(path);
            Some(texture)
        }
        None => None,
    };
    mesh = match context.choice(&k("normals"), raw.normals.as_deref(), Normals::File)? {
        Normals::File if mesh.normals.is_some() => mesh,
        Normals::File => mesh::smooth_normals(&mesh, &NormalOptions::default()),
        Normals::Flat => mesh::flatten(&mesh),
        Normals::Weighted(weighting) => {
            mesh::smooth_normals(&mesh, &NormalOptions { weighting, ..NormalOptions::default() })
        }
    };
    let translate = context.vector(&k("translate"), raw.translate, Vec3::ZERO)?;
    let [ax, ay, az, angle] = context.finite(&k("rotate"), raw.rotate.unwrap_or([0.0, 0.0, 1.0, 0.0]))?;
    let rotation = if angle == 0.0 {
        Quat::IDENTITY
    } else {
        let axis = lighting_math::normalize(Vec3::new(ax, ay, az))
            .ok_or_else(|| context.error(k("rotate"), "the rotation axis must not be zero"))?;
        Quat::from_axis_angle(axis, angle.to_radians())
    };
    let scale = match raw.scale {
        None => Vec3::ONE,
        Some(ScaleFile::Uniform(s)) => Vec3::splat(context.scalar(&k("scale"), Some(s), 1.0)?),
        Some(ScaleFile::PerAxis(s)) => Vec3::from_array(context.finite(&k("scale"), s)?),
    };
    if scale.abs().min_element() == 0.0 {
        return Err(context.error(k("scale"), "must not be zero on any axis"));
    }
    let model = Mat4::from_scale_rotation_translation(scale, rotation, translate);
    let color = context.color(&k("color"), raw.color, Vec3::ONE)?;
    // A mesh file's lights move with its object.
    let direction = |d: Vec3| lighting_math::normalize(model.transform_vector3(d)).unwrap_or(d);
    let lights = lights.iter().map(|l| l.map_geometry(|p| model.transform_point3(p), direction)).collect();
    let shading = match &raw.shading {
        Some(name) => Some(context.choice(&k("shading"), Some(name), crate::Shading::default())?),
        None => None,
    };
    // The file's materials and textures, as code gets them, then the scene's overrides.
    let mut object = Object { color, shading, ..Object::with_file_materials(mesh, model) }
        .with_name(format!("{key} ({})", raw.mesh));
    let overrides = raw.material.clone().unwrap_or_default();
    for part in &mut object.parts {
        part.material = apply_overrides(context, &k("material"), part.material, &overrides)?;
        if scene_texture.is_some() {
            part.texture.clone_from(&scene_texture);
        }
    }
    Ok((object, lights, warnings))
}

pub(crate) fn apply_overrides(
    context: &Context,
    key: &str,
    base: Material,
    overrides: &MaterialFile,
) -> Result<Material, SceneError> {
    let k = |name: &str| format!("{key}.{name}");
    let material = Material {
        ka: context.color(&k("ambient"), overrides.ambient, base.ka)?,
        kd: context.color(&k("diffuse"), overrides.diffuse, base.kd)?,
        ks: context.color(&k("specular"), overrides.specular, base.ks)?,
        shininess: context.scalar(&k("shininess"), overrides.shininess, base.shininess)?,
        emission: context.color(&k("emission"), overrides.emission, base.emission)?,
        two_sided: overrides.two_sided.unwrap_or(base.two_sided),
    };
    material.validate().map_err(|e| context.error(k(scene_key(e.parameter, false)), e.problem))?;
    Ok(material)
}
