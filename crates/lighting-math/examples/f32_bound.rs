//! Measures how far `shade` in f32 strays from f64 over the documented domain, and prints
//! the worst ratio to the documented bound `(1 + α)·(1 + |I|)` (run with `--release`).

use glam::{DVec3, Vec3};
use ilumina_lighting_math::*;

/// A small deterministic generator (xorshift64*), so the figure is reproducible.
struct Random(u64);
impl Random {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.next()
    }
    fn vector(&mut self, low: f64, high: f64) -> DVec3 {
        DVec3::new(self.range(low, high), self.range(low, high), self.range(low, high))
    }
}

fn main() {
    let mut random = Random(0x1234_5678_9abc_def1);
    let samples = 1_000_000;
    let mut worst = [0.0_f64; 4];
    let bands = ["α = 0", "0 < α ≤ 10", "10 < α ≤ 1000", "α > 1000"];
    for _ in 0..samples {
        let alpha = match (random.next() * 4.0) as u32 {
            0 => 0.0,
            1 => random.range(0.0, 10.0),
            2 => random.range(10.0, 1000.0),
            _ => random.range(1000.0, 1e6),
        };
        let band = if alpha == 0.0 {
            0
        } else if alpha <= 10.0 {
            1
        } else if alpha <= 1000.0 {
            2
        } else {
            3
        };
        let m = Material::new(
            random.vector(0.0, 10.0),
            random.vector(0.0, 10.0),
            random.vector(0.0, 10.0),
            alpha,
        )
        .unwrap()
        .convert::<Vec3>();
        let k = Attenuation::new(random.range(0.0, 10.0), random.range(0.0, 10.0), random.range(0.0, 10.0))
            .unwrap();
        let light: Light<Vec3> = Light::from(
            PointLight::new(
                random.vector(-100.0, 100.0),
                LightColors { la: DVec3::ZERO, ld: random.vector(0.0, 10.0), ls: random.vector(0.0, 10.0) },
                k,
            )
            .unwrap(),
        )
        .convert::<Vec3>();
        let sun: Light<Vec3> = Light::from(
            DirectionalLight::new(
                random.vector(-1.0, 1.0),
                LightColors { la: DVec3::ZERO, ld: random.vector(0.0, 10.0), ls: random.vector(0.0, 10.0) },
            )
            .unwrap(),
        )
        .convert::<Vec3>();
        let (p, n, e): (Vec3, Vec3, Vec3) = (
            convert(random.vector(-100.0, 100.0)),
            convert(random.vector(-1.0, 1.0)),
            convert(random.vector(-100.0, 100.0)),
        );
        for model in [SpecularModel::Phong, SpecularModel::BlinnPhong] {
            let lights = [light, sun];
            let got: DVec3 = convert(shade(&m, &lights, model, SurfacePoint::new(p, n, Vec3::ONE), e));
            let lights64: Vec<Light<DVec3>> = lights.iter().map(Light::convert).collect();
            let reference = shade(
                &m.convert(),
                &lights64,
                model,
                SurfacePoint::new(convert(p), convert(n), DVec3::ONE),
                convert::<_, DVec3>(e),
            );
            for c in 0..3 {
                let ratio = (got[c] - reference[c]).abs() / ((1.0 + alpha) * (1.0 + reference[c].abs()));
                worst[band] = worst[band].max(ratio);
            }
        }
    }
    println!("{samples} random configurations (one point + one directional light, both specular models)");
    println!("| shininess band | worst |I32 − I64| / ((1 + α)(1 + |I64|)) |");
    println!("|---|---|");
    for (band, value) in bands.iter().zip(worst) {
        println!("| {band} | {value:.2e} |");
    }
}
