//! Plots of the `field` and `esd` commands (self-contained: the embedded
//! DejaVu Sans font is registered so text renders headless).

use anyhow::{anyhow, Result};
use gwsus::electrostatic::fem::FieldSolution;
use gwsus::electrostatic::geometry::ElectrodeProblem;
use plotters::prelude::*;
use std::path::Path;

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

fn register() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Line plot of named series into an SVG file.
pub fn line_plot(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    register();
    let pts = series.iter().flat_map(|s| s.1.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() || !y0.is_finite() {
        return Ok(());
    }
    let pad = |a: f64, b: f64| {
        if b > a {
            0.05 * (b - a)
        } else {
            0.5 * a.abs().max(1e-30)
        }
    };
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    let err = |e: &dyn std::fmt::Debug| anyhow!("plot {}: {e:?}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0 - px..x1 + px, y0 - py..y1 + py)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        .draw()
        .map_err(|e| err(&e))?;
    for (k, (name, data)) in series.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(data.iter().cloned(), color.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        chart
            .draw_series(data.iter().map(|&p| Circle::new(p, 3, color.filled())))
            .map_err(|e| err(&e))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// Colour map of the potential near the electrodes (PNG): lateral
/// coordinate across, gap direction x up.
pub fn potential_map(sol: &FieldSolution, p: &ElectrodeProblem, path: &Path) -> Result<()> {
    register();
    let w = p.actuator_width();
    let (ya, yb) = (sol.domain.y0, sol.domain.y0 + 0.75 * w);
    let (xa, xb) = (-0.3 * w, 0.3 * w);
    let vmax = 0.5 * p.voltage.si.abs();
    let (nw, nh) = (700u32, 420u32);
    let root = BitMapBackend::new(path, (nw + 120, nh + 80)).into_drawing_area();
    let err = |e: &dyn std::fmt::Debug| anyhow!("plot {}: {e:?}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Potential, half cross-section (red +V/2, blue -V/2)",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(ya * 1e3..yb * 1e3, xa * 1e3..xb * 1e3)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("y or r (mm)")
        .y_desc("x (mm)")
        .draw()
        .map_err(|e| err(&e))?;
    let (gw, gh) = (140usize, 84usize);
    let mut cells = Vec::with_capacity(gw * gh);
    for a in 0..gw {
        for b in 0..gh {
            let y = ya + (a as f64 + 0.5) / gw as f64 * (yb - ya);
            let x = xa + (b as f64 + 0.5) / gh as f64 * (xb - xa);
            // the P2 field itself (outside the box: not drawn as a value)
            let u = sol.field.at(y, x).unwrap_or(0.0);
            let t = ((u / vmax) * 0.5 + 0.5).clamp(0.0, 1.0);
            let c = RGBColor(
                (255.0 * t) as u8,
                (80.0 + 100.0 * (1.0 - (2.0 * t - 1.0).abs())) as u8,
                (255.0 * (1.0 - t)) as u8,
            );
            let (y0, y1) = (
                ya + a as f64 / gw as f64 * (yb - ya),
                ya + (a + 1) as f64 / gw as f64 * (yb - ya),
            );
            let (x0, x1) = (
                xa + b as f64 / gh as f64 * (xb - xa),
                xa + (b + 1) as f64 / gh as f64 * (xb - xa),
            );
            cells.push(Rectangle::new(
                [(y0 * 1e3, x0 * 1e3), (y1 * 1e3, x1 * 1e3)],
                c.filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
