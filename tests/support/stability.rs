//! Numerical stability at the extremes (issue 7, part 3): each case is one evaluation of the
//! lighting equation, defined in f64; the expected value is lighting-math's f64 `shade`, and
//! three f32 implementations are measured against it:
//! - lighting-math's f32 `shade` on the inputs rounded to f32 as given (world coordinates);
//! - shading-cpu's per-pixel kernel (`light_lanes::shade_lanes`, what its Phong pass runs) on the
//!   inputs as the renderer prepares them: shifted in f64 to the centre of the object being
//!   shaded, then rounded ([`scene::Object::shading_origin`]; here the object is taken as
//!   one of unit size around the point, centred on the point's nearest integer coordinates);
//! - shading-gpu's WGSL `shade` (a compute shader), on the same inputs.
//!
//! The inputs are rounded to f32 where an implementation holds them in f32 (as a scene does),
//! so an error includes that rounding. The error of a color is its largest channel
//! difference, absolute where the expected channel is at most 1 and relative above (the
//! `kc = 0` case at the light reaches 1e6).

use glam::{DVec3, Vec3};
use lighting_math::SurfacePoint;
use lighting_math::{
    AmbientLight, Attenuation, DirectionalLight, Light, Material, PointLight, SpecularModel, SpotCone,
    SpotLight,
};
use shading_cpu::light_lanes::{shade_lanes, Power, Vec3Lanes, LANES};

/// One evaluation, in f64.
#[derive(Clone, Debug)]
pub struct Case {
    /// What it tests.
    pub name: String,
    /// The lights.
    pub lights: Vec<Light<DVec3>>,
    /// The material.
    pub material: Material<DVec3>,
    /// Phong or Blinn-Phong.
    pub specular: SpecularModel,
    /// `e`.
    pub eye: DVec3,
    /// `p`.
    pub point: DVec3,
    /// `n` (any length).
    pub normal: DVec3,
    /// `C`.
    pub color: DVec3,
}

/// A case's expected value and the three measured errors.
#[derive(Clone, Debug)]
pub struct Measured {
    /// lighting-math in f64.
    pub expected: DVec3,
    /// lighting-math in f32, world coordinates.
    pub math: f64,
    /// shading-cpu's kernel, relative to the object's centre.
    pub cpu: f64,
    /// shading-gpu's WGSL, relative to the object's centre (`None` without an adapter).
    pub gpu: Option<f64>,
}

/// 1/255: one step of an 8-bit channel.
pub const ONE_LEVEL: f64 = 1.0 / 255.0;

fn point_light(position: DVec3, attenuation: (f64, f64, f64)) -> Light<DVec3> {
    Light::Point(PointLight {
        position,
        attenuation: Attenuation::new(attenuation.0, attenuation.1, attenuation.2).unwrap(),
        la: DVec3::ZERO,
        ld: DVec3::new(0.8, 0.7, 0.6),
        ls: DVec3::ONE,
    })
}

fn ambient() -> Light<DVec3> {
    Light::Ambient(AmbientLight::new(DVec3::splat(0.1)).unwrap())
}

fn material(shininess: f64) -> Material<DVec3> {
    Material {
        ka: DVec3::splat(0.2),
        kd: DVec3::new(0.6, 0.4, 0.3),
        ks: DVec3::splat(0.5),
        shininess,
        ..Material::default()
    }
}

/// A generic configuration: a point at `offset + (0.1, 0.2, 0.3)` facing `(1, 2, 3)`, a point
/// light and the eye a few units away (the whole shifted by `offset`).
fn generic(name: &str, offset: DVec3, shininess: f64) -> Case {
    Case {
        name: name.into(),
        lights: vec![ambient(), point_light(offset + DVec3::new(1.5, 2.0, 3.0), (1.0, 0.05, 0.01))],
        material: material(shininess),
        specular: SpecularModel::Phong,
        eye: offset + DVec3::new(0.5, 1.0, 4.0),
        point: offset + DVec3::new(0.1, 0.2, 0.3),
        normal: DVec3::new(1.0, 2.0, 3.0).normalize(),
        color: DVec3::new(1.0, 0.9, 0.8),
    }
}

/// The eye at the half-intensity point of the highlight: the angle `δ` between `r` and `v`
/// with `cos(δ)^α = 1/2` (about the normal tilted in 3D). The hardest case for a large
/// exponent: an error `ε` in `cos δ` becomes `α·ε` in `S`.
pub fn highlight_edge(shininess: f64) -> Case {
    let n = DVec3::new(1.0, 2.0, 3.0).normalize();
    let p = DVec3::new(0.3, 0.2, 0.7);
    let tangent = n.cross(DVec3::Z).normalize();
    let l = (n + tangent * 0.8).normalize();
    let r = n * (2.0 * n.dot(l)) - l;
    let delta = 0.5f64.powf(1.0 / shininess).acos();
    // Turn r by δ about an axis perpendicular to it.
    let axis = r.cross(n).normalize();
    let v = r * delta.cos() + axis.cross(r) * delta.sin();
    Case {
        name: format!("α = {shininess:e}, the highlight's half-intensity point (S = 1/2)"),
        lights: vec![ambient(), point_light(p + l * 3.0, (1.0, 0.0, 0.0))],
        material: material(shininess),
        specular: SpecularModel::Phong,
        eye: p + v * 4.0,
        point: p,
        normal: n,
        color: DVec3::ONE,
    }
}

/// The point light `distance` from the surface, along a tilted normal.
pub fn near_light(distance: f64) -> Case {
    let n = DVec3::new(1.0, 1.0, 1.0).normalize();
    let p = DVec3::new(0.3, 0.2, 0.7);
    let mut case = generic(&format!("light {distance:e} from the surface"), DVec3::ZERO, 32.0);
    case.point = p;
    case.normal = n;
    case.lights = vec![ambient(), point_light(p + n * distance, (1.0, 0.0, 0.0))];
    case
}

/// The generic case shifted to world coordinates of magnitude `offset` (an integer): the
/// light and the eye at integer offsets from it (exact in f32 up to 2²⁴, as a scene file
/// holds them), the surface point not (an interpolated point never is).
pub fn far_from_origin(offset: f64) -> Case {
    let shift = DVec3::splat(offset);
    let mut case = generic(&format!("world coordinates {offset:e}"), shift, 32.0);
    case.lights[1] = point_light(shift + DVec3::new(2.0, 2.0, 3.0), (1.0, 0.05, 0.01));
    case.eye = shift + DVec3::new(1.0, 1.0, 4.0);
    case
}

/// Every case of the table.
pub fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for shininess in [0.0, 1e-6] {
        let name = if shininess == 0.0 { "α = 0".to_string() } else { format!("α = {shininess:e}") };
        out.push(generic(&name, DVec3::ZERO, shininess));
    }
    for shininess in [1e4, 1e6] {
        out.push(highlight_edge(shininess));
    }
    out.push(near_light(1e-7));
    let mut far = generic("light 1e25 away", DVec3::ZERO, 32.0);
    far.lights[1] = point_light(far.point + DVec3::new(1.0, 2.0, 2.5).normalize() * 1e25, (1.0, 0.0, 0.0));
    out.push(far);
    let mut far_attenuated = generic("light 1e25 away, kq = 1", DVec3::ZERO, 32.0);
    far_attenuated.lights[1] =
        point_light(far_attenuated.point + DVec3::new(1.0, 2.0, 2.5).normalize() * 1e25, (1.0, 0.0, 1.0));
    out.push(far_attenuated);
    let mut kc_zero = generic("kc = 0 (kl = 1), d ≈ 3.5", DVec3::ZERO, 32.0);
    kc_zero.lights[1] = point_light(DVec3::new(1.5, 2.0, 3.0), (0.0, 1.0, 0.0));
    out.push(kc_zero);
    let mut at_light = generic("kc = 0, the light at the point (f_att = 1e6)", DVec3::ZERO, 32.0);
    at_light.lights[1] = point_light(at_light.point, (0.0, 1.0, 0.0));
    out.push(at_light);
    // Grazing: l at 89.99° from n; in the tangent plane: n·l = 0 exactly, with the eye where
    // the (absent) highlight would be.
    let n = DVec3::new(1.0, 2.0, 3.0).normalize();
    let tangent = n.cross(DVec3::Z).normalize();
    let grazing_angle = 89.99_f64.to_radians();
    let mut grazing = generic("grazing light, 89.99°", DVec3::ZERO, 32.0);
    let l = n * grazing_angle.cos() + tangent * grazing_angle.sin();
    grazing.lights[1] = point_light(grazing.point + l * 3.0, (1.0, 0.0, 0.0));
    out.push(grazing);
    let mut tangent_plane = generic("light in the tangent plane, eye at the mirror", DVec3::ZERO, 32.0);
    tangent_plane.lights[1] = point_light(tangent_plane.point + tangent * 3.0, (1.0, 0.0, 0.0));
    tangent_plane.eye = tangent_plane.point - tangent * 4.0 + n * 1e-3;
    out.push(tangent_plane);
    let mut eye_at_surface = generic("the eye at the surface", DVec3::ZERO, 32.0);
    eye_at_surface.eye = eye_at_surface.point;
    out.push(eye_at_surface);
    for length in [1e-30, 1e30] {
        let mut case = generic(&format!("normal of length {length:e}"), DVec3::ZERO, 32.0);
        case.normal *= length;
        out.push(case);
    }
    let mut spot = generic("spot light, at its cone's soft edge", DVec3::ZERO, 32.0);
    let to_point = (spot.point - DVec3::new(1.5, 2.0, 3.0)).normalize();
    let axis = (to_point + tangent * 0.3).normalize();
    spot.lights[1] = Light::Spot(SpotLight {
        position: DVec3::new(1.5, 2.0, 3.0),
        direction: axis,
        cone: SpotCone::from_degrees(20.0, 10.0, 2.0).unwrap(),
        attenuation: Attenuation::new(1.0, 0.0, 0.01).unwrap(),
        la: DVec3::ZERO,
        ld: DVec3::ONE,
        ls: DVec3::ONE,
    });
    out.push(spot);
    let mut directional = generic("directional light", DVec3::ZERO, 32.0);
    directional.lights[1] = Light::Directional(DirectionalLight {
        direction: DVec3::new(-1.0, -1.5, -2.0).normalize(),
        la: DVec3::ZERO,
        ld: DVec3::ONE,
        ls: DVec3::ONE,
    });
    out.push(directional);
    for offset in [1e6, 1e7] {
        out.push(far_from_origin(offset));
    }
    out
}

/// The error measure of the module's docs.
pub fn error(got: Vec3, expected: DVec3) -> f64 {
    let got = got.as_dvec3();
    (0..3)
        .map(|c| {
            let (g, e) = (got[c], expected[c]);
            if g.is_nan() != e.is_nan() {
                f64::INFINITY
            } else if e.is_nan() {
                0.0
            } else {
                (g - e).abs() / e.abs().max(1.0)
            }
        })
        .fold(0.0, f64::max)
}

/// lighting-math in f64: the expected value.
pub fn expected(case: &Case) -> DVec3 {
    lighting_math::shade(
        &case.material,
        &case.lights,
        case.specular,
        SurfacePoint::new(case.point, case.normal, case.color),
        case.eye,
    )
}

/// lighting-math in f32 on the inputs rounded as given.
pub fn math_f32(case: &Case) -> Vec3 {
    let lights: Vec<Light> = case.lights.iter().map(Light::convert).collect();
    lighting_math::shade(
        &case.material.convert(),
        &lights,
        case.specular,
        SurfacePoint::new(case.point.as_vec3(), case.normal.as_vec3(), case.color.as_vec3()),
        case.eye.as_vec3(),
    )
}

/// The centre of the object the case's point belongs to: its nearest integer coordinates
/// (an object of unit size around the point).
pub fn center(case: &Case) -> DVec3 {
    case.point.round()
}

/// The lights of `case` shifted to the object's centre in f64, then rounded (as the
/// renderers do).
pub fn relative_lights(case: &Case) -> Vec<Light> {
    case.lights.iter().map(|l| l.convert::<glam::Vec3>().relative_to(center(case))).collect()
}

/// shading-cpu's per-pixel kernel on inputs relative to the object's centre.
pub fn cpu(case: &Case) -> Vec3 {
    let lights = lighting_math::LightSet::new(&relative_lights(case));
    let material: Material = case.material.convert();
    let point = (case.point - center(case)).as_vec3();
    let eye = (case.eye - center(case)).as_vec3();
    let splat = |v: Vec3| Vec3Lanes { x: [v.x; LANES], y: [v.y; LANES], z: [v.z; LANES] };
    let (p, n, c) = (splat(point), splat(case.normal.as_vec3()), splat(case.color.as_vec3()));
    let mut out = Vec3Lanes::default();
    let power = Power::new(material.shininess);
    let kernel = match case.specular {
        SpecularModel::Phong => shade_lanes::<true, true, false>,
        SpecularModel::BlinnPhong => shade_lanes::<true, true, true>,
        other => panic!("the stability cases name no {other:?} kernel"),
    };
    kernel(&lights, (&material, material.emission), power, eye.into(), &p, &n, &c, LANES, &mut out);
    out.get(0)
}

/// shading-gpu's WGSL `shade` on inputs relative to the object's centre.
pub fn gpu(gpu: &shading_gpu::GpuRenderer, cases: &[Case]) -> Result<Vec<Vec3>, shading_gpu::GpuError> {
    let mut out = Vec::with_capacity(cases.len());
    for case in cases {
        let shade_case = shading_gpu::ShadeCase {
            material: case.material.convert(),
            point: (case.point - center(case)).as_vec3(),
            normal: case.normal.as_vec3(),
            color: case.color.as_vec3(),
        };
        let eye = (case.eye - center(case)).as_vec3();
        out.extend(gpu.evaluate(&relative_lights(case), eye, case.specular, &[shade_case])?);
    }
    Ok(out)
}

/// Measures every case (the GPU column where `renderer` is given).
pub fn measure(cases: &[Case], renderer: Option<&shading_gpu::GpuRenderer>) -> Vec<Measured> {
    let gpu_values = renderer.map(|r| gpu(r, cases).expect("the GPU evaluation"));
    cases
        .iter()
        .enumerate()
        .map(|(i, case)| {
            let expected = expected(case);
            Measured {
                expected,
                math: error(math_f32(case), expected),
                cpu: error(cpu(case), expected),
                gpu: gpu_values.as_ref().map(|g| error(g[i], expected)),
            }
        })
        .collect()
}

/// The largest value of `parameters` (in order) up to which `measure` stays within 1/255
/// at every step, or `None` when the first already fails.
pub fn domain(parameters: &[f64], mut measure: impl FnMut(f64) -> f64) -> Option<f64> {
    let mut last = None;
    for &p in parameters {
        if measure(p) <= ONE_LEVEL {
            last = Some(p);
        } else {
            break;
        }
    }
    last
}
