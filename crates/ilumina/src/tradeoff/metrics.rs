//! The error metrics of an image against its reference, the measured [`Row`], and the
//! choices made from rows: the Pareto front of time against error, and the cheapest
//! configuration within an error budget.

use glam::DVec3;
use shading_cpu::Framebuffer;

use super::{Backend, Config, Reference};

/// The errors of one image against its reference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    /// Root mean square error over the channels of the compared pixels.
    pub rmse: f64,
    /// The largest channel error.
    pub max: f64,
    /// The 99th percentile of each pixel's largest channel error.
    pub p99: f64,
    /// The share of compared pixels whose largest channel error exceeds 1/255.
    pub visible: f64,
    /// How many pixels were compared.
    pub pixels: usize,
}

/// One measured configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// What was rendered.
    pub config: Config,
    /// Median milliseconds per frame.
    pub ms: f64,
    /// Its errors.
    pub errors: Errors,
    /// The share of the set-up triangles shaded per pixel (1 for Phong, 0 for Gouraud and flat;
    /// for adaptive, as its bound decided: the CPU renderer's count, the same decision the GPU
    /// makes).
    pub per_pixel: f64,
}

/// The errors of `image` (rendered with background [`UNCOVERED`](super::UNCOVERED)) against `reference`.
pub fn errors(image: &Framebuffer, reference: &Reference) -> Errors {
    assert_eq!(
        (image.width(), image.height()),
        (reference.width, reference.height),
        "image and reference sizes"
    );
    let clamp = |c: DVec3| c.clamp(DVec3::ZERO, DVec3::ONE);
    let mut per_pixel = Vec::new();
    let mut squares = 0.0;
    for ((p, r), &full) in image.pixels().iter().zip(&reference.color).zip(&reference.full) {
        if !full || !(p.min_element() >= 0.0) {
            continue;
        }
        let e = (clamp(p.as_dvec3()) - clamp(*r)).abs();
        squares += e.length_squared();
        per_pixel.push(e.max_element());
    }
    let n = per_pixel.len();
    if n == 0 {
        return Errors::default();
    }
    per_pixel.sort_by(f64::total_cmp);
    let p99 = per_pixel[((n as f64 * 0.99).ceil() as usize).clamp(1, n) - 1];
    Errors {
        rmse: (squares / (3 * n) as f64).sqrt(),
        max: per_pixel[n - 1],
        p99,
        visible: per_pixel.iter().filter(|&&e| e > 1.0 / 255.0).count() as f64 / n as f64,
        pixels: n,
    }
}

/// Indices of the rows on the Pareto front of (ms, RMSE): no other row is at least as fast
/// and at least as accurate and strictly better in one. Sorted by time.
pub fn pareto_front(rows: &[Row]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| {
        rows[a].ms.total_cmp(&rows[b].ms).then(rows[a].errors.rmse.total_cmp(&rows[b].errors.rmse))
    });
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in order {
        if rows[i].errors.rmse < best {
            best = rows[i].errors.rmse;
            front.push(i);
        }
    }
    front
}

/// Which error [`cheapest_within`] bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// RMSE.
    Rmse,
    /// The largest error.
    Max,
    /// The 99th percentile.
    P99,
    /// The visible share.
    Visible,
}

impl Metric {
    /// The metric's value in `errors`.
    pub fn of(self, errors: &Errors) -> f64 {
        match self {
            Metric::Rmse => errors.rmse,
            Metric::Max => errors.max,
            Metric::P99 => errors.p99,
            Metric::Visible => errors.visible,
        }
    }
}

/// Which rows [`cheapest_within`] chooses among.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Filter {
    /// `sphere`, `bunny` (any weighting) or a `mesh` column value such as `bunny-area`.
    pub mesh: Option<String>,
    /// The light count.
    pub lights: Option<usize>,
    /// The backend.
    pub backend: Option<Backend>,
    /// The viewer model.
    pub viewer: Option<lighting_math::Viewer>,
}

impl Filter {
    /// Whether `row` passes.
    pub fn admits(&self, row: &Row) -> bool {
        let name = row.config.surface.mesh_name();
        self.mesh.as_deref().is_none_or(|m| name == m || (m == "bunny" && name.starts_with("bunny-")))
            && self.lights.is_none_or(|l| row.config.lights == l)
            && self.backend.is_none_or(|b| row.config.backend == b)
            && self.viewer.is_none_or(|v| row.config.viewer == v)
    }
}

/// The fastest row that `filter` admits whose `metric` is below `budget`.
pub fn cheapest_within<'a>(rows: &'a [Row], metric: Metric, budget: f64, filter: &Filter) -> Option<&'a Row> {
    rows.iter()
        .filter(|r| filter.admits(r))
        .filter(|r| metric.of(&r.errors) < budget)
        .min_by(|a, b| a.ms.total_cmp(&b.ms))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::tradeoff::{Model, Surface, UNCOVERED};
    use crate::Backend;
    use glam::Vec3;
    use lighting_math::SpecularModel;
    use shading_cpu::Precision;

    /// A sphere row with this time and RMSE.
    pub(crate) fn row(ms: f64, rmse: f64) -> Row {
        Row {
            config: Config {
                surface: Surface::Sphere { segments: 8 },
                model: Model::PHONG,
                backend: Backend::Cpu,
                precision: Precision::F32,
                specular: SpecularModel::Phong,
                viewer: lighting_math::Viewer::Local,
                samples: 1,
                lights: 1,
            },
            ms,
            errors: Errors { rmse, ..Errors::default() },
            per_pixel: 1.0,
        }
    }

    #[test]
    fn pareto_front_keeps_the_undominated() {
        let rows =
            [row(1.0, 0.5), row(2.0, 0.1), row(3.0, 0.2), row(0.5, 0.9), row(4.0, 0.01), row(2.0, 0.3)];
        assert_eq!(pareto_front(&rows), vec![3, 0, 1, 4]);
    }

    #[test]
    fn budget_picks_the_fastest_within() {
        let rows = [row(1.0, 0.5), row(2.0, 0.1), row(4.0, 0.01)];
        let all = Filter::default();
        assert_eq!(cheapest_within(&rows, Metric::Rmse, 0.2, &all).map(|r| r.ms), Some(2.0));
        assert_eq!(cheapest_within(&rows, Metric::Rmse, 0.001, &all), None);
        let bunny = Filter { mesh: Some("bunny".into()), ..Filter::default() };
        assert_eq!(cheapest_within(&rows, Metric::Rmse, 0.2, &bunny), None);
        let eight = Filter { lights: Some(8), ..Filter::default() };
        assert_eq!(cheapest_within(&rows, Metric::Rmse, 0.2, &eight), None);
    }

    #[test]
    fn errors_ignore_uncovered_pixels_and_count_visible_ones() {
        let reference = Reference {
            width: 4,
            height: 1,
            color: vec![DVec3::splat(0.5); 4],
            full: vec![true, true, true, false],
        };
        let image = Framebuffer::from_pixels(
            4,
            1,
            vec![Vec3::splat(0.5), Vec3::splat(0.51), Vec3::splat(UNCOVERED), Vec3::ONE],
        )
        .unwrap();
        let e = errors(&image, &reference);
        assert_eq!(e.pixels, 2);
        assert!((e.max - 0.01).abs() < 1e-6);
        assert!((e.visible - 0.5).abs() < 1e-12);
        assert!((e.rmse - (0.01f64.powi(2) * 3.0 / 6.0).sqrt()).abs() < 1e-6);
    }
}
