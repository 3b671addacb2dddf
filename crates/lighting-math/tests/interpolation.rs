//! The Gouraud error bound ([`gouraud_error_bound`]) against the exact difference between
//! per-vertex and per-pixel shading, over the documented domain: it must never be exceeded,
//! and on the meshes the `adaptive` model is for it must be tight enough to be useful. The
//! cases include emission, back faces of two-sided materials and the infinite viewer.

use glam::{DVec3, Vec3};
use ilumina_lighting_math::*;
use proptest::prelude::*;

/// A triangle, its lights, material, specular model and eye.
#[derive(Clone, Debug)]
struct Case {
    triangle: ShadedTriangle,
    lights: Vec<Light>,
    material: Material,
    model: SpecularModel,
    eye: Eye,
}

fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0_f32, -1.0..1.0_f32, -1.0..1.0_f32)
        .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 0.01)
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}
fn color() -> impl Strategy<Value = Vec3> {
    (0.0..10.0_f32, 0.0..10.0_f32, 0.0..10.0_f32).prop_map(|(r, g, b)| Vec3::new(r, g, b))
}
fn log_uniform(low: f32, high: f32) -> impl Strategy<Value = f32> {
    (low.ln()..high.ln()).prop_map(f32::exp)
}
fn shininess() -> impl Strategy<Value = f32> {
    prop_oneof![Just(0.0), 0.0..2.0_f32, 2.0..200.0_f32, 200.0..1e6_f32, Just(1e6)]
}
fn attenuation() -> impl Strategy<Value = Attenuation> {
    (0.0..10.0_f32, 0.0..10.0_f32, 0.0..10.0_f32, 0..8u8).prop_map(|(kc, kl, kq, zeros)| {
        let kc = if zeros & 1 != 0 { 0.0 } else { kc };
        let kl = if zeros & 2 != 0 { 0.0 } else { kl };
        let kq = if zeros & 4 != 0 { 0.0 } else { kq };
        Attenuation::new(kc, kl, kq).unwrap_or(Attenuation::NONE)
    })
}

/// A light placed relative to a triangle at `center` of size `size`: anywhere from half its
/// size to a thousand times it away (or anywhere in the domain's box).
fn place(center: Vec3, size: f32) -> impl Strategy<Value = Vec3> {
    (unit(), log_uniform(0.5, 1000.0), -100.0..100.0_f32, any::<bool>()).prop_map(
        move |(direction, distance, x, relative)| {
            if relative {
                center + direction * distance * size
            } else {
                Vec3::new(x, -x * 0.5, x * 0.25)
            }
        },
    )
}
fn colors() -> impl Strategy<Value = LightColors> {
    (color(), color()).prop_map(|(ld, ls)| LightColors { la: Vec3::ZERO, ld, ls })
}
fn light(center: Vec3, size: f32) -> impl Strategy<Value = Light> {
    prop_oneof![
        (place(center, size), colors(), attenuation())
            .prop_map(|(p, c, k)| PointLight::new(p, c, k).unwrap().into()),
        (unit(), colors()).prop_map(|(d, c)| DirectionalLight::new(d, c).unwrap().into()),
        (
            place(center, size),
            unit(),
            colors(),
            attenuation(),
            0.5..90.0_f32,
            0.0..1.0_f32,
            prop_oneof![Just(0.0), 0.0..50.0_f32]
        )
            .prop_map(move |(p, axis, c, k, cutoff, inner_share, exponent)| {
                // Aim near the triangle so that cones cross it as often as not.
                let aim = (center - p).try_normalize().unwrap_or(Vec3::NEG_Z);
                let direction = (aim + axis * 0.3).try_normalize().unwrap_or(aim);
                let inner = if inner_share > 0.7 { cutoff } else { (cutoff * inner_share).max(0.01) };
                let cone = SpotCone::from_degrees(cutoff, inner, exponent).unwrap();
                SpotLight::new(p, direction, c, k, cone).unwrap().into()
            }),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    let frame = (
        (-100.0..100.0_f32, -100.0..100.0_f32, -100.0..100.0_f32).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
        log_uniform(1e-3, 10.0),
    );
    frame.prop_flat_map(|(center, size)| {
        let corners = (unit(), unit(), unit())
            .prop_map(move |(a, b, c)| [a, b, c].map(|u| center + u * size))
            .prop_filter("not degenerate", |p| {
                (p[1] - p[0]).cross(p[2] - p[0]).length() > 1e-3 * (p[1] - p[0]).length_squared().max(1e-30)
            });
        // Vertex normals: the face's, bent by up to `bend` (0: flat, 1: far apart).
        let normals = (unit(), unit(), unit(), prop_oneof![Just(0.0_f32), 0.0..0.2_f32, 0.0..1.0_f32]);
        let colors = prop_oneof![
            color().prop_map(|c| [c; 3]),
            (color(), color(), color()).prop_map(|(a, b, c)| [a, b, c])
        ];
        let lights = prop::collection::vec(light(center, size), 1..4);
        let emission = prop_oneof![Just(Vec3::ZERO), color()];
        let material =
            (color(), color(), shininess(), emission, any::<bool>()).prop_map(|(kd, ks, a, e, two)| {
                Material { emission: e, two_sided: two, ..Material::new(Vec3::ZERO, kd, ks, a).unwrap() }
            });
        let model = prop_oneof![Just(SpecularModel::Phong), Just(SpecularModel::BlinnPhong)];
        // The local viewer at a point, or the infinite viewer along a direction.
        let eye = (unit(), log_uniform(0.5, 1000.0), any::<bool>()).prop_map(move |(d, k, infinite)| {
            if infinite {
                Eye::infinite(center + d * k * size, center)
            } else {
                Eye::At(center + d * k * size)
            }
        });
        (corners, normals, colors, lights, material, model, eye).prop_map(
            |(positions, (a, b, c, bend), colors, lights, material, model, eye)| {
                let face = (positions[1] - positions[0]).cross(positions[2] - positions[0]).normalize();
                // Where the material is two-sided, the triangle is a back face: the renderers
                // bound it with the normals it is lit with, the negated ones.
                let normals = [a, b, c]
                    .map(|u| (face + u * bend).try_normalize().unwrap_or(face))
                    .map(|n| material.facing_normal(n, true));
                Case { triangle: ShadedTriangle { positions, normals, colors }, lights, material, model, eye }
            },
        )
    })
}

/// The largest difference, over a grid of 231 points and channel by channel, between
/// Gouraud (the corners' exact colours interpolated) and Phong (the equation at the point),
/// both in f64.
fn largest_difference(case: &Case) -> f64 {
    differences(case, 20).into_iter().fold(0.0, |m, (_, d)| m.max(d))
}

/// The difference (as [`largest_difference`]'s) at each point of a grid of `steps` segments an
/// edge, with the point's barycentric weights.
fn differences(case: &Case, steps: u32) -> Vec<([f64; 3], f64)> {
    let lights: Vec<Light<DVec3>> = case.lights.iter().map(|l| l.convert()).collect();
    let material: Material<DVec3> = case.material.convert();
    let t = &case.triangle;
    let p = t.positions.map(|p| p.as_dvec3());
    let n = t.normals.map(|n| n.as_dvec3());
    let c = t.colors.map(|c| c.as_dvec3());
    let eye: Eye<DVec3> = case.eye.convert();
    let at = |position, normal, color| {
        shade(&material, &lights, case.model, SurfacePoint::new(position, normal, color), eye)
    };
    let corners = [0, 1, 2].map(|k| at(p[k], n[k], c[k]));
    let mut out = Vec::new();
    for i in 0..=steps {
        for j in 0..=steps - i {
            let b = [i as f64, j as f64, (steps - i - j) as f64].map(|x| x / steps as f64);
            let mix = |v: [DVec3; 3]| v[0] * b[0] + v[1] * b[1] + v[2] * b[2];
            let phong = at(mix(p), mix(n), mix(c));
            let gouraud = mix(corners);
            let tolerance = 1e-9 * (1.0 + phong.abs().max_element());
            out.push((b, 0.0f64.max((gouraud - phong).abs().max_element() - tolerance)));
        }
    }
    out
}

fn bound(case: &Case) -> f32 {
    gouraud_error_bound(&case.triangle, &case.material, &LightSet::new(&case.lights), case.model, case.eye)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// The bound is never below the true difference, anywhere on the triangle.
    #[test]
    fn the_bound_is_never_exceeded(case in case()) {
        let bound = bound(&case);
        prop_assert!(!bound.is_nan());
        let difference = largest_difference(&case);
        prop_assert!(difference <= bound as f64 * (1.0 + 1e-6), "difference {difference} above the bound {bound}");
        // Subdivided: never above the whole triangle's bound, never below the difference.
        let set = LightSet::new(&case.lights);
        for levels in 1..=3 {
            let refined = refined_gouraud_error_bound(&case.triangle, &case.material, &set, case.model, case.eye, levels);
            prop_assert!(refined <= bound, "level {levels}: {refined} above {bound}");
            prop_assert!(difference <= refined as f64 * (1.0 + 1e-6), "level {levels}: difference {difference} above {refined}");
        }
        // The staged decision never keeps Gouraud where the difference is over the budget.
        for budget in [1.0 / 255.0, 0.02, 0.1] {
            if gouraud_within(&case.triangle, &case.material, &set, case.model, case.eye, budget) {
                prop_assert!(difference <= budget as f64, "kept Gouraud at {difference} over the budget {budget}");
            }
        }
    }

    /// The per-pixel regions keep Gouraud only where the difference is within the budget, and
    /// none are shaded per pixel exactly where the staged decision keeps Gouraud.
    #[test]
    fn the_regions_keep_gouraud_only_within_the_budget(case in case()) {
        let set = LightSet::new(&case.lights);
        let points = differences(&case, 40);
        for budget in [1.0 / 255.0, 0.02, 0.1] {
            let regions = gouraud_regions(&case.triangle, &case.material, &set, case.model, case.eye, budget);
            let within = gouraud_within(&case.triangle, &case.material, &set, case.model, case.eye, budget);
            prop_assert_eq!(regions.is_none(), within, "{:?}", regions);
            for &(b, difference) in &points {
                if !regions.per_pixel_at(b[1] as f32, b[2] as f32) {
                    prop_assert!(difference <= budget as f64, "Gouraud kept at {:?}: {} over the budget {}", b, difference, budget);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Where the regions are subdivided, Phong's colour interpolated from the sub-triangle's
    /// own lit corners (the grid points, exactly) is within the budget of Phong at every point
    /// of a 40-segment grid; and the subdivided regions are some of the per-pixel ones.
    #[test]
    fn subdivided_regions_keep_their_own_corners_within_the_budget(case in case()) {
        let set = LightSet::new(&case.lights);
        let phong = phong_at(&case);
        let k = PerPixelRegions::SEGMENTS;
        let mut grid = vec![DVec3::ZERO; PerPixelRegions::GRID_POINTS as usize];
        for i in 0..=k {
            for j in 0..=k - i {
                let b = [(k - i - j) as f64, i as f64, j as f64].map(|x| x / k as f64);
                grid[PerPixelRegions::grid_point(i, j) as usize] = phong(b);
            }
        }
        let steps = 40;
        for budget in [1.0 / 255.0, 0.02, 0.1] {
            let regions = gouraud_regions(&case.triangle, &case.material, &set, case.model, case.eye, budget);
            let subdivided = subdivided_regions(&case.triangle, &case.material, &set, case.model, case.eye, budget);
            prop_assert_eq!(subdivided.bits() & !regions.bits(), 0);
            if subdivided.is_none() {
                continue;
            }
            for i in 0..=steps {
                for j in 0..=steps - i {
                    let b = [(steps - i - j) as f64, i as f64, j as f64].map(|x| x / steps as f64);
                    let cell = PerPixelRegions::cell_at(b[1] as f32, b[2] as f32);
                    if !subdivided.contains(cell.index) {
                        continue;
                    }
                    let interpolated: DVec3 =
                        (0..3).map(|c| grid[cell.points[c] as usize] * cell.weights[c] as f64).sum();
                    let exact = phong(b);
                    let tolerance = 1e-6 * (1.0 + exact.abs().max_element());
                    let difference = (interpolated - exact).abs().max_element() - tolerance;
                    prop_assert!(
                        difference <= budget as f64,
                        "subdivided region {} at {:?}: {} over the budget {}", cell.index, b, difference, budget
                    );
                }
            }
        }
    }
}

/// Phong's colour on the case's triangle at barycentric weights `b`, in f64.
fn phong_at(case: &Case) -> impl Fn([f64; 3]) -> DVec3 + '_ {
    let lights: Vec<Light<DVec3>> = case.lights.iter().map(|l| l.convert()).collect();
    let material: Material<DVec3> = case.material.convert();
    let t = &case.triangle;
    let (p, n, c) =
        (t.positions.map(|p| p.as_dvec3()), t.normals.map(|n| n.as_dvec3()), t.colors.map(|c| c.as_dvec3()));
    let eye: Eye<DVec3> = case.eye.convert();
    move |b: [f64; 3]| {
        let mix = |v: [DVec3; 3]| v[0] * b[0] + v[1] * b[1] + v[2] * b[2];
        shade(&material, &lights, case.model, SurfacePoint::new(mix(p), mix(n), mix(c)), eye)
    }
}

/// A UV sphere of radius 1 as corner triangles with exact normals.
fn sphere(segments: usize) -> Vec<ShadedTriangle> {
    let rings = segments / 2;
    let point = |i: usize, j: usize| {
        let (theta, phi) = (
            std::f32::consts::PI * j as f32 / rings as f32,
            std::f32::consts::TAU * i as f32 / segments as f32,
        );
        Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin())
    };
    let mut out = Vec::new();
    for j in 0..rings {
        for i in 0..segments {
            let quad = [point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)];
            for corners in [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]] {
                if (corners[1] - corners[0]).cross(corners[2] - corners[0]).length() > 1e-9 {
                    out.push(ShadedTriangle { positions: corners, normals: corners, colors: [Vec3::ONE; 3] });
                }
            }
        }
    }
    out
}

/// How many triangles of the lit half of a 64-segment sphere may be Gouraud-shaded within one
/// 8-bit step, and the median of how far above the true difference the bound is there.
fn sphere_study(material: Material, lights: &[Light]) -> (f64, f64) {
    sphere_study_from(material, lights, Viewer::Local)
}

/// [`sphere_study`] under a viewer model.
fn sphere_study_from(material: Material, lights: &[Light], viewer: Viewer) -> (f64, f64) {
    let set = LightSet::new(lights);
    let position = Vec3::new(0.0, 0.0, 4.0);
    let eye = viewer.eye(position, Vec3::ZERO);
    let (mut visible, mut gouraud, mut ratios) = (0, 0, Vec::new());
    for triangle in sphere(64) {
        let center = (triangle.positions[0] + triangle.positions[1] + triangle.positions[2]) / 3.0;
        if center.dot(position - center) <= 0.0 {
            continue;
        }
        visible += 1;
        let bound = gouraud_error_bound(&triangle, &material, &set, SpecularModel::Phong, eye);
        if gouraud_suffices(bound, DEFAULT_ERROR_BUDGET) {
            gouraud += 1;
            let case = Case { triangle, lights: lights.to_vec(), material, model: SpecularModel::Phong, eye };
            let difference = largest_difference(&case);
            if difference > 1e-4 {
                ratios.push(bound as f64 / difference);
            }
        }
    }
    ratios.sort_by(f64::total_cmp);
    (gouraud as f64 / visible as f64, ratios.get(ratios.len() / 2).copied().unwrap_or(0.0))
}

#[test]
fn on_a_64_segment_sphere_most_triangles_need_no_per_pixel_shading() {
    let diffuse_only = Material::new(Vec3::ZERO, Vec3::new(0.8, 0.2, 0.2), Vec3::ZERO, 60.0).unwrap();
    let shiny = Material::new(Vec3::ZERO, Vec3::new(0.8, 0.2, 0.2), Vec3::splat(0.9), 60.0).unwrap();
    let point = PointLight::new(
        Vec3::new(3.0, 3.0, 4.0),
        LightColors { la: Vec3::ZERO, ld: Vec3::new(0.6, 0.3, 0.3), ls: Vec3::splat(0.5) },
        Attenuation::new(1.0, 0.0, 0.01).unwrap(),
    )
    .unwrap();
    let (share, ratio) = sphere_study(diffuse_only, &[point.into()]);
    println!("diffuse only: {:.1}% Gouraud, bound a median {ratio:.2}× the true difference", share * 100.0);
    assert!(share > 0.8, "{share}");
    assert!(ratio < 4.0, "{ratio}");
    let (share, ratio) = sphere_study(shiny, &[point.into()]);
    println!(
        "with a highlight (α = 60): {:.1}% Gouraud, bound a median {ratio:.2}× the true difference",
        share * 100.0
    );
    assert!(share > 0.6, "{share}");
    let (infinite, ratio) = sphere_study_from(shiny, &[point.into()], Viewer::Infinite);
    println!(
        "infinite viewer: {:.1}% Gouraud, bound a median {ratio:.2}× the true difference",
        infinite * 100.0
    );
    assert!(infinite > 0.6, "{infinite}");
    // The infinite viewer is the local one's limit far away, with v's slope and curvature
    // gone: triangle by triangle its bound is below a distant local eye's. Emission changes
    // no decision.
    let set = LightSet::new(&[point.into()]);
    for triangle in sphere(64) {
        let far =
            gouraud_error_bound(&triangle, &shiny, &set, SpecularModel::Phong, Vec3::new(0.0, 0.0, 1e4));
        let axis = Eye::Toward(Vec3::Z);
        let infinite = gouraud_error_bound(&triangle, &shiny, &set, SpecularModel::Phong, axis);
        assert!(infinite <= far * 1.01 + 1e-9, "{infinite} > {far}");
    }
    let glowing = Material { emission: Vec3::new(0.3, 0.1, 0.0), ..shiny };
    assert_eq!(sphere_study(glowing, &[point.into()]).0, share);
}

#[test]
fn a_light_on_the_triangle_or_a_degenerate_triangle_asks_for_per_pixel_shading() {
    let material = Material::default();
    let triangle = ShadedTriangle {
        positions: [Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: [Vec3::Z; 3],
        colors: [Vec3::ONE; 3],
    };
    let on_it =
        PointLight::new(Vec3::new(0.2, 0.2, 0.0), LightColors::all(Vec3::ONE), Attenuation::NONE).unwrap();
    let lights = LightSet::new(&[on_it.into()]);
    let eye = Vec3::new(0.0, 0.0, 3.0);
    assert!(!gouraud_suffices(
        gouraud_error_bound(&triangle, &material, &lights, SpecularModel::Phong, eye),
        1.0
    ));
    let line = ShadedTriangle { positions: [Vec3::ZERO, Vec3::X, Vec3::X * 2.0], ..triangle };
    assert_eq!(gouraud_error_bound(&line, &material, &lights, SpecularModel::Phong, eye), f32::INFINITY);
    let cancelling = ShadedTriangle { normals: [Vec3::Z, -Vec3::Z, Vec3::Z], ..triangle };
    assert_eq!(
        gouraud_error_bound(&cancelling, &material, &lights, SpecularModel::Phong, eye),
        f32::INFINITY
    );
}

/// The property test above is not vacuous: a good share of its cases get a finite bound
/// small enough to matter (below 0.1), where an error in the bound would show.
#[test]
fn the_property_cases_often_have_a_useful_bound() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = case();
    let cases = 2000;
    let useful = (0..cases)
        .filter(|_| {
            let case = strategy.new_tree(&mut runner).expect("a case").current();
            bound(&case) < 0.1
        })
        .count();
    println!("{useful} of {cases} cases have a bound below 0.1");
    assert!(useful * 5 > cases, "{useful} of {cases}");
}

/// How tight the bound is: its ratio to the true difference over the property test's cases
/// (where both are finite and the difference is above 1e-6), and on the speed issue's (#30)
/// hard case, a 64-segment sphere with a tight highlight (α = 120) from a close point light:
/// the share of visible triangles the bound sends per pixel against the share whose true
/// difference needs it. `cargo test -p ilumina-lighting-math --test interpolation tightness --
/// --nocapture` prints them (docs/results.md, "Adaptive").
#[test]
fn tightness() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = case();
    let (mut ratios, mut refined_ratios) = (Vec::new(), Vec::new());
    for _ in 0..2000 {
        let case = strategy.new_tree(&mut runner).expect("a case").current();
        let (bound, difference) = (bound(&case) as f64, largest_difference(&case));
        if bound.is_finite() && difference > 1e-6 {
            ratios.push(bound / difference);
            let set = LightSet::new(&case.lights);
            let refined =
                refined_gouraud_error_bound(&case.triangle, &case.material, &set, case.model, case.eye, 2);
            refined_ratios.push(refined as f64 / difference);
        }
    }
    ratios.sort_by(f64::total_cmp);
    refined_ratios.sort_by(f64::total_cmp);
    let refined_at = |q: f64| refined_ratios[((refined_ratios.len() - 1) as f64 * q) as usize];
    println!(
        "property cases, two levels: bound / difference median {:.2}, 90th percentile {:.1}",
        refined_at(0.5),
        refined_at(0.9)
    );
    let at = |q: f64| ratios[((ratios.len() - 1) as f64 * q) as usize];
    println!(
        "property cases: {} compared, bound / difference median {:.2}, 90th percentile {:.1}",
        ratios.len(),
        at(0.5),
        at(0.9)
    );
    assert!(at(0.0) >= 1.0 - 1e-6, "the bound is below the difference");
    let material = Material::new(Vec3::ZERO, Vec3::new(0.8, 0.2, 0.2), Vec3::splat(0.9), 120.0).unwrap();
    let point = PointLight::new(
        Vec3::new(1.0, 1.0, 2.0),
        LightColors::all(Vec3::ONE),
        Attenuation::new(1.0, 0.0, 0.05).unwrap(),
    )
    .unwrap();
    let highlight = sphere_decisions(material, &[point.into()]);
    println!(
        "tight highlight: {:.1}% of {} visible triangles per pixel by the bound, {:.1}% by gouraud_within, {:.1}% by the true difference; bound / difference median {:.2}, two levels {:.2}",
        highlight.share(highlight.by_bound),
        highlight.visible,
        highlight.share(highlight.by_decision),
        highlight.share(highlight.by_truth),
        highlight.bound_ratio,
        highlight.refined_ratio
    );
    println!(
        "tight highlight: the area per pixel, in triangles: {:.1} by gouraud_within, {:.1} by gouraud_regions, {:.1} once subdivided, {:.1} by the true difference",
        highlight.by_decision,
        highlight.by_regions,
        highlight.by_subdivision,
        highlight.truth_area
    );
    assert!(highlight.by_subdivision * 3.0 < highlight.by_regions, "subdivision interpolates most regions");
    assert!(
        highlight.by_regions * 1.5 < highlight.by_decision as f64,
        "the regions send far less area per pixel"
    );
    assert!(highlight.by_decision * 3 < highlight.by_bound, "the refinement sends far fewer per pixel");
    // The narrow spot of examples/scenes/bench/adaptive_spot.toml: a 10° hard-edged cone.
    let material = Material::new(Vec3::ZERO, Vec3::new(0.8, 0.2, 0.2), Vec3::splat(0.5), 30.0).unwrap();
    let cone = SpotCone::from_degrees(10.0, 10.0, 8.0).unwrap();
    let spot = SpotLight::new(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::NEG_Z,
        LightColors::all(Vec3::ONE),
        Attenuation::NONE,
        cone,
    )
    .unwrap();
    let narrow = sphere_decisions(material, &[spot.into()]);
    println!(
        "narrow spot: {:.1}% per pixel by the bound, {:.1}% by gouraud_within, {:.1}% by the true difference",
        narrow.share(narrow.by_bound),
        narrow.share(narrow.by_decision),
        narrow.share(narrow.by_truth)
    );
    println!(
        "narrow spot: the area per pixel, in triangles: {} by gouraud_within, {:.1} by gouraud_regions, {:.1} once subdivided, {:.1} by the true difference",
        narrow.by_decision,
        narrow.by_regions,
        narrow.by_subdivision,
        narrow.truth_area
    );
    assert!(narrow.by_subdivision * 3.0 < narrow.by_regions, "subdivision interpolates most regions");
}

/// The visible triangles of a 64-segment sphere seen from `(0, 0, 4)` under `lights`: how many
/// the analytic bound, `gouraud_within` and the true difference send per pixel (at the
/// default budget), and the median bound / difference of the bound and of the two-level one.
struct Decided {
    visible: usize,
    by_bound: usize,
    by_decision: usize,
    by_truth: usize,
    bound_ratio: f64,
    refined_ratio: f64,
    /// The area `gouraud_regions` sends per pixel, in triangles (each sub-triangle `1/64`).
    by_regions: f64,
    /// The area whose true difference needs it, in triangles (the share of a grid's points).
    truth_area: f64,
    /// The area of those regions that [`subdivided_regions`] does not interpolate, in triangles.
    by_subdivision: f64,
}

impl Decided {
    fn share(&self, count: usize) -> f64 {
        100.0 * count as f64 / self.visible as f64
    }
}

fn sphere_decisions(material: Material, lights: &[Light]) -> Decided {
    let set = LightSet::new(lights);
    let eye = Vec3::new(0.0, 0.0, 4.0);
    let mut out = Decided {
        visible: 0,
        by_bound: 0,
        by_decision: 0,
        by_truth: 0,
        bound_ratio: 0.0,
        refined_ratio: 0.0,
        by_regions: 0.0,
        truth_area: 0.0,
        by_subdivision: 0.0,
    };
    let (mut ratios, mut refined) = (Vec::new(), Vec::new());
    for triangle in sphere(64) {
        let center = (triangle.positions[0] + triangle.positions[1] + triangle.positions[2]) / 3.0;
        if center.dot(eye - center) <= 0.0 {
            continue;
        }
        out.visible += 1;
        let bound = gouraud_error_bound(&triangle, &material, &set, SpecularModel::Phong, eye);
        let within =
            gouraud_within(&triangle, &material, &set, SpecularModel::Phong, eye, DEFAULT_ERROR_BUDGET);
        let two_levels =
            refined_gouraud_error_bound(&triangle, &material, &set, SpecularModel::Phong, eye, 2);
        let case = Case {
            triangle,
            lights: lights.to_vec(),
            material,
            model: SpecularModel::Phong,
            eye: eye.into(),
        };
        let regions =
            gouraud_regions(&case.triangle, &material, &set, SpecularModel::Phong, eye, DEFAULT_ERROR_BUDGET);
        out.by_regions += f64::from(regions.count()) / 64.0;
        let subdivided = subdivided_regions(
            &case.triangle,
            &material,
            &set,
            SpecularModel::Phong,
            eye,
            DEFAULT_ERROR_BUDGET,
        );
        out.by_subdivision += f64::from(regions.count() - subdivided.count()) / 64.0;
        let points = differences(&case, 24);
        let over = points.iter().filter(|(_, d)| !gouraud_suffices(*d as f32, DEFAULT_ERROR_BUDGET)).count();
        out.truth_area += over as f64 / points.len() as f64;
        let difference = points.iter().fold(0.0, |m: f64, &(_, d)| m.max(d));
        out.by_bound += usize::from(!gouraud_suffices(bound, DEFAULT_ERROR_BUDGET));
        out.by_decision += usize::from(!within);
        out.by_truth += usize::from(!gouraud_suffices(difference as f32, DEFAULT_ERROR_BUDGET));
        if difference > 1e-5 && bound.is_finite() {
            ratios.push(bound as f64 / difference);
            refined.push(two_levels as f64 / difference);
        }
    }
    for list in [&mut ratios, &mut refined] {
        list.sort_by(f64::total_cmp);
    }
    out.bound_ratio = ratios.get(ratios.len() / 2).copied().unwrap_or(0.0);
    out.refined_ratio = refined.get(refined.len() / 2).copied().unwrap_or(0.0);
    assert!(out.by_bound >= out.by_decision && out.by_decision >= out.by_truth);
    assert!(out.by_regions <= out.by_decision as f64 && out.by_regions >= out.truth_area * 0.9);
    out
}
