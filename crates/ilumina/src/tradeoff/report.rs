//! The study's outputs: rows grouped by scene, `tradeoff.csv` (written and read back),
//! `tradeoff.md` (the Pareto front and every row) and `tradeoff.png` (time against error).

use std::fmt::Write as _;
use std::path::Path;

use lighting_math::SpecularModel;
use mesh::Weighting;
use shading_cpu::Precision;

use super::{pareto_front, Backend, Config, Errors, Filter, Model, Row, Surface};

/// The scene a row measures, for grouping: `sphere` or `bunny`, its light count and
/// specular model. Errors and times compare only within a scene.
pub fn scene_label(config: &Config) -> String {
    let kind = match config.surface {
        Surface::Sphere { .. } => "sphere",
        Surface::Bunny { .. } => "bunny",
    };
    let plural = if config.lights == 1 { "" } else { "s" };
    format!("{kind}, {} light{plural}, {} specular", config.lights, config.specular)
}

/// The rows grouped by [`scene_label`], in first-seen order.
pub fn groups(rows: &[Row]) -> Vec<(String, Vec<usize>)> {
    let mut out: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        let label = scene_label(&r.config);
        match out.iter_mut().find(|(l, _)| *l == label) {
            Some((_, members)) => members.push(i),
            None => out.push((label, vec![i])),
        }
    }
    out
}

/// The CSV header.
pub const CSV_HEADER: &str =
    "mesh,shading,segments,backend,precision,specular,viewer,samples,lights,ms,rmse,max,p99,visible,per_pixel";

/// The configuration columns shared by the CSV and the Markdown table: mesh, shading,
/// segments, backend, precision, specular, viewer, samples, lights.
fn config_columns(c: &Config) -> [String; 9] {
    [
        c.surface.mesh_name(),
        c.model.name().into(),
        c.surface.segments(),
        c.backend.name().into(),
        c.precision.name().into(),
        c.specular.name().into(),
        c.viewer.name().into(),
        c.samples.to_string(),
        c.lights.to_string(),
    ]
}

/// `tradeoff.csv`: one row per configuration.
pub fn csv(rows: &[Row]) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for r in rows {
        let e = &r.errors;
        let _ = writeln!(
            out,
            "{},{:.4},{:.6e},{:.6e},{:.6e},{:.6},{:.4}",
            config_columns(&r.config).join(","),
            r.ms,
            e.rmse,
            e.max,
            e.p99,
            e.visible,
            r.per_pixel
        );
    }
    out
}

/// Reads rows back from [`csv`]'s text; an error names the line.
pub fn parse_csv(text: &str) -> Result<Vec<Row>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header.trim() == CSV_HEADER => {}
        _ => return Err(format!("line 1: expected the header `{CSV_HEADER}`")),
    }
    let mut rows = Vec::new();
    for (index, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let at = |m: String| format!("line {}: {m}", index + 1);
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 15 {
            return Err(at(format!("expected 15 fields, found {}", f.len())));
        }
        let number =
            |i: usize| f[i].trim().parse::<f64>().map_err(|_| at(format!("`{}` is not a number", f[i])));
        let surface = match f[0] {
            "sphere" => Surface::Sphere {
                segments: f[2].parse().map_err(|_| at(format!("`{}` is not a segment count", f[2])))?,
            },
            "bunny-uniform" => Surface::Bunny { weighting: Weighting::Uniform },
            "bunny-area" => Surface::Bunny { weighting: Weighting::Area },
            "bunny-angle" => Surface::Bunny { weighting: Weighting::Angle },
            other => return Err(at(format!("unknown mesh `{other}`"))),
        };
        let model = Model::all()
            .into_iter()
            .find(|m| m.name() == f[1])
            .ok_or_else(|| at(format!("unknown shading `{}`", f[1])))?;
        let backend = [Backend::Cpu, Backend::Gpu]
            .into_iter()
            .find(|b| b.name() == f[3])
            .ok_or_else(|| at(format!("unknown backend `{}`", f[3])))?;
        let precision = Precision::ALL
            .into_iter()
            .find(|p| p.name() == f[4])
            .ok_or_else(|| at(format!("unknown precision `{}`", f[4])))?;
        let specular = SpecularModel::ALL
            .into_iter()
            .find(|s| s.name() == f[5])
            .ok_or_else(|| at(format!("unknown specular model `{}`", f[5])))?;
        let viewer =
            lighting_math::Viewer::from_name(f[6]).ok_or_else(|| at(format!("unknown viewer `{}`", f[6])))?;
        let config = Config {
            surface,
            model,
            backend,
            precision,
            specular,
            viewer,
            samples: number(7)? as u32,
            lights: number(8)? as usize,
        };
        let errors =
            Errors { rmse: number(10)?, max: number(11)?, p99: number(12)?, visible: number(13)?, pixels: 0 };
        rows.push(Row { config, ms: number(9)?, errors, per_pixel: number(14)? });
    }
    Ok(rows)
}

/// `tradeoff.md`: how it was measured, the Pareto front, and every row.
pub fn markdown(rows: &[Row], machine: &str, width: u32, height: u32) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Speed against accuracy\n");
    let _ = writeln!(
        out,
        "{width}×{height}, {machine}. Time: median ms per frame (as `render --bench`). Error: against the \
         exact reference (16 samples a pixel; see `crates/ilumina/src/tradeoff/reference.rs`), over the pixels both cover \
         fully, colors clamped to [0, 1]. `visible`: share of pixels off by more than 1/255. `per pixel`: share \
         of the triangles shaded per pixel (adaptive: as its error bound decides, budget 1/255).\n"
    );
    for (label, members) in groups(rows) {
        let group: Vec<Row> = members.iter().map(|&i| rows[i].clone()).collect();
        let _ =
            writeln!(out, "## {label}: the Pareto front (nothing else is both faster and more accurate)\n");
        table(&mut out, pareto_front(&group).iter().map(|&i| &group[i]));
        out.push('\n');
    }
    let _ = writeln!(out, "## Every configuration\n");
    table(&mut out, rows.iter());
    out
}

fn table<'a>(out: &mut String, rows: impl Iterator<Item = &'a Row>) {
    let _ = writeln!(
        out,
        "| mesh | shading | segments | backend | precision | specular | viewer | samples | lights | ms | rmse | max | p99 | visible | per pixel |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let e = &r.errors;
        let _ = writeln!(
            out,
            "| {} | {:.2} | {:.2e} | {:.2e} | {:.2e} | {:.1}% | {:.0}% |",
            config_columns(&r.config).join(" | "),
            r.ms,
            e.rmse,
            e.max,
            e.p99,
            e.visible * 100.0,
            r.per_pixel * 100.0
        );
    }
}

/// The chart's panels: the sphere and the bunny, with 1 and with 8 lights (Phong specular).
pub const PANELS: [(&str, usize); 4] = [("sphere", 1), ("sphere", 8), ("bunny", 1), ("bunny", 8)];

/// `tradeoff.png`: time against RMSE, log-log, one panel per scene of [`PANELS`] (Phong
/// specular): every configuration a dot in its model's color (a triangle for the infinite
/// viewer), each model's own Pareto front
/// a line, the panel's overall front ringed in black.
pub fn plot(rows: &[Row], path: &Path, width: u32, height: u32) -> Result<(), String> {
    use plotters::prelude::*;
    plotters::style::register_font("sans-serif", FontStyle::Normal, crate::FONT)
        .map_err(|_| "cannot register the chart's font".to_string())?;
    let mut buffer = vec![255u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let root = root
            .titled("Time against error (log-log); ringed: the Pareto front", ("sans-serif", 24))
            .map_err(e)?;
        for ((mesh, lights), area) in PANELS.into_iter().zip(root.split_evenly((2, 2))) {
            let filter = Filter { mesh: Some(mesh.into()), lights: Some(lights), ..Filter::default() };
            let panel: Vec<Row> = rows
                .iter()
                .filter(|r| filter.admits(r) && r.config.specular == SpecularModel::Phong)
                .cloned()
                .collect();
            let plural = if lights == 1 { "" } else { "s" };
            draw_panel(&area, &panel, &format!("{mesh}, {lights} light{plural}"))?;
        }
        root.present().map_err(e)?;
    }
    let image = image::RgbImage::from_raw(width, height, buffer).ok_or("chart buffer size")?;
    image.save(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// One panel of [`plot`].
fn draw_panel<DB: plotters::prelude::DrawingBackend>(
    area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
    caption: &str,
) -> Result<(), String> {
    use plotters::prelude::*;
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    // Log axes need positive values: errors floored at 1e-7, times at 1 µs.
    let point = |r: &Row| (r.ms.max(1e-3), r.errors.rmse.max(1e-7));
    let (mut x_low, mut x_high, mut y_low, mut y_high) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
    for r in rows {
        let (x, y) = point(r);
        (x_low, x_high, y_low, y_high) = (x_low.min(x), x_high.max(x), y_low.min(y), y_high.max(y));
    }
    if rows.is_empty() {
        (x_low, x_high, y_low, y_high) = (0.1, 1.0, 1e-4, 1e-1);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d((x_low * 0.8..x_high * 1.25).log_scale(), (y_low * 0.5..y_high * 2.0).log_scale())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("ms per frame (median)")
        .y_desc("RMSE vs exact")
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| format!("{v:.3}").trim_end_matches('0').trim_end_matches('.').to_string())
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .light_line_style(RGBColor(238, 238, 238))
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(e)?;
    let colors = [
        RGBColor(230, 159, 0),
        RGBColor(0, 158, 115),
        RGBColor(86, 180, 233),
        RGBColor(204, 61, 116),
        RGBColor(0, 0, 0),
    ];
    for (model, color) in Model::all().into_iter().zip(colors.into_iter().cycle()) {
        let mine: Vec<Row> = rows.iter().filter(|r| r.config.model == model).cloned().collect();
        // The local viewer's configurations as dots, the infinite viewer's as triangles.
        let (local, infinite): (Vec<&Row>, Vec<&Row>) =
            mine.iter().partition(|r| r.config.viewer == lighting_math::Viewer::Local);
        chart.draw_series(local.iter().map(|r| Circle::new(point(r), 2, color.filled()))).map_err(e)?;
        chart
            .draw_series(infinite.iter().map(|r| TriangleMarker::new(point(r), 4, color.stroke_width(1))))
            .map_err(e)?;
        let front: Vec<(f64, f64)> = pareto_front(&mine).iter().map(|&i| point(&mine[i])).collect();
        chart
            .draw_series(LineSeries::new(front, color.stroke_width(2)))
            .map_err(e)?
            .label(model.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3)));
    }
    let front = pareto_front(rows);
    chart
        .draw_series(front.iter().map(|&i| Circle::new(point(&rows[i]), 6, BLACK.stroke_width(2))))
        .map_err(e)?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tradeoff::metrics::tests::row;

    #[test]
    fn csv_round_trips_and_names_bad_lines() {
        let rows = vec![row(1.5, 0.25), row(3.0, 1e-5)];
        let back = parse_csv(&csv(&rows)).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[1].config, rows[1].config);
        assert!((back[1].errors.rmse - 1e-5).abs() < 1e-12);
        let broken = format!("{CSV_HEADER}\nsphere,phong,8,cpu,f32,phong,local,1,1,abc,0,0,0,0,1\n");
        assert_eq!(parse_csv(&broken).unwrap_err(), "line 2: `abc` is not a number");
        let far = format!("{CSV_HEADER}\nsphere,phong,8,cpu,f32,phong,far,1,1,1,0,0,0,0,1\n");
        assert_eq!(parse_csv(&far).unwrap_err(), "line 2: unknown viewer `far`");
        let mut infinite = rows.clone();
        infinite[0].config.viewer = lighting_math::Viewer::Infinite;
        assert_eq!(parse_csv(&csv(&infinite)).unwrap()[0].config, infinite[0].config);
        assert!(parse_csv("mesh,shading\n").unwrap_err().starts_with("line 1"));
    }
}
