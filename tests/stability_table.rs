//! `cargo run -p ilumina-tests --bin stability`: the numerical-stability table of the README
//! (issue 7, part 3), measured: each extreme case's f64 expected value and the f32 errors of
//! lighting-math, shading-cpu's kernel and shading-gpu's WGSL, then the domain over which
//! each stays within 1/255 (`support/stability.rs`); then whole renders over the families of
//! scenes of `support/families.rs` (issue 17), both backends against the f64 equation.

use ilumina_tests::families::{compare, members, reference, Comparison, ONE_LEVEL};
use ilumina_tests::stability::{
    cases, domain, error, expected, far_from_origin, gpu, highlight_edge, measure, near_light, Case,
};

fn column(value: Option<f64>) -> String {
    match value {
        Some(0.0) => "0".into(),
        Some(v) => format!("{v:.1e}"),
        None => "—".into(),
    }
}

fn main() {
    let renderer = match shading_gpu::GpuRenderer::new() {
        Ok(r) => Some(r),
        Err(e) => {
            eprintln!("*** GPU column skipped: no adapter ({e}) ***");
            None
        }
    };
    let adapter = renderer.as_ref().map_or("no adapter".to_string(), |r| r.context().describe());
    let cases = cases();
    let measured = measure(&cases, renderer.as_ref());
    println!(
        "| case | expected (largest channel) | lighting-math f32 | shading-cpu | shading-gpu ({adapter}) |"
    );
    println!("|---|---|---|---|---|");
    for (case, m) in cases.iter().zip(&measured) {
        println!(
            "| {} | {:.4e} | {} | {} | {} |",
            case.name,
            m.expected.max_element(),
            column(Some(m.math)),
            column(Some(m.cpu)),
            column(m.gpu)
        );
    }
    println!();
    // Domains: how far each implementation goes before an error above 1/255.
    let sweep = |name: &str, parameters: &[f64], make: &dyn Fn(f64) -> Case| {
        let built: Vec<Case> = parameters.iter().map(|&p| make(p)).collect();
        let gpu_values = renderer.as_ref().map(|r| gpu(r, &built).expect("the GPU evaluation"));
        let index = |p: f64| parameters.iter().position(|&q| q == p).unwrap();
        let math = domain(parameters, |p| {
            let c = &built[index(p)];
            error(ilumina_tests::stability::math_f32(c), expected(c))
        });
        let cpu = domain(parameters, |p| {
            let c = &built[index(p)];
            error(ilumina_tests::stability::cpu(c), expected(c))
        });
        let gpu_domain = gpu_values
            .as_ref()
            .map(|g| domain(parameters, |p| error(g[index(p)], expected(&built[index(p)]))));
        println!(
            "| {name} | {} | {} | {} |",
            column(math),
            column(cpu),
            gpu_domain.map_or("—".into(), column)
        );
    };
    println!("| within 1/255 as far as | lighting-math f32 | shading-cpu | shading-gpu |");
    println!("|---|---|---|---|");
    sweep(
        "shininess α, at the highlight's half-intensity point",
        &[1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1e3, 3e3, 1e4, 3e4, 1e5, 3e5, 1e6],
        &highlight_edge,
    );
    sweep(
        "the light as close to the surface as",
        &[1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 1e-9],
        &near_light,
    );
    sweep("world coordinates of this size", &[1e2, 1e3, 1e4, 3e4, 1e5, 3e5, 1e6, 3e6, 1e7], &far_from_origin);
    println!();
    families(renderer);
}

/// One parameter of a family member.
type Parameter = fn(&ilumina_tests::families::Family) -> f64;

/// The family suite: per range of each parameter, members, pixels checked and the worst error
/// of each backend (displayed colors, against the f64 equation where it is well conditioned).
fn families(mut renderer: Option<shading_gpu::GpuRenderer>) {
    let members = members(400);
    let mut cpu = shading_cpu::Renderer::new();
    let results: Vec<(Comparison, Option<Comparison>)> = members
        .iter()
        .map(|m| {
            let scene = m.scene();
            let reference = reference(&scene);
            let c = compare(&cpu.render(&scene).unwrap(), &reference);
            let g = renderer.as_mut().map(|r| compare(&r.render(&scene).expect("a GPU render"), &reference));
            (c, g)
        })
        .collect();
    let within = |c: &Comparison| c.off == 0;
    println!(
        "{} members ({} with every pixel within 1/255 on the CPU, {} on the GPU)",
        members.len(),
        results.iter().filter(|(c, _)| within(c)).count(),
        results.iter().filter(|(_, g)| g.as_ref().is_some_and(within)).count()
    );
    println!();
    println!("| parameter | range | members | pixels checked | worst shading-cpu | worst shading-gpu |");
    println!("|---|---|---|---|---|---|");
    let rows: [(&str, &[f64], Parameter); 4] = [
        ("object offset", &[0.0, 1e-3, 1.0, 1e3, 1e6, 1e7], |m| m.offset),
        ("eye distance", &[1e-2, 1.0, 1e2, 1e4, 1e6, 1e7], |m| m.eye_distance),
        ("light height", &[1e-9, 1e-6, 1e-3, 1.0, 1e3], |m| m.light_height),
        ("object scale (half side)", &[1e-4, 1e-2, 1.0, 1e2, 1e4], |m| m.scale),
    ];
    for (name, edges, value) in rows {
        for (k, range) in edges.windows(2).enumerate() {
            // [low, high), the last range closed.
            let last = k + 2 == edges.len();
            let inside = |v: f64| v >= range[0] && (v < range[1] || (last && v <= range[1] * 1.0001));
            let chosen: Vec<usize> = (0..members.len()).filter(|&i| inside(value(&members[i]))).collect();
            if chosen.is_empty() {
                continue;
            }
            let pixels: usize = chosen.iter().map(|&i| results[i].0.checked).sum();
            let worst_cpu = chosen.iter().map(|&i| results[i].0.max).fold(0.0, f64::max);
            let worst_gpu = chosen
                .iter()
                .map(|&i| results[i].1.map(|g| g.max))
                .try_fold(0.0f64, |a, g| g.map(|g| a.max(g)));
            let gpu_text = worst_gpu.map_or("—".to_string(), |g| format!("{g:.1e}"));
            println!(
                "| {name} | {:.0e} … {:.0e}{} | {} | {pixels} | {worst_cpu:.1e} | {gpu_text} |",
                range[0],
                range[1],
                if last { "" } else { " (excl.)" },
                chosen.len()
            );
        }
    }
    println!();
    println!("(1/255 = {ONE_LEVEL:.1e})");
}
