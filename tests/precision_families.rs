//! Issue 17: over families of scenes at the extremes (see `support/families.rs`), the f32
//! renders of both backends are within 1/255 of the f64 equation wherever the f64 image is
//! well conditioned, and the CPU is never less accurate than the GPU.

use ilumina_tests::families::{compare, members, reference, Comparison, ONE_LEVEL};

#[test]
fn f32_renders_match_the_f64_equation_wherever_it_is_well_conditioned() {
    let mut gpu = shading_gpu::renderer_for_tests();
    let mut renderer = shading_cpu::Renderer::new();
    let mut failures = Vec::new();
    let (mut checked, mut worst_cpu, mut worst_gpu) = (0, Comparison::default(), Comparison::default());
    let members = members(120);
    for member in &members {
        let scene = member.scene();
        let reference = reference(&scene);
        let cpu = compare(&renderer.render(&scene).unwrap(), &reference);
        let gpu = gpu.as_mut().map(|g| compare(&g.render(&scene).expect("a GPU render"), &reference));
        checked += cpu.checked;
        if cpu.max > worst_cpu.max {
            worst_cpu = cpu;
        }
        if let Some(g) = gpu {
            worst_gpu = if g.max > worst_gpu.max { g } else { worst_gpu };
        }
        let gpu_text = gpu
            .map_or("no adapter".to_string(), |g| format!("{}/{} off, max {:.2e}", g.off, g.checked, g.max));
        let line = format!(
            "{}: cpu {}/{} off, max {:.2e}; gpu {gpu_text}",
            member.describe(),
            cpu.off,
            cpu.checked,
            cpu.max
        );
        println!("{line}");
        let gpu_fails = gpu.is_some_and(|g| g.off > 0);
        // The CPU may not be less accurate than the GPU beyond one 8-bit step.
        let cpu_worse = gpu.is_some_and(|g| cpu.max > g.max.max(ONE_LEVEL));
        if cpu.off > 0 || gpu_fails || cpu_worse {
            failures.push(line);
        }
    }
    println!(
        "{} members, {checked} well-conditioned pixels; worst cpu {:.2e}, worst gpu {:.2e}",
        members.len(),
        worst_cpu.max,
        worst_gpu.max
    );
    assert!(checked > 100 * members.len(), "too few pixels checked: {checked}");
    assert!(failures.is_empty(), "{} members fail:\n{}", failures.len(), failures.join("\n"));
}
