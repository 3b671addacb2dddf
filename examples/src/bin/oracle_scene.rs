//! `oracle_scene SCENE.toml -o SCENE.json [--shading ..] [--flat-source ..] [--size WxH]`:
//! writes the scene in the JSON of the gl-oracle (Mesa's llvmpipe through OpenGL), an
//! independent implementation of the same equation, so its images can serve as references.
//!
//! The oracle takes one mesh and one material: objects are merged in world space and must
//! share one material, with no texture. Every light's own `La` becomes part of one ambient
//! light (the oracle attenuates a point light's own ambient; SPEC §1 never does, so moving it
//! into an ambient light gives the same equation). Spots must have a hard edge.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use glam::Vec3;
use lighting_math::{Light, SpecularModel};
use scene::Choice;
use scene::{FlatSource, Shading};

/// Converts an ilumina scene to gl-oracle JSON.
#[derive(Parser, Debug)]
struct Arguments {
    /// The scene file.
    scene: PathBuf,
    /// The JSON to write.
    #[arg(short, long)]
    output: PathBuf,
    /// Override the shading model (flat, gouraud, phong).
    #[arg(long)]
    shading: Option<String>,
    /// Override flat_source (centroid, provoking).
    #[arg(long)]
    flat_source: Option<String>,
    /// Override the size, WIDTHxHEIGHT.
    #[arg(long)]
    size: Option<String>,
    /// The oracle's mode: glsl (the equation per vertex or pixel) or fixed (OpenGL's own
    /// fixed-function lighting: Blinn-Phong, per vertex).
    #[arg(long, default_value = "glsl")]
    mode: String,
}

fn list(v: Vec3) -> String {
    format!("[{}, {}, {}]", v.x, v.y, v.z)
}

fn run(arguments: &Arguments) -> Result<(), String> {
    let mut scene = scene::load_scene(&arguments.scene).map_err(|e| e.to_string())?;
    if let Some(s) = &arguments.shading {
        scene.shading = Shading::parse(s).ok_or(format!("unknown shading {s}"))?;
    }
    if let Some(s) = &arguments.flat_source {
        scene.flat_source = if s == "provoking" { FlatSource::Provoking } else { FlatSource::Centroid };
    }
    if let Some(size) = &arguments.size {
        let (w, h) = size.split_once('x').ok_or("size must be WxH")?;
        scene.output.width = w.parse().map_err(|_| "bad width")?;
        scene.output.height = h.parse().map_err(|_| "bad height")?;
    }
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut colors = Vec::new();
    let mut indices = Vec::new();
    let mut material = None;
    for object in &scene.objects {
        let normal_matrix = mesh::normal_matrix(object.model);
        let base = positions.len();
        let mesh = &object.mesh;
        for (v, p) in mesh.positions.iter().enumerate() {
            positions.push(object.model.transform_point3(*p));
            let n = mesh.normals.as_ref().map_or(Vec3::ZERO, |n| n[v]);
            normals.push((normal_matrix * n).normalize_or_zero());
            colors.push(mesh.colors.as_ref().map_or(object.color, |c| c[v]));
        }
        for t in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.triangle(t);
            indices.push([base + a, base + b, base + c]);
        }
        for part in &object.parts {
            if part.texture.is_some() || part.emission_texture.is_some() {
                return Err(format!("{}: the oracle has no textures", object.name));
            }
            match material {
                None => material = Some(part.material),
                Some(m) if m == part.material => {}
                Some(_) => return Err("the oracle takes one material for the whole scene".into()),
            }
        }
    }
    let m = material.ok_or("the scene has no objects")?;
    let mut ambient = Vec3::ZERO;
    let mut lights = Vec::new();
    for light in &scene.lights {
        ambient += light.la();
        match light {
            Light::Ambient(_) => {}
            Light::Point(p) => lights.push(format!(
                r#"{{"type": "point", "position": {}, "Ld": {}, "Ls": {}, "kc": {}, "kl": {}, "kq": {}}}"#,
                list(p.position),
                list(p.ld),
                list(p.ls),
                p.attenuation.kc,
                p.attenuation.kl,
                p.attenuation.kq
            )),
            Light::Directional(d) => lights.push(format!(
                r#"{{"type": "directional", "direction": {}, "Ld": {}, "Ls": {}}}"#,
                list(d.direction),
                list(d.ld),
                list(d.ls)
            )),
            Light::Spot(s) => {
                if s.cone.cos_inner != s.cone.cos_cutoff {
                    return Err("the oracle's spots have a hard edge only (inner = cutoff)".into());
                }
                lights.push(format!(
                    r#"{{"type": "spot", "position": {}, "direction": {}, "Ld": {}, "Ls": {}, "kc": {}, "kl": {}, "kq": {}, "cutoff_deg": {}, "exponent": {}}}"#,
                    list(s.position), list(s.direction), list(s.ld), list(s.ls),
                    s.attenuation.kc, s.attenuation.kl, s.attenuation.kq,
                    (s.cone.cos_cutoff as f64).acos().to_degrees(), s.cone.exponent
                ))
            }
        }
    }
    lights.insert(0, format!(r#"{{"type": "ambient", "La": {}}}"#, list(ambient)));
    let c = &scene.camera;
    let join = |items: Vec<String>| items.join(", ");
    let json = format!(
        r#"{{
  "name": "{name}",
  "mesh": {{"positions": [{positions}], "normals": [{normals}], "colors": [{colors}], "indices": [{indices}]}},
  "camera": {{"eye": {eye}, "target": {target}, "up": {up}, "fov_deg": {fov}, "near": {near}, "far": {far}, "width": {w}, "height": {h}}},
  "material": {{"Ka": {ka}, "Kd": {kd}, "Ks": {ks}, "Ke": {ke}, "shininess": {alpha}}},
  "two_side": {two_side},
  "local_viewer": {local_viewer},
  "lights": [{lights}],
  "background": {background},
  "shading": "{shading}",
  "mode": "{mode}",
  "flat_mode": "{flat}",
  "specular": "{specular}"
}}
"#,
        name = arguments.scene.display(),
        positions = join(positions.into_iter().map(list).collect()),
        normals = join(normals.into_iter().map(list).collect()),
        colors = join(colors.into_iter().map(list).collect()),
        indices = join(indices.iter().map(|[a, b, c]| format!("[{a}, {b}, {c}]")).collect()),
        eye = list(c.eye),
        target = list(c.target),
        up = list(c.up),
        fov = c.fov_y_degrees,
        near = c.near,
        far = c.far,
        w = scene.output.width,
        h = scene.output.height,
        ka = list(m.ka),
        kd = list(m.kd),
        ks = list(m.ks),
        alpha = m.shininess,
        ke = list(m.emission),
        two_side = m.two_sided,
        local_viewer = scene.viewer == lighting_math::Viewer::Local,
        mode = arguments.mode,
        lights = lights.join(", "),
        background = list(scene.output.background),
        shading = scene.shading.name(),
        flat = if scene.flat_source == FlatSource::Provoking { "provoking" } else { "centroid" },
        specular = if scene.specular == SpecularModel::BlinnPhong { "blinn" } else { "phong" },
    );
    // Never over one of the files the scene read (the scene file itself, its meshes).
    let mut inputs = vec![arguments.scene.clone()];
    inputs.extend(scene.inputs.iter().cloned());
    let same = |input: &std::path::Path| {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(&arguments.output), std::fs::metadata(input)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    };
    if let Some(input) = inputs.iter().find(|input| same(input)) {
        return Err(format!(
            "{}: the output would overwrite {}, an input",
            ilumina::shown_path(&arguments.output),
            ilumina::shown_path(input)
        ));
    }
    ilumina::write_atomically(&arguments.output, |writer| {
        use std::io::Write;
        writer.write_all(json.as_bytes()).map_err(image::ImageError::IoError)
    })
    .map_err(|failure| failure.message)
}

fn main() -> ExitCode {
    let arguments = Arguments::parse();
    match run(&arguments) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            ilumina::complain(&format!("error: {}", ilumina::bounded(&e)));
            ExitCode::from(2)
        }
    }
}
