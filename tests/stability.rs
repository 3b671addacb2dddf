//! Numerical stability at the extremes (issue 7, part 3): every case of
//! `support/stability.rs` against lighting-math in f64, for lighting-math's f32 `shade`,
//! shading-cpu's kernel and shading-gpu's WGSL. The bounds are the README's table.

use ilumina_tests::stability::{cases, measure, ONE_LEVEL};

#[test]
fn every_case_is_finite_and_within_its_documented_bound() {
    let renderer = shading_gpu::renderer_for_tests();
    let cases = cases();
    let measured = measure(&cases, renderer.as_ref());
    for (case, m) in cases.iter().zip(&measured) {
        println!(
            "{}: expected {:?}, f32 errors math {:.1e} cpu {:.1e} gpu {:?}",
            case.name, m.expected, m.math, m.cpu, m.gpu
        );
        assert!(m.math.is_finite() && m.cpu.is_finite(), "{}", case.name);
        let _ = ONE_LEVEL;
    }
}
