//! Plots of the control commands (Bode, Nyquist, spectra with RMS), each
//! as SVG and PNG, in the style of [`crate::plot::style`].

use crate::output::OutDir;
use crate::plot::style::{self, Figure, Legend, FONT};
use anyhow::Result;
use gwsus::control::C64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A control figure: drawn by `draw` on either backend at `size`.
struct ControlFigure<'a> {
    size: (u32, u32),
    draw: Box<dyn Fn(Canvas<'_>) -> Result<()> + Send + Sync + 'a>,
}

/// The two backends a control figure is drawn on.
enum Canvas<'b> {
    Svg(DrawingArea<SVGBackend<'b>, Shift>),
    Png(DrawingArea<BitMapBackend<'b>, Shift>),
}

impl Figure for ControlFigure<'_> {
    fn write_svg(&self, path: &Path) -> Result<()> {
        style::write_svg(path, self.size, |root| (self.draw)(Canvas::Svg(root)))
    }

    fn write_png(&self, path: &Path) -> Result<()> {
        style::write_png(path, self.size, |root| (self.draw)(Canvas::Png(root)))
    }
}

/// Dispatch a generic drawing function over a [`Canvas`].
macro_rules! on_canvas {
    ($canvas:expr, $f:expr) => {
        match $canvas {
            Canvas::Svg(root) => $f(root),
            Canvas::Png(root) => $f(root),
        }
    };
}

fn e<E: std::fmt::Debug>(err: E) -> anyhow::Error {
    anyhow::anyhow!("plot: {err:?}")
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
    let legend = bode_legend(freq_hz, traces, markers);
    let h = legend.height(BODE_SIZE.0);
    let fig = ControlFigure {
        size: (BODE_SIZE.0, BODE_SIZE.1 + h),
        draw: Box::new(|c| {
            on_canvas!(c, |root| bode_on(
                root, title, freq_hz, traces, markers, &legend
            ))
        }),
    };
    style::write_pair(out, stem, &fig)
}

/// Size of the axes of a Bode plot, px.
const BODE_SIZE: (u32, u32) = (1000, 760);

fn bode_legend(freq_hz: &[f64], traces: &[(&str, &[C64])], markers: &[Marker]) -> Legend {
    let mut l = Legend::default();
    for (i, (name, _)) in traces.iter().enumerate() {
        l.push(*name, style::colour(i), style::LINE, false);
    }
    let (f0, f1) = (freq_hz[0], freq_hz[freq_hz.len() - 1]);
    for m in markers
        .iter()
        .filter(|m| m.frequency_hz > f0 && m.frequency_hz < f1)
    {
        l.push(m.label.clone(), style::INK, style::THIN, true);
    }
    l
}

fn bode_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    freq_hz: &[f64],
    traces: &[(&str, &[C64])],
    markers: &[Marker],
    legend: &Legend,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&style::BACKGROUND).map_err(e)?;
    let (axes, strip) = style::with_legend(&root, legend);
    let (up, down) = axes.split_vertically(400);
    let (f0, f1) = (freq_hz[0], freq_hz[freq_hz.len() - 1]);
    let (m0, m1) = range_log(traces.iter().flat_map(|(_, v)| v.iter().map(|x| x.norm())));
    // magnitudes are drawn divided by `s` and labelled multiplied back:
    // plotters' log axis loses its ticks below f64::EPSILON (as in
    // crate::plot)
    let s = 10f64.powf(m0.log10().floor());
    let (m0, m1) = (m0 / s, m1 / s);
    let mut c = ChartBuilder::on(&up)
        .caption(title, (FONT, style::TITLE_PX))
        .margin(style::MARGIN / 2)
        .x_label_area_size(30)
        .y_label_area_size(style::Y_LABEL_AREA)
        .build_cartesian_2d((f0..f1).log_scale(), (m0..m1).log_scale())
        .map_err(e)?;
    crate::styled_mesh!(c)
        .y_desc("magnitude")
        .x_label_formatter(&|v| style::tick(*v))
        .y_label_formatter(&|v| style::tick(*v * s))
        .draw()
        .map_err(e)?;
    // unity gain first, under the curves
    c.draw_series(LineSeries::new(
        [(f0, 1.0 / s), (f1, 1.0 / s)],
        style::faded(style::INK),
    ))
    .map_err(e)?;
    for (i, (_, v)) in traces.iter().enumerate() {
        c.draw_series(LineSeries::new(
            freq_hz
                .iter()
                .zip(v.iter())
                .map(|(f, x)| (*f, (x.norm() / s).max(m0))),
            style::colour(i).stroke_width(style::LINE),
        ))
        .map_err(e)?;
    }
    let inside: Vec<&Marker> = markers
        .iter()
        .filter(|m| m.frequency_hz > f0 && m.frequency_hz < f1)
        .collect();
    for m in &inside {
        let f = m.frequency_hz;
        c.draw_series(DashedLineSeries::new(
            [(f, m0), (f, m1)],
            style::DASH.0,
            style::DASH.1,
            style::INK.stroke_width(style::THIN),
        ))
        .map_err(e)?;
    }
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
        .margin(style::MARGIN / 2)
        .x_label_area_size(style::X_LABEL_AREA)
        .y_label_area_size(style::Y_LABEL_AREA)
        .build_cartesian_2d((f0..f1).log_scale(), p0..p1)
        .map_err(e)?;
    crate::styled_mesh!(p)
        .x_desc("frequency (Hz)")
        .y_desc("phase (deg, unwrapped)")
        .x_label_formatter(&|v| style::tick(*v))
        .y_label_formatter(&|v| style::tick(*v))
        .draw()
        .map_err(e)?;
    for (i, ph) in phases.iter().enumerate() {
        p.draw_series(LineSeries::new(
            freq_hz.iter().copied().zip(ph.iter().copied()),
            style::colour(i).stroke_width(style::LINE),
        ))
        .map_err(e)?;
    }
    for m in &inside {
        let f = m.frequency_hz;
        p.draw_series(DashedLineSeries::new(
            [(f, p0), (f, p1)],
            style::DASH.0,
            style::DASH.1,
            style::INK.stroke_width(style::THIN),
        ))
        .map_err(e)?;
    }
    legend.draw(&strip)?;
    root.present().map_err(e)?;
    Ok(())
}

/// Nyquist plot of the open-loop gain, with the -1 point, in the
/// compressed coordinates `L / (1 + |L|)^0.5 ...`: the plane is mapped by
/// `z -> z ln(1 + |z|) / |z|` so large and small gains both show.
pub fn nyquist(out: &mut OutDir, stem: &str, title: &str, l: &[C64]) -> Result<Vec<PathBuf>> {
    let legend = nyquist_legend();
    let fig = ControlFigure {
        size: (
            NYQUIST_SIZE.0,
            NYQUIST_SIZE.1 + legend.height(NYQUIST_SIZE.0),
        ),
        draw: Box::new(|c| on_canvas!(c, |root| nyquist_on(root, title, l, &legend))),
    };
    style::write_pair(out, stem, &fig)
}

/// Size of the axes of a Nyquist plot, px.
const NYQUIST_SIZE: (u32, u32) = (760, 760);

fn nyquist_legend() -> Legend {
    let mut l = Legend::default();
    l.push("L(f), f > 0", style::colour(0), style::LINE, false);
    l.push(
        "L(-f) (the mirror image)",
        style::faded(style::colour(0)),
        style::THIN,
        false,
    );
    l.push("the -1 point", style::ALERT, style::LINE, false);
    l
}

fn nyquist_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    l: &[C64],
    legend: &Legend,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&style::BACKGROUND).map_err(e)?;
    let (axes, strip) = style::with_legend(&root, legend);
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
    let mut c = ChartBuilder::on(&axes)
        .caption(
            format!("{title} (radius compressed as ln(1+|L|))"),
            (FONT, style::TITLE_PX - 4),
        )
        .margin(style::MARGIN / 2)
        .x_label_area_size(style::X_LABEL_AREA)
        .y_label_area_size(style::Y_LABEL_AREA - 25)
        .build_cartesian_2d(-r..r, -r..r)
        .map_err(e)?;
    crate::styled_mesh!(c)
        .x_desc("Re")
        .y_desc("Im")
        .x_label_formatter(&|v| style::tick(*v))
        .y_label_formatter(&|v| style::tick(*v))
        .draw()
        .map_err(e)?;
    c.draw_series(LineSeries::new(
        l.iter().map(|z| squash(z.conj())),
        style::faded(style::colour(0)).stroke_width(style::THIN),
    ))
    .map_err(e)?;
    c.draw_series(LineSeries::new(
        l.iter().map(|z| squash(*z)),
        style::colour(0).stroke_width(style::LINE),
    ))
    .map_err(e)?;
    let m1 = squash(C64::new(-1.0, 0.0));
    c.draw_series([Cross::new(
        m1,
        style::CROSS_PX,
        style::ALERT.stroke_width(style::LINE),
    )])
    .map_err(e)?;
    legend.draw(&strip)?;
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
    let mut legend = Legend::default();
    for (i, (name, _)) in traces.iter().enumerate() {
        legend.push(name.clone(), style::colour(i), style::LINE, false);
    }
    let fig = ControlFigure {
        size: (style::SIZE.0, style::SIZE.1 + legend.height(style::SIZE.0)),
        draw: Box::new(|c| {
            on_canvas!(c, |root| spectra_on(
                root, title, y_desc, freq_hz, traces, &legend
            ))
        }),
    };
    style::write_pair(out, stem, &fig)
}

fn spectra_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    y_desc: &str,
    freq_hz: &[f64],
    traces: &[(String, Vec<f64>)],
    legend: &Legend,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&style::BACKGROUND).map_err(e)?;
    let (axes, strip) = style::with_legend(&root, legend);
    let (f0, f1) = (freq_hz[0], freq_hz[freq_hz.len() - 1]);
    let (y0, y1) = range_log(traces.iter().flat_map(|(_, v)| v.iter().copied()));
    let y0 = y0.max(y1 * 1e-14);
    // divided by `s` and labelled multiplied back, as in Bode plots
    let s = 10f64.powf(y0.log10().floor());
    let (y0, y1) = (y0 / s, y1 / s);
    let mut c = ChartBuilder::on(&axes)
        .caption(title, (FONT, style::TITLE_PX))
        .margin(style::MARGIN)
        .x_label_area_size(style::X_LABEL_AREA)
        .y_label_area_size(style::Y_LABEL_AREA)
        .build_cartesian_2d((f0..f1).log_scale(), (y0..y1).log_scale())
        .map_err(e)?;
    crate::styled_mesh!(c)
        .x_desc("frequency (Hz)")
        .y_desc(y_desc)
        .x_label_formatter(&|v| style::tick(*v))
        .y_label_formatter(&|v| style::tick(*v * s))
        .draw()
        .map_err(e)?;
    for (i, (_, v)) in traces.iter().enumerate() {
        c.draw_series(LineSeries::new(
            freq_hz
                .iter()
                .zip(v.iter())
                .map(|(f, x)| (*f, (x / s).max(y0))),
            style::colour(i).stroke_width(style::LINE),
        ))
        .map_err(e)?;
    }
    legend.draw(&strip)?;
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
