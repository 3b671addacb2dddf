//! Helpers for the cross-crate tests: paths, golden-image comparison with a diff image on
//! failure, and an exact (f64 ray-cast) reference for a rendered pixel.

pub mod families;
pub mod stability;

use std::path::{Path, PathBuf};

use glam::DVec3;
use scene::Scene;

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Creates the special files the hostile fuzz seeds name, in `dir`: `zero.{bin,png,mtl,obj}`
/// (symbolic links to `/dev/zero`) and `fifo.{bin,png,mtl,obj}` (FIFOs nobody writes to).
pub fn make_special_files(dir: &Path) {
    for extension in ["bin", "png", "mtl", "obj"] {
        let zero = dir.join(format!("zero.{extension}"));
        if std::fs::symlink_metadata(&zero).is_err() {
            std::os::unix::fs::symlink("/dev/zero", &zero).expect("a link to /dev/zero");
        }
        let fifo = dir.join(format!("fifo.{extension}"));
        if std::fs::symlink_metadata(&fifo).is_err() {
            let made = std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
            assert!(made.success(), "mkfifo {}", fifo.display());
        }
    }
}

/// The memory budget the fuzzer and its replay load within: 256 MiB, rendering counted.
pub fn fuzz_budget() -> mesh::Budget {
    mesh::Budget::new(256 << 20).with_triangle_cost(scene::TRIANGLE_BYTES)
}

/// Where failing comparisons leave their diff images.
pub fn failure_dir() -> PathBuf {
    root().join("target/golden-diffs")
}

/// How two 8-bit images compare.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// Pixels compared.
    pub pixels: usize,
    /// Pixels whose largest channel difference is at most the tolerance.
    pub within: usize,
    /// Largest channel difference anywhere.
    pub max: u8,
}

impl Comparison {
    /// Share of pixels within the tolerance.
    pub fn share(&self) -> f64 {
        self.within as f64 / self.pixels.max(1) as f64
    }
}

/// Compares `image` with `expected` pixel by pixel: a pixel is within when every channel
/// differs by at most `tolerance` levels. On failure (share below `min_share`), writes
/// `target/golden-diffs/<name>.png`: actual | expected | differences (×8, red beyond the
/// tolerance), and returns a message naming it.
pub fn compare(
    name: &str,
    image: &image::RgbImage,
    expected: &image::RgbImage,
    tolerance: u8,
    min_share: f64,
) -> Result<Comparison, String> {
    if image.dimensions() != expected.dimensions() {
        return Err(format!(
            "{name}: size {:?} differs from the golden's {:?}",
            image.dimensions(),
            expected.dimensions()
        ));
    }
    let (w, h) = image.dimensions();
    let mut diff = image::RgbImage::new(w, h);
    let mut comparison = Comparison { pixels: (w * h) as usize, within: 0, max: 0 };
    for (x, y, a) in image.enumerate_pixels() {
        let b = expected.get_pixel(x, y);
        let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
        comparison.max = comparison.max.max(d);
        if d <= tolerance {
            comparison.within += 1;
            diff.put_pixel(x, y, image::Rgb([d.saturating_mul(8); 3]));
        } else {
            diff.put_pixel(x, y, image::Rgb([255, 0, 0]));
        }
    }
    if comparison.share() >= min_share {
        return Ok(comparison);
    }
    let dir = failure_dir();
    std::fs::create_dir_all(&dir).ok();
    let mut sheet = image::RgbImage::new(3 * w, h);
    for (x, y, p) in image.enumerate_pixels() {
        sheet.put_pixel(x, y, *p);
        sheet.put_pixel(x + w, y, *expected.get_pixel(x, y));
        sheet.put_pixel(x + 2 * w, y, *diff.get_pixel(x, y));
    }
    let path = dir.join(format!("{name}.png"));
    sheet.save(&path).ok();
    Err(format!(
        "{name}: only {:.3}% of pixels within {tolerance}/255 (need {:.3}%), max difference {}; diff image: {}",
        100.0 * comparison.share(),
        100.0 * min_share,
        comparison.max,
        path.display()
    ))
}

/// A ray-mesh hit in world space, in f64.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// Which object.
    pub object: usize,
    /// Which triangle of its mesh.
    pub triangle: usize,
    /// Barycentric weights of its three vertices (object-space, so perspective-correct).
    pub weights: [f64; 3],
    /// Ray parameter.
    pub distance: f64,
}

/// The primary ray through pixel `(x, y)`'s centre: origin and direction in world space.
pub fn pixel_ray(scene: &Scene, x: u32, y: u32) -> (DVec3, DVec3) {
    scene.camera.ray(scene.output.width, scene.output.height, x as f64 + 0.5, y as f64 + 0.5)
}

/// The nearest hit of a ray with the scene's triangles (Möller–Trumbore, f64).
pub fn cast(scene: &Scene, origin: DVec3, direction: DVec3) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for (o, object) in scene.objects.iter().enumerate() {
        let model = object.model.as_dmat4();
        let world: Vec<DVec3> =
            object.mesh.positions.iter().map(|p| model.transform_point3(p.as_dvec3())).collect();
        for t in 0..object.mesh.triangle_count() {
            let [a, b, c] = object.mesh.triangle(t).map(|i| world[i]);
            let (e1, e2) = (b - a, c - a);
            let p = direction.cross(e2);
            let det = e1.dot(p);
            if det.abs() < 1e-14 {
                continue;
            }
            let s = origin - a;
            let u = s.dot(p) / det;
            let q = s.cross(e1);
            let v = direction.dot(q) / det;
            let distance = e2.dot(q) / det;
            if u < 0.0 || v < 0.0 || u + v > 1.0 || distance <= 0.0 {
                continue;
            }
            if best.is_none_or(|b| distance < b.distance) {
                best = Some(Hit { object: o, triangle: t, weights: [1.0 - u - v, u, v], distance });
            }
        }
    }
    best
}

/// Loads a scene relative to the repository root.
pub fn load(relative: &str) -> Scene {
    scene::load_scene(&root().join(relative)).unwrap_or_else(|e| panic!("{e}"))
}
