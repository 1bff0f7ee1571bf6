//! Plots for the assembly commands (plotters, embedded DejaVu Sans font).

use anyhow::{anyhow, Result};
use gwsus::assembly::NoiseSpectrum;
use plotters::prelude::*;
use std::path::Path;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

fn register() {
    // registering twice is harmless; the first registration wins
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
}

/// Log-log plot of a thermal-noise spectrum: total, mechanisms, motions.
pub fn noise_plot(path: &Path, title: &str, s: &NoiseSpectrum) -> Result<()> {
    register();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("svg")
        .to_ascii_lowercase();
    match ext.as_str() {
        "png" => crate::plot::write_png_fast(path, (1000, 700), |root| draw(root, title, s)),
        _ => draw(
            SVGBackend::new(path, (1000, 700)).into_drawing_area(),
            title,
            s,
        ),
    }
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    s: &NoiseSpectrum,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("plot: {x}");
    root.fill(&WHITE).map_err(e)?;
    let f0 = s.frequency_hz.first().copied().unwrap_or(1.0);
    let f1 = s.frequency_hz.last().copied().unwrap_or(10.0);
    let traces: Vec<(&str, &Vec<f64>)> = std::iter::once(("total", &s.total))
        .chain(s.by_mechanism.iter().map(|t| (t.name.as_str(), &t.asd)))
        .chain(s.by_motion.iter().map(|t| (t.name.as_str(), &t.asd)))
        .collect();
    let pos = traces.iter().flat_map(|t| t.1.iter()).filter(|v| **v > 0.0);
    let ymax = pos.clone().fold(0.0_f64, |a, b| a.max(*b)) * 3.0;
    // show the breakdown down to 1/300 of the smallest total
    let tmin = s
        .total
        .iter()
        .filter(|v| **v > 0.0)
        .fold(f64::MAX, |a, b| a.min(*b));
    let ymin = (pos.fold(f64::MAX, |a, b| a.min(*b))).max(tmin / 300.0);
    // log-log drawn as log10 on linear axes (even decade labels at any range)
    let (lx0, lx1) = (f0.log10(), f1.log10());
    let (ly0, ly1) = (ymin.log10().floor(), ymax.log10().ceil());
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(lx0..lx1, ly0..ly1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc("displacement (m/sqrt(Hz))")
        .x_labels(((lx1 - lx0).ceil() as usize + 1).max(2))
        .y_labels(((ly1 - ly0) as usize + 1).max(2))
        .x_label_formatter(&|v| format!("{}", 10f64.powf(*v)))
        .y_label_formatter(&|v| format!("1e{}", v.round() as i64))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    let colours = [
        BLACK,
        RED,
        BLUE,
        GREEN,
        MAGENTA,
        CYAN,
        RGBColor(200, 120, 0),
    ];
    for (k, (name, asd)) in traces.iter().enumerate() {
        let c = colours[k % colours.len()];
        let pts: Vec<(f64, f64)> = s
            .frequency_hz
            .iter()
            .zip(asd.iter())
            .filter(|(_, v)| **v > 0.0)
            .filter(|(_, v)| **v >= ymin)
            .map(|(f, v)| (f.log10(), v.log10()))
            .collect();
        let width = if k == 0 { 3 } else { 1 };
        chart
            .draw_series(LineSeries::new(pts, c.stroke_width(width)))
            .map_err(e)?
            .label(*name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(width))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}
