//! Whole renders at the extremes (issue 17): families of scenes of one lit plane, rendered in
//! f32 by both backends and compared, pixel by pixel, with the equation in f64 at the exact
//! point the pixel centre sees.
//!
//! A [`Family`] member is a square plane (`[−s, s]²`, tilted at random) whose centre is
//! `offset` from the world origin, seen from `eye_distance` along a direction up to 60° off
//! its normal with the field of view that frames it, lit by an ambient light and a point
//! light `light_height` above a point of the plane that is in view. Every input is rounded to
//! f32 as a scene file holds it, and the reference is computed from those f32 values: a ray
//! through the pixel centre (f64, from the camera's own basis), its intersection with the
//! plane and lighting-math's `shade` in f64 there.
//!
//! A pixel is checked where the reference is well conditioned: the plane covers its
//! neighbours (it is not at the plane's edge) and moving the point by 1% of a pixel (the
//! rays through the centre ± 0.01 pixel in x and y) changes the displayed color (clamped to
//! `[0, 1]`) by less than one 8-bit step. There, an f32 render is expected within 1/255.

use glam::{DMat3, DVec3, Vec3};
use lighting_math::{Light, Material, SpecularModel, SurfacePoint};
use scene::{Framebuffer, Scene};

/// One 8-bit step.
pub const ONE_LEVEL: f64 = 1.0 / 255.0;

/// Image size of every render of the suite.
pub const SIZE: (u32, u32) = (64, 48);

/// One member of the family.
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    /// Distance of the plane's centre from the world origin (0 … 1e7).
    pub offset: f64,
    /// Distance of the eye from the plane's centre (1e-2 … 1e7).
    pub eye_distance: f64,
    /// Height of the point light above the plane (1e-9 … 1e3).
    pub light_height: f64,
    /// Half the plane's side (1e-4 … 1e4).
    pub scale: f64,
    /// Seeds the directions (offset, tilt, eye, the light's foot).
    pub seed: u64,
}

impl Family {
    /// Whether a scene file can hold this member: the eye must be distinguishable from the
    /// plane's centre in f32, with 4 digits to spare (at 1e7 from the origin, f32's spacing is
    /// 1, so the eye must be at least 1e4 away).
    pub fn representable(&self) -> bool {
        let spacing = ((self.offset + self.eye_distance) as f32).abs().max(f32::MIN_POSITIVE);
        let ulp = (f32::from_bits(spacing.to_bits() + 1) - spacing) as f64;
        self.eye_distance >= 1e4 * ulp
    }

    /// The scene (from [`Family::toml`], so every number is rounded as a scene file rounds it).
    pub fn scene(&self) -> Scene {
        let text = self.toml();
        scene::parse_scene(&text, std::path::Path::new("family.toml"))
            .unwrap_or_else(|e| panic!("{self:?}: {e}\n{text}"))
    }

    /// The member as a scene file (to reproduce a failure with `render`).
    pub fn toml(&self) -> String {
        let mut random = mesh::Random(self.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
        let mut unit = || loop {
            let v = DVec3::new(
                random.next_f32() as f64 * 2.0 - 1.0,
                random.next_f32() as f64 * 2.0 - 1.0,
                random.next_f32() as f64 * 2.0 - 1.0,
            );
            if (0.1..=1.0).contains(&v.length()) {
                return v.normalize();
            }
        };
        let center = unit() * self.offset;
        let axis = unit();
        let angle = 35.0f64;
        let rotation = DMat3::from_axis_angle(axis, angle.to_radians());
        let normal = rotation * DVec3::Z;
        // The eye up to 60° off the normal.
        let tangent = normal.cross(unit()).normalize();
        let tilt = (0.5 + 0.5 * unit().x) * 60f64.to_radians();
        let toward_eye = normal * tilt.cos() + tangent * tilt.sin();
        let eye = center + toward_eye * self.eye_distance;
        let half_fov = (1.2 * self.scale / self.eye_distance).atan().min(60f64.to_radians());
        // The light above a point of the plane in view.
        let in_view = self.scale.min(self.eye_distance * half_fov.tan() * 0.5);
        let foot = center + rotation * DVec3::new(0.3 * in_view, -0.2 * in_view, 0.0);
        let light = foot + normal * self.light_height;
        let up = if toward_eye.y.abs() > 0.9 { DVec3::X } else { DVec3::Y };
        // Every point of the plane is at least half the eye distance away (the eye is within 60°
        // of its normal): the near plane at a tenth of it cuts nothing.
        let near = self.eye_distance * 0.1;
        let far = (self.eye_distance + 2.0 * self.scale) * 10.0;
        let v = |v: DVec3| format!("[{:e}, {:e}, {:e}]", v.x, v.y, v.z);
        let text = format!(
            "[output]\nwidth = {w}\nheight = {h}\nbackground = [0.0, 0.0, 0.0]\n\
             [camera]\neye = {eye}\ntarget = {target}\nup = {up}\nfov_y = {fov:e}\nnear = {near:e}\nfar = {far:e}\n\
             [[lights]]\ntype = \"ambient\"\ncolor = [0.1, 0.1, 0.1]\n\
             [[lights]]\ntype = \"point\"\nposition = {light}\ndiffuse = [0.9, 0.8, 0.7]\nspecular = [0.6, 0.6, 0.6]\nattenuation = [1.0, 0.0, 0.0]\n\
             [[objects]]\nmesh = \"plane\"\ntranslate = {translate}\nrotate = [{ax:e}, {ay:e}, {az:e}, {angle:e}]\nscale = {scale:e}\n\
             [objects.material]\nambient = [0.3, 0.3, 0.3]\ndiffuse = [0.7, 0.6, 0.5]\nspecular = [0.5, 0.5, 0.5]\nshininess = 32.0\n",
            w = SIZE.0,
            h = SIZE.1,
            eye = v(eye),
            target = v(center),
            up = v(up),
            fov = (2.0 * half_fov).to_degrees(),
            light = v(light),
            translate = v(center),
            ax = axis.x,
            ay = axis.y,
            az = axis.z,
            scale = self.scale,
        );
        text
    }

    /// One line naming the member.
    pub fn describe(&self) -> String {
        format!(
            "offset {:.0e}, eye {:.0e}, light {:.0e} above, scale {:.0e} (seed {})",
            self.offset, self.eye_distance, self.light_height, self.scale, self.seed
        )
    }
}

/// The members: every corner and the middle of the four ranges (3⁴, those a scene file can
/// hold), and `random` more drawn log-uniformly over the ranges.
pub fn members(random: usize) -> Vec<Family> {
    let mut out = Vec::new();
    let mut seed = 1;
    for offset in [0.0, 1e3, 1e7] {
        for eye_distance in [1e-2, 3.0, 1e7] {
            for light_height in [1e-9, 1e-3, 1e3] {
                for scale in [1e-4, 1.0, 1e4] {
                    out.push(Family { offset, eye_distance, light_height, scale, seed });
                    seed += 1;
                }
            }
        }
    }
    let mut draw = mesh::Random(0x5eed_1234_abcd_0001);
    let mut log_uniform = |low: f64, high: f64| {
        let t = draw.next_f32() as f64;
        (low.ln() + t * (high.ln() - low.ln())).exp()
    };
    for _ in 0..random {
        let offset = if log_uniform(1.0, 10.0) < 2.0 { 0.0 } else { log_uniform(1e-3, 1e7) };
        out.push(Family {
            offset,
            eye_distance: log_uniform(1e-2, 1e7),
            light_height: log_uniform(1e-9, 1e3),
            scale: log_uniform(1e-4, 1e4),
            seed,
        });
        seed += 1;
    }
    out.retain(Family::representable);
    out
}

/// The exact reference of the family's scene: per pixel, the displayed color (clamped to
/// `[0, 1]`) of the equation in f64 at the point the pixel centre sees, where it is well
/// conditioned (see the module's docs); `None` elsewhere.
pub fn reference(scene: &Scene) -> Vec<Option<DVec3>> {
    let (width, height) = (scene.output.width, scene.output.height);
    let object = &scene.objects[0];
    let model = object.model.as_dmat4();
    let inverse = model.inverse();
    let normal = (DMat3::from_mat4(model).inverse().transpose() * DVec3::Z).normalize();
    let center = model.transform_point3(DVec3::ZERO);
    let lights: Vec<Light<DVec3>> = scene.lights.iter().map(Light::convert).collect();
    let material: Material<DVec3> = object.parts[0].material.convert();
    let color = object.color.as_dvec3();
    let camera = &scene.camera;
    let eye = camera.eye.as_dvec3();
    let forward = (camera.target.as_dvec3() - eye).normalize();
    let right = forward.cross(camera.up.as_dvec3()).normalize();
    let up = right.cross(forward);
    let tan_half = ((camera.fov_y_degrees as f64).to_radians() * 0.5).tan();
    let aspect = width as f64 / height as f64;
    // The point the ray through (x, y) (in pixels) meets, if it meets the square.
    let hit = |x: f64, y: f64| -> Option<DVec3> {
        let ndc = (x / width as f64 * 2.0 - 1.0, 1.0 - y / height as f64 * 2.0);
        let direction = forward + right * (ndc.0 * tan_half * aspect) + up * (ndc.1 * tan_half);
        let t = (center - eye).dot(normal) / direction.dot(normal);
        let p = eye + direction * t;
        let local = inverse.transform_point3(p);
        (t > 0.0 && local.x.abs() <= 1.0 && local.y.abs() <= 1.0).then_some(p)
    };
    let shade = |p: DVec3| {
        let c = lighting_math::shade(
            &material,
            &lights,
            SpecularModel::Phong,
            SurfacePoint::new(p, normal, color),
            eye,
        );
        c.clamp(DVec3::ZERO, DVec3::ONE)
    };
    let mut out = Vec::with_capacity((width * height) as usize);
    for j in 0..height {
        for i in 0..width {
            let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
            let interior = [(-1.5, -1.5), (1.5, -1.5), (-1.5, 1.5), (1.5, 1.5)]
                .iter()
                .all(|&(dx, dy)| hit(x + dx, y + dy).is_some());
            let value = hit(x, y).filter(|_| interior).and_then(|p| {
                let c = shade(p);
                let moved = [(0.01, 0.0), (-0.01, 0.0), (0.0, 0.01), (0.0, -0.01)];
                let steady = moved.iter().all(|&(dx, dy)| {
                    hit(x + dx, y + dy).is_some_and(|q| (shade(q) - c).abs().max_element() < ONE_LEVEL)
                });
                steady.then_some(c)
            });
            out.push(value);
        }
    }
    out
}

/// How an image compares with the reference over its well-conditioned pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Comparison {
    /// Pixels compared.
    pub checked: usize,
    /// Of those, how many are off by more than 1/255.
    pub off: usize,
    /// The largest channel error (displayed colors).
    pub max: f64,
}

/// Compares `image` (linear, unclamped) with `reference`.
pub fn compare(image: &Framebuffer, reference: &[Option<DVec3>]) -> Comparison {
    let mut c = Comparison::default();
    for (pixel, expected) in image.pixels().iter().zip(reference) {
        let Some(expected) = expected else { continue };
        let got = pixel.clamp(Vec3::ZERO, Vec3::ONE).as_dvec3();
        let error = if got.is_finite() { (got - *expected).abs().max_element() } else { f64::INFINITY };
        c.checked += 1;
        c.max = c.max.max(error);
        c.off += (error > ONE_LEVEL + 1e-9) as usize;
    }
    c
}
