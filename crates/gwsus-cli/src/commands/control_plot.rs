//! SVG plots for the control commands (Bode, Nyquist, spectra with RMS).
//! Self-contained so it does not collide with other plot helpers.

use crate::output::OutDir;
use anyhow::{anyhow, Result};
use gwsus::control::C64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;
use std::sync::Once;

/// Draw one plot as `STEM.svg` and `STEM.png` in `out` (PNG through the
/// shared fast encoder, [`crate::plot::write_png_fast`]); the final paths.
/// `svg` and `png` are the same drawing on the two backends.
fn write_both<S, P>(
    out: &mut OutDir,
    stem: &str,
    size: (u32, u32),
    svg: S,
    png: P,
) -> Result<Vec<PathBuf>>
where
    S: FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> Result<()>,
    P: FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<()>,
{
    font();
    let (svg_name, png_name) = (format!("{stem}.svg"), format!("{stem}.png"));
    let svg_path = out.path(&svg_name)?;
    svg(SVGBackend::new(&svg_path, size).into_drawing_area())?;
    let png_path = out.path(&png_name)?;
    crate::plot::write_png_fast(&png_path, size, png)?;
    let (svg, png) = (svg_name, png_name);
    Ok(vec![out.final_path(&svg), out.final_path(&png)])
}

static FONT: Once = Once::new();

fn font() {
    FONT.call_once(|| {
        // Embedded so text renders on headless machines.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../../assets/DejaVuSans.ttf"),
        );
    });
}

fn e<E: std::fmt::Debug>(err: E) -> anyhow::Error {
    anyhow!("plot: {err:?}")
}

fn range_log(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for x in v.filter(|x| x.is_finite() && *x > 0.0) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if lo >= hi || !lo.is_finite() {
        (1e-3, 1e3)
    } else {
        (lo / 2.0, hi * 2.0)
    }
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Phase in degrees, unwrapped along the grid: each step is taken as the
/// one within [-180, 180) degrees, so a response that turns through -180
/// continues to -270 instead of jumping to +90.
pub fn unwrapped_phase_deg(v: &[C64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(v.len());
    for x in v {
        let a = x.arg().to_degrees();
        let p = match out.last() {
            Some(&prev) => prev + (a - prev + 180.0).rem_euclid(360.0) - 180.0,
            None => a,
        };
        out.push(p);
    }
    out
}

/// A vertical marker on a Bode plot: frequency (Hz) and legend text (the
/// loop's unity-gain frequencies with their phase margins).
pub struct Marker {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Legend text.
    pub label: String,
}

/// Bode plot of several responses on one grid (phase unwrapped), with
/// vertical `markers` (dashed, in both panels).
pub fn bode(
    out: &mut OutDir,
    stem: &str,
    title: &str,
    freq_hz: &[f64],
    traces: &[(&str, &[C64])],
    markers: &[Marker],
) -> Result<Vec<PathBuf>> {
    write_both(
        out,
        stem,
        (900, 720),
        |root| bode_on(root, title, freq_hz, traces, markers),
        |root| bode_on(root, title, freq_hz, traces, markers),
    )
}

fn bode_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    freq_hz: &[f64],
    traces: &[(&str, &[C64])],
    markers: &[Marker],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(e)?;
    let (up, down) = root.split_vertically(400);
    let (f0, f1) = (freq_hz[0], freq_hz[freq_hz.len() - 1]);
    let (m0, m1) = range_log(traces.iter().flat_map(|(_, v)| v.iter().map(|x| x.norm())));
    // magnitudes are drawn divided by `s` and labelled multiplied back:
    // plotters' log axis loses its ticks below f64::EPSILON (as in
    // crate::plot)
    let s = 10f64.powf(m0.log10().floor());
    let (m0, m1) = (m0 / s, m1 / s);
    let mut c = ChartBuilder::on(&up)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(70)
        .build_cartesian_2d((f0..f1).log_scale(), (m0..m1).log_scale())
        .map_err(e)?;
    c.configure_mesh()
        .y_desc("magnitude")
        .x_label_formatter(&|v| crate::plot::tick(*v))
        .y_label_formatter(&|v| crate::plot::tick(*v * s))
        .draw()
        .map_err(e)?;
    for (i, (name, v)) in traces.iter().enumerate() {
        let col = COLOURS[i % COLOURS.len()];
        c.draw_series(LineSeries::new(
            freq_hz
                .iter()
                .zip(v.iter())
                .map(|(f, x)| (*f, (x.norm() / s).max(m0))),
            &col,
        ))
        .map_err(e)?
        .label(*name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
    }
    c.draw_series(LineSeries::new(
        [(f0, 1.0 / s), (f1, 1.0 / s)],
        BLACK.mix(0.4),
    ))
    .map_err(e)?;
    let inside: Vec<&Marker> = markers
        .iter()
        .filter(|m| m.frequency_hz > f0 && m.frequency_hz < f1)
        .collect();
    for m in &inside {
        let f = m.frequency_hz;
        c.draw_series(DashedLineSeries::new(
            [(f, m0), (f, m1)],
            6,
            4,
            BLACK.stroke_width(1),
        ))
        .map_err(e)?
        .label(m.label.clone())
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    let phases: Vec<Vec<f64>> = traces.iter().map(|(_, v)| unwrapped_phase_deg(v)).collect();
    let (mut p0, mut p1) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in phases.iter().flatten().filter(|v| v.is_finite()) {
        p0 = p0.min(*v);
        p1 = p1.max(*v);
    }
    // whole multiples of 90 degrees around the data, at least -180..180
    let (p0, p1) = if p0.is_finite() {
        (
            (p0 / 90.0).floor().min(-2.0) * 90.0,
            (p1 / 90.0).ceil().max(2.0) * 90.0,
        )
    } else {
        (-180.0, 180.0)
    };
    let mut p = ChartBuilder::on(&down)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d((f0..f1).log_scale(), p0..p1)
        .map_err(e)?;
    p.configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc("phase (deg, unwrapped)")
        .x_label_formatter(&|v| crate::plot::tick(*v))
        .y_label_formatter(&|v| crate::plot::tick(*v))
        .draw()
        .map_err(e)?;
    for (i, ph) in phases.iter().enumerate() {
        let col = COLOURS[i % COLOURS.len()];
        p.draw_series(LineSeries::new(
            freq_hz.iter().copied().zip(ph.iter().copied()),
            col.stroke_width(2),
        ))
        .map_err(e)?;
    }
    for m in &inside {
        let f = m.frequency_hz;
        p.draw_series(DashedLineSeries::new(
            [(f, p0), (f, p1)],
            6,
            4,
            BLACK.stroke_width(1),
        ))
        .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// Nyquist plot of the open-loop gain, with the -1 point, in the
/// compressed coordinates `L / (1 + |L|)^0.5 ...`: the plane is mapped by
/// `z -> z ln(1 + |z|) / |z|` so large and small gains both show.
pub fn nyquist(out: &mut OutDir, stem: &str, title: &str, l: &[C64]) -> Result<Vec<PathBuf>> {
    write_both(
        out,
        stem,
        (720, 720),
        |root| nyquist_on(root, title, l),
        |root| nyquist_on(root, title, l),
    )
}

fn nyquist_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    l: &[C64],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(e)?;
    let squash = |z: C64| {
        let m = z.norm();
        if m == 0.0 {
            (0.0, 0.0)
        } else {
            let s = (1.0 + m).ln() / m;
            (z.re * s, z.im * s)
        }
    };
    let r = l
        .iter()
        .map(|z| (1.0 + z.norm()).ln())
        .fold(1.0f64, f64::max)
        * 1.05;
    let mut c = ChartBuilder::on(&root)
        .caption(
            format!("{title} (radius compressed as ln(1+|L|))"),
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(-r..r, -r..r)
        .map_err(e)?;
    c.configure_mesh()
        .x_desc("Re")
        .y_desc("Im")
        .draw()
        .map_err(e)?;
    c.draw_series(LineSeries::new(l.iter().map(|z| squash(*z)), &COLOURS[0]))
        .map_err(e)?;
    c.draw_series(LineSeries::new(
        l.iter().map(|z| squash(z.conj())),
        COLOURS[0].mix(0.4),
    ))
    .map_err(e)?;
    let m1 = squash(C64::new(-1.0, 0.0));
    c.draw_series([Cross::new(m1, 6, RED.stroke_width(2))])
        .map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

/// Spectra (ASD) with their cumulative RMS as dashed-looking thin lines.
pub fn spectra(
    out: &mut OutDir,
    stem: &str,
    title: &str,
    y_desc: &str,
    freq_hz: &[f64],
    traces: &[(String, Vec<f64>)],
) -> Result<Vec<PathBuf>> {
    write_both(
        out,
        stem,
        (900, 600),
        |root| spectra_on(root, title, y_desc, freq_hz, traces),
        |root| spectra_on(root, title, y_desc, freq_hz, traces),
    )
}

fn spectra_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    y_desc: &str,
    freq_hz: &[f64],
    traces: &[(String, Vec<f64>)],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(e)?;
    let (f0, f1) = (freq_hz[0], freq_hz[freq_hz.len() - 1]);
    let (y0, y1) = range_log(traces.iter().flat_map(|(_, v)| v.iter().copied()));
    let y0 = y0.max(y1 * 1e-14);
    let mut c = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d((f0..f1).log_scale(), (y0..y1).log_scale())
        .map_err(e)?;
    c.configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc(y_desc)
        .draw()
        .map_err(e)?;
    for (i, (name, v)) in traces.iter().enumerate() {
        let col = COLOURS[i % COLOURS.len()];
        c.draw_series(LineSeries::new(
            freq_hz.iter().zip(v.iter()).map(|(f, x)| (*f, x.max(y0))),
            &col,
        ))
        .map_err(e)?
        .label(name.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_unwraps_through_minus_180() {
        // three real poles at 1 Hz: the phase falls smoothly from 0 to -270
        // degrees, -3 atan(f) exactly; wrapped it would jump to +90
        let f: Vec<f64> = (0..400)
            .map(|i| 10f64.powf(-2.0 + 5.0 * i as f64 / 399.0))
            .collect();
        let h: Vec<C64> = f
            .iter()
            .map(|&f| (C64::new(1.0, f)).powi(3).inv())
            .collect();
        let p = unwrapped_phase_deg(&h);
        for (f, p) in f.iter().zip(&p) {
            let want = -3.0 * f.atan().to_degrees();
            assert!((p - want).abs() < 1e-9, "{f} Hz: {p} vs {want}");
        }
        assert!(p[399] < -269.0);
        // a pure delay keeps turning: -360 k after k periods
        let d: Vec<C64> = (0..1000)
            .map(|i| C64::from_polar(1.0, -2.0 * std::f64::consts::PI * i as f64 / 100.0))
            .collect();
        let q = unwrapped_phase_deg(&d);
        assert!((q[900] + 3240.0).abs() < 1e-6, "{}", q[900]);
    }
}
