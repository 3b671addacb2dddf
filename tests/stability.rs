//! Numerical stability at the extremes (issue 7, part 3): every case of
//! `support/stability.rs` against lighting-math in f64, for lighting-math's f32 `shade`,
//! shading-cpu's kernel and shading-gpu's WGSL. The bounds are the README's table: within
//! 1/255 everywhere except the documented cases, which have bounds of their own.

use ilumina_tests::stability::{
    cases, domain, error, expected, far_from_origin, highlight_edge, measure, near_light, Case, ONE_LEVEL,
};

/// The documented exceptions: (case name prefix, bound for lighting-math f32, for the CPU
/// kernel, for the GPU), where "within 1/255" does not hold.
const EXCEPTIONS: [(&str, f64, f64, f64); 3] = [
    // α·ε: the f32 cosine's rounding raised to the 10⁶th power.
    ("α = 1e6", 0.02, 0.02, 0.1),
    // S jumps from 0 to ~1 as n·l crosses 0: the sign of a rounding decides (both answers
    // are the equation's, for n·l = ±1e-8). All three round to the exact one today.
    ("light in the tangent plane", 0.51, 0.51, 0.51),
    // World coordinates: lighting-math f32 on absolute positions cancels; the renderers'
    // inputs, relative to the object's centre, do not.
    ("world coordinates", 0.01, 1e-6, 1e-6),
];

#[test]
fn every_case_is_within_its_documented_bound() {
    let renderer = shading_gpu::renderer_for_tests();
    let cases = cases();
    let measured = measure(&cases, renderer.as_ref());
    for (case, m) in cases.iter().zip(&measured) {
        println!(
            "{}: expected {:.4e}, f32 errors: lighting-math {:.1e}, cpu {:.1e}, gpu {:?}",
            case.name,
            m.expected.max_element(),
            m.math,
            m.cpu,
            m.gpu
        );
        let (math_bound, cpu_bound, gpu_bound) = EXCEPTIONS
            .iter()
            .find(|(prefix, ..)| case.name.starts_with(prefix))
            .map_or((ONE_LEVEL, ONE_LEVEL, ONE_LEVEL), |&(_, a, b, c)| (a, b, c));
        assert!(m.math <= math_bound, "{}: lighting-math f32 error {:e} > {math_bound:e}", case.name, m.math);
        assert!(m.cpu <= cpu_bound, "{}: shading-cpu error {:e} > {cpu_bound:e}", case.name, m.cpu);
        if let Some(gpu) = m.gpu {
            assert!(gpu <= gpu_bound, "{}: shading-gpu error {gpu:e} > {gpu_bound:e}", case.name);
        }
    }
}

fn cpu_error(case: &Case) -> f64 {
    error(ilumina_tests::stability::cpu(case), expected(case))
}

fn math_error(case: &Case) -> f64 {
    error(ilumina_tests::stability::math_f32(case), expected(case))
}

#[test]
fn the_f32_domains_of_the_readme() {
    // World coordinates: the CPU kernel stays within 1/255 to 1e7 (object-relative);
    // lighting-math on absolute f32 positions does not reach 1e6.
    let sizes = [1e2, 1e3, 1e4, 3e4, 1e5, 3e5, 1e6, 3e6, 1e7];
    assert_eq!(domain(&sizes, |s| cpu_error(&far_from_origin(s))), Some(1e7));
    let math = domain(&sizes, |s| math_error(&far_from_origin(s))).unwrap();
    assert!((1e4..1e6).contains(&math), "lighting-math f32 within 1/255 up to {math:e}");
    // A light near the surface: relative to the object's centre, the renderers' inputs keep
    // the light's height down to 1e-7 (relative to the eye, 4 units away, they lost it below 1e-6).
    let heights = [1e-1, 1e-3, 1e-5, 1e-6, 1e-7];
    assert_eq!(domain(&heights, |h| cpu_error(&near_light(h))), Some(1e-7));
    // Shininess at the highlight's half-intensity point: within 1/255 to at least 1e5.
    let exponents = [1.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6];
    let alpha = domain(&exponents, |a| cpu_error(&highlight_edge(a))).unwrap();
    assert!(alpha >= 1e5, "within 1/255 only up to α = {alpha:e}");
}
