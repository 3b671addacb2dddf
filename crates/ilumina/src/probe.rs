//! Any pixel explained: what a pixel of a scene sees ([`scene::Scene::pick`]) and the
//! equation there, term by term ([`lighting_math::explain`], in f64), with the value its
//! shading model gives and, for Gouraud or flat, what per-pixel shading would give
//! (`render --probe X,Y`, and a click on the viewer's picture).

use std::fmt::Write as _;

use glam::{DVec3, Vec3};
use lighting_math::{explain, Explanation, Eye, Light, Material, SurfacePoint};
use scene::{Choice, FlatSource, Pick, Scene, Shading};

/// How the pixel's triangle is shaded: the model's own rule, for adaptive as its bound decides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// One colour per triangle: from the centroid with the face normal, or the last vertex.
    Flat(FlatSource),
    /// The corners' lit colours interpolated.
    Gouraud,
    /// The equation at the pixel.
    Phong,
}

/// One pixel explained ([`probe`]).
#[derive(Clone, Debug)]
pub struct Probe {
    /// The pixel, column and row.
    pub pixel: (u32, u32),
    /// What it sees.
    pub pick: Pick,
    /// Its object's name.
    pub object: String,
    /// The object's shading model.
    pub shading: Shading,
    /// How this triangle is shaded (adaptive: as its bound decides).
    pub rule: Rule,
    /// The texture sample that multiplies `C` (bilinear), where the part has a texture.
    pub texel: Option<DVec3>,
    /// The emission texture sample that multiplies `E`, where the part has one.
    pub glow: Option<DVec3>,
    /// The equation at the pixel (per-pixel shading, Phong's), with the normal the triangle is
    /// lit with (negated on a two-sided back face).
    pub per_pixel: Explanation,
    /// The equation at the three corners (Gouraud and provoking flat).
    pub corners: [Explanation; 3],
    /// The equation at the centroid with the face normal (centroid flat).
    pub face: Explanation,
    /// The linear colour the shading model gives at the pixel.
    pub expected: DVec3,
    /// What per-pixel shading gives there (texture and emission texture included).
    pub per_pixel_value: DVec3,
}

/// The pixel `(x, y)` of `scene` (at its output size) explained, or `None` where it shows
/// the background.
#[must_use]
pub fn probe(scene: &Scene, x: u32, y: u32) -> Option<Probe> {
    let (width, height) = (scene.output.width, scene.output.height);
    let pick = scene.pick(width, height, x, y)?;
    let object = &scene.objects[pick.object];
    let part = &object.parts[pick.part];
    let material: Material<DVec3> = part.material.convert();
    let back = material.two_sided && pick.back_facing;
    let lights: Vec<Light<DVec3>> = scene.lights.iter().map(Light::convert).collect();
    let eye: Eye<DVec3> = scene.viewer.eye(scene.camera.eye.as_dvec3(), scene.camera.target.as_dvec3());
    let sample = |texture: &Option<mesh::Texture>| {
        texture.as_ref().map(|t| t.sample_bilinear(pick.uv.unwrap_or_default().as_vec2()).as_dvec3())
    };
    let (texel, glow) = (sample(&part.texture), sample(&part.emission_texture));
    // E is added once, after the texture: the equation below runs without it where a texture
    // or an emission texture is sampled, and `finish` adds it (times the emission texture).
    let folds = texel.is_none() && glow.is_none();
    let lit = if folds { material } else { material.without_emission() };
    let finish = |reflected: DVec3, texel: Option<DVec3>| {
        if folds {
            reflected
        } else {
            reflected * texel.unwrap_or(DVec3::ONE) + material.emission * glow.unwrap_or(DVec3::ONE)
        }
    };
    let at = |position: DVec3, normal: DVec3, color: DVec3| {
        let normal = material.facing_normal(normal, back);
        explain(&lit, &lights, scene.specular, SurfacePoint::new(position, normal, color), eye)
    };
    // Per pixel, the texture is part of C.
    let per_pixel = at(pick.position, pick.normal, pick.color * texel.unwrap_or(DVec3::ONE));
    let per_pixel_value = if folds {
        per_pixel.total
    } else {
        per_pixel.total + material.emission * glow.unwrap_or(DVec3::ONE)
    };
    let corners = [0, 1, 2].map(|k| at(pick.world_corners[k], pick.corner_normals[k], pick.corner_colors[k]));
    let normals = object.mesh.normals.is_some().then(|| pick.corner_normals.map(|n| n.as_vec3()));
    let (centroid, face_normal) = mesh::centroid_face(pick.world_corners.map(|p| p.as_vec3()), normals);
    let mean_color = (pick.corner_colors[0] + pick.corner_colors[1] + pick.corner_colors[2]) / 3.0;
    let face = at(centroid.as_dvec3(), face_normal.as_dvec3(), mean_color);
    // As the CPU renderer draws it (an adaptive object of tiny triangles as Phong).
    let shading =
        shading_cpu::drawn_as(scene, object, scene.output.height, &shading_cpu::RenderOptions::default());
    let rule = match shading {
        Shading::Flat => Rule::Flat(scene.flat_source),
        Shading::Gouraud => Rule::Gouraud,
        Shading::Adaptive if adaptive_interpolates(scene, &pick, &part.material, back) => Rule::Gouraud,
        _ => Rule::Phong,
    };
    let w = pick.weights;
    let expected = match rule {
        Rule::Phong => per_pixel_value,
        Rule::Gouraud => {
            finish(corners[0].total * w[0] + corners[1].total * w[1] + corners[2].total * w[2], texel)
        }
        Rule::Flat(FlatSource::Provoking) => finish(corners[2].total, texel),
        Rule::Flat(_) => finish(face.total, texel),
    };
    Some(Probe {
        pixel: (x, y),
        pick,
        object: object.name.clone(),
        shading,
        rule,
        texel,
        glow,
        per_pixel,
        corners,
        face,
        expected,
        per_pixel_value,
    })
}

/// Whether the adaptive model interpolates the pick's triangle: its error bound, computed as
/// the CPU renderer computes it (in the object's shading frame, f32), within the scene's budget.
fn adaptive_interpolates(scene: &Scene, pick: &Pick, material: &Material, back: bool) -> bool {
    let object = &scene.objects[pick.object];
    let origin = object.shading_origin(scene.camera.eye.as_dvec3()).point;
    let local = |p: DVec3| (p - origin).as_vec3();
    let triangle = lighting_math::ShadedTriangle {
        positions: pick.world_corners.map(local),
        normals: pick.corner_normals.map(|n| material.facing_normal(n.as_vec3(), back)),
        colors: pick.corner_colors.map(|c| c.as_vec3()),
    };
    let lights =
        lighting_math::LightSet::new(&scene.lights.iter().map(|l| l.relative_to(origin)).collect::<Vec<_>>());
    let eye = scene.eye().map_position(|e| local(e.as_dvec3()));
    lighting_math::gouraud_within(&triangle, material, &lights, scene.specular, eye, scene.error_budget)
}

/// `(x, y, z)` with 6 decimals.
fn v(v: DVec3) -> String {
    format!("({:.6}, {:.6}, {:.6})", v.x, v.y, v.z)
}

/// `(x, y, z)` with 9 decimals: the sums a hand computation is checked against.
fn total(v: DVec3) -> String {
    format!("({:.9}, {:.9}, {:.9})", v.x, v.y, v.z)
}

/// The 8-bit value of a linear colour, as the image stores it.
fn bytes(color: DVec3, srgb: bool) -> [u8; 3] {
    let c = color.as_vec3().clamp(Vec3::ZERO, Vec3::ONE);
    c.to_array().map(|c| lighting_math::quantize_8bit(if srgb { lighting_math::srgb_encode(c) } else { c }))
}

impl Probe {
    /// The 8-bit value the shading model gives at the pixel.
    #[must_use]
    pub fn expected_bytes(&self, srgb: bool) -> [u8; 3] {
        bytes(self.expected, srgb)
    }

    /// The explanation as text: the surface point, each light's vectors and factors, each
    /// term, their sum, and the value drawn (`drawn`, the renderer's 8-bit pixel, where given).
    #[must_use]
    pub fn text(&self, scene: &Scene, drawn: Option<[u8; 3]>) -> String {
        let mut out = String::new();
        let p = &self.pick;
        let e = &self.per_pixel;
        let (x, y) = self.pixel;
        let face = if p.back_facing { "back face" } else { "front face" };
        let material = scene.objects[p.object].parts[p.part].material;
        let two_sided = if material.two_sided && p.back_facing { ", lit with −n (two-sided)" } else { "" };
        let _ =
            writeln!(out, "pixel ({x}, {y}): {}, triangle {}, {face}{two_sided}", self.object, p.triangle);
        let _ = writeln!(
            out,
            "  weights b = ({:.6}, {:.6}, {:.6}) of corners {:?}",
            p.weights[0], p.weights[1], p.weights[2], p.corners
        );
        let _ = writeln!(out, "  p = {}", v(e.position));
        let _ = writeln!(out, "  n = {}  (interpolated, renormalized)", v(e.normal));
        let viewer = if scene.viewer == lighting_math::Viewer::Infinite { " (infinite viewer)" } else { "" };
        let _ = writeln!(out, "  v = {}{viewer}", v(e.v));
        let _ = writeln!(out, "  C = {}", v(e.color));
        let _ = writeln!(
            out,
            "  material: Ka = {}, Kd = {}, Ks = {}, α = {}, E = {}",
            v(material.ka.as_dvec3()),
            v(material.kd.as_dvec3()),
            v(material.ks.as_dvec3()),
            material.shininess,
            v(material.emission.as_dvec3())
        );
        let symbol = if scene.specular == lighting_math::SpecularModel::BlinnPhong { "h" } else { "r" };
        for (i, light) in e.lights.iter().enumerate() {
            let name = light.kind.name();
            if light.kind == lighting_math::LightKind::Ambient {
                let _ = writeln!(out, "  light {i} ({name}): Ka ⊙ La = {}", v(light.ambient));
                continue;
            }
            let _ = writeln!(
                out,
                "  light {i} ({name}): l = {}, {symbol} = {}, n·l = {:.6}, d = {:.6}, f_att = {:.6}, f_spot = {:.6}, S = {:.6}",
                v(light.l),
                v(light.reflected),
                light.n_dot_l,
                light.distance,
                light.f_att,
                light.f_spot,
                light.specular_factor
            );
            let _ = writeln!(
                out,
                "    ambient {}, diffuse {}, specular {}",
                v(light.ambient),
                v(light.diffuse),
                v(light.specular)
            );
        }
        let _ = writeln!(
            out,
            "  Σ ambient = {}, Σ diffuse = {}, Σ specular = {}, emission E = {}",
            v(e.ambient),
            v(e.diffuse),
            v(e.specular),
            v(material.emission.as_dvec3())
        );
        if let Some(texel) = self.texel {
            let _ = writeln!(out, "  texture sample (multiplies C) = {}", v(texel));
        }
        if let Some(glow) = self.glow {
            let _ = writeln!(out, "  emission texture sample (multiplies E) = {}", v(glow));
        }
        let _ = writeln!(out, "  I per pixel (Phong) = E + C ⊙ (Σ) = {}", total(self.per_pixel_value));
        let srgb = scene.output.srgb;
        let model = match self.rule {
            Rule::Phong => "per pixel".to_string(),
            Rule::Gouraud => {
                let totals = self.corners.each_ref().map(|c| total(c.total));
                let _ = writeln!(out, "  corners' I = {}, {}, {}", totals[0], totals[1], totals[2]);
                "the corners interpolated (Gouraud)".to_string()
            }
            Rule::Flat(FlatSource::Provoking) => "the last corner's (flat, provoking)".to_string(),
            Rule::Flat(_) => {
                let _ = writeln!(out, "  face: p = {}, n = {}", v(self.face.position), v(self.face.normal));
                "the centroid's, face normal (flat)".to_string()
            }
        };
        let adaptive =
            if self.shading == Shading::Adaptive { " (adaptive, as its bound decides)" } else { "" };
        let bytes = self.expected_bytes(srgb);
        let _ = writeln!(
            out,
            "  {} shading{adaptive}: {model} = {} → {:?}/255",
            self.shading.name(),
            total(self.expected),
            bytes
        );
        if let Some(drawn) = drawn {
            let off = (0..3).map(|c| drawn[c].abs_diff(bytes[c])).max().unwrap_or(0);
            let _ = writeln!(out, "  drawn: {drawn:?}/255 ({off}/255 from the model's value)");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_background_has_no_probe_and_a_face_has_one() {
        let scene = scene::parse_scene(
            "[output]\nwidth = 64\nheight = 64\n[[lights]]\ntype = \"point\"\nposition = [0.0, 0.0, 4.0]\n[[objects]]\nmesh = \"cube\"\n",
            std::path::Path::new("p.toml"),
        )
        .unwrap();
        assert!(probe(&scene, 0, 0).is_none());
        let p = probe(&scene, 32, 32).unwrap();
        assert!((p.per_pixel.normal - DVec3::Z).length() < 1e-9);
        let drawn = shading_cpu::render(&scene).unwrap().to_rgb8(false).get_pixel(32, 32).0;
        let expected = p.expected_bytes(false);
        assert!((0..3).all(|c| drawn[c].abs_diff(expected[c]) <= 1), "{drawn:?} vs {expected:?}");
        let text = p.text(&scene, Some(drawn));
        println!("{text}");
        assert!(text.contains("light 0 (point): l = (") && text.contains("drawn: "), "{text}");
    }
}
