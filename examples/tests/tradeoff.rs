//! `tradeoff --quick` (the CI sweep) writes the three files with one row per configuration,
//! errors that rank the models as they should, and `--budget` answers from its CSV.

use std::path::PathBuf;
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ilumina-tradeoff-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tradeoff(arguments: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_tradeoff")).args(arguments).output().unwrap()
}

#[test]
fn quick_sweep_writes_the_three_files_and_answers_budgets() {
    let out = temp_dir("quick");
    let start = std::time::Instant::now();
    let run = tradeoff(&["--quick", "--out", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    eprintln!("tradeoff --quick took {:.1} s", start.elapsed().as_secs_f64());
    let text = std::fs::read_to_string(out.join("tradeoff.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(ilumina::tradeoff::CSV_HEADER));
    let rows = ilumina::tradeoff::parse_csv(&text).unwrap();
    // 3 surfaces × 5 models × (f32, f64) × 2 viewers × 2 sample counts × 2 light counts on the
    // CPU, and the f32 half again on the GPU where an adapter exists.
    let cpu = rows.iter().filter(|r| r.config.backend == ilumina::tradeoff::Backend::Cpu).count();
    let gpu = rows.len() - cpu;
    assert_eq!(cpu, 240);
    assert!(gpu == 0 || gpu == 120, "{gpu} GPU rows");
    if std::env::var_os(shading_gpu::REQUIRE_ADAPTER_VARIABLE).is_some() {
        assert_eq!(gpu, 120, "the GPU rows are required");
    }
    let infinite = |r: &&ilumina::tradeoff::Row| r.config.viewer == lighting_math::Viewer::Infinite;
    assert_eq!(rows.iter().filter(infinite).count() * 2, rows.len());
    for r in &rows {
        let e = &r.errors;
        assert!(r.ms > 0.0 && r.ms.is_finite(), "{r:?}");
        assert!(
            e.rmse > 0.0 && e.rmse <= e.max && e.p99 <= e.max && (0.0..=1.0).contains(&e.visible),
            "{r:?}"
        );
    }
    // The models rank as they should: on the 32-segment sphere (1 light, 1 sample, CPU f32),
    // Phong beats Gouraud beats flat.
    let find = |shading: &str| {
        rows.iter()
            .find(|r| {
                r.config.surface == ilumina::tradeoff::Surface::Sphere { segments: 32 }
                    && r.config.model.name() == shading
                    && r.config.samples == 1
                    && r.config.lights == 1
                    && r.config.backend == ilumina::tradeoff::Backend::Cpu
                    && r.config.precision == shading_cpu::Precision::F32
                    && r.config.viewer == lighting_math::Viewer::Local
            })
            .unwrap()
            .errors
            .rmse
    };
    assert!(find("phong") < find("gouraud") && find("gouraud") < find("flat-centroid"));
    // Adaptive is within its budget of Phong, and shades only some triangles per pixel
    // (the highlight and the terminator) where Phong shades them all.
    assert!((find("adaptive") - find("phong")).abs() < lighting_math::DEFAULT_ERROR_BUDGET as f64);
    let shares = |shading: &'static str| {
        rows.iter().filter(move |r| r.config.model.name() == shading).map(|r| r.per_pixel)
    };
    assert!(shares("phong").all(|s| s == 1.0) && shares("gouraud").all(|s| s == 0.0));
    assert!(shares("adaptive").all(|s| (0.0..=1.0).contains(&s)));
    let markdown = std::fs::read_to_string(out.join("tradeoff.md")).unwrap();
    assert!(markdown.contains("sphere, 1 light, phong specular: the Pareto front"), "{markdown}");
    let chart = image::open(out.join("tradeoff.png")).unwrap();
    assert_eq!((chart.width(), chart.height()), (1200, 800));

    // --budget from the CSV: an answer within the budget, or exit 1 when none is.
    let csv = out.join("tradeoff.csv");
    let answer = tradeoff(&["--from", csv.to_str().unwrap(), "--budget", "0.01", "--mesh", "sphere"]);
    let stdout = String::from_utf8_lossy(&answer.stdout);
    assert!(answer.status.success(), "{stdout}");
    assert!(stdout.starts_with("cheapest with Rmse below 0.01: sphere "), "{stdout}");
    // The viewer as one more dimension of --budget.
    let far = tradeoff(&["--from", csv.to_str().unwrap(), "--budget", "0.05", "--viewer", "infinite"]);
    let far_out = String::from_utf8_lossy(&far.stdout);
    assert!(far.status.success() && far_out.contains("infinite viewer"), "{far_out}");
    let none = tradeoff(&["--from", csv.to_str().unwrap(), "--budget", "1e-12"]);
    assert_eq!(none.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&none.stdout).contains("no configuration"));
    // A broken CSV is bad input naming its line.
    let broken = out.join("broken.csv");
    std::fs::write(
        &broken,
        format!("{}\nsphere,phong,8,cpu,f32,phong,local,1,1,fast,0,0,0,0,1\n", ilumina::tradeoff::CSV_HEADER),
    )
    .unwrap();
    let bad = tradeoff(&["--from", broken.to_str().unwrap(), "--budget", "0.1"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("line 2: `fast` is not a number"));
    std::fs::remove_dir_all(&out).ok();
}
