//! The shared plotting module: line plots with a title, axis labels and a
//! legend, log-log by default (either axis may be made linear with
//! [`LogLogPlot::x_scale`] / [`LogLogPlot::y_scale`]), written headless to
//! SVG and PNG.
//!
//! Every colour, width, font and backend comes from [`style`]; field maps
//! with a colour bar and outlines are [`map::FieldMap`]; a figure of
//! several quantities in separate panels on one time or frequency axis is
//! [`Panels`].
//!
//! ```ignore
//! LogLogPlot::new("Loss of niobium ribbons", "frequency (Hz)", "loss angle")
//!     .series("total", points)
//!     .write_all(out_dir, "loss")?; // loss.svg and loss.png
//! ```

pub mod map;
pub mod style;

pub use style::{tick, Figure};

use crate::output::OutDir;
use anyhow::{anyhow, Result};
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use style::{Legend, FONT, SIZE};

/// One curve: a legend label and (x, y) points. Points with a non-positive
/// or non-finite coordinate are skipped (they have no place on log axes).
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// The points, in plot order.
    pub points: Vec<(f64, f64)>,
    /// The total of the other curves ([`LogLogPlot::total`]): drawn last,
    /// thickest and in black, so that no other curve hides it.
    pub total: bool,
    /// A fixed colour (a material's, [`style::material_colour`]) instead
    /// of the next one of the palette.
    pub colour: Option<RGBColor>,
}

/// A curve as drawn: its legend, points (scaled), palette slot and whether
/// it is the total.
struct Trace {
    label: String,
    pts: Vec<(f64, f64)>,
    colour: RGBColor,
    total: bool,
}

/// A log-log line plot.
#[derive(Clone, Debug)]
pub struct LogLogPlot {
    /// Title above the plot.
    pub title: String,
    /// x-axis label (with units).
    pub x_label: String,
    /// y-axis label (with units).
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Scale of the x axis (log by default).
    pub x_scale: Scale,
    /// Scale of the y axis (log by default).
    pub y_scale: Scale,
    /// Mark each data point with a dot (short measured-like series).
    pub points: bool,
    /// The x values are times in seconds, drawn in the unit their span
    /// calls for ([`style::time_unit`]) and labelled `x_label (unit)`.
    pub x_time: bool,
    /// Draw the legend (off for a panel of one curve named by its axis).
    pub legend: bool,
}

impl LogLogPlot {
    /// An empty plot with a title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LogLogPlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            points: false,
            x_time: false,
            legend: true,
        }
    }

    /// No legend: a panel of one curve that its y label names.
    pub fn without_legend(mut self) -> Self {
        self.legend = false;
        self
    }

    /// Mark each data point with a dot.
    pub fn with_points(mut self) -> Self {
        self.points = true;
        self
    }

    /// A linear time axis: x values in seconds, drawn in s, ms, us or ns
    /// as their span calls for; `x_label` is given without its unit
    /// (`"time"` reads `time (ms)`).
    pub fn time_axis(mut self) -> Self {
        self.x_time = true;
        self.x_scale = Scale::Linear;
        self
    }

    /// Make the x axis linear (or log again): time series, spot positions.
    #[allow(dead_code)] // shared API for later commands; tested below
    pub fn x_scale(mut self, scale: Scale) -> Self {
        self.x_scale = scale;
        self
    }

    /// Make the y axis linear (or log again): phase of a transfer function,
    /// forces, temperatures.
    #[allow(dead_code)] // shared API for later commands; tested below
    pub fn y_scale(mut self, scale: Scale) -> Self {
        self.y_scale = scale;
        self
    }

    /// Add a curve.
    pub fn series(mut self, label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        self.series.push(Series {
            label: label.into(),
            points,
            total: false,
            colour: None,
        });
        self
    }

    /// Add the curve of one material, in that material's colour (the same
    /// in every figure, [`style::material_colour`]).
    pub fn material(
        mut self,
        material: &str,
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
    ) -> Self {
        self.series.push(Series {
            label: label.into(),
            points,
            total: false,
            colour: Some(style::material_colour(material)),
        });
        self
    }

    /// Add the total of the other curves: drawn after every other curve,
    /// thicker and in black, so it is never hidden under a part.
    pub fn total(mut self, label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        self.series.push(Series {
            label: label.into(),
            points,
            total: true,
            colour: None,
        });
        self
    }

    /// Write `STEM.svg` and `STEM.png` into the output folder `out`
    /// (through its temporaries, see [`crate::output`]); returns both final
    /// paths.
    pub fn write_all(&self, out: &mut OutDir, stem: &str) -> Result<Vec<PathBuf>> {
        let mut batch = PlotBatch::default();
        let files = batch.queue(self.clone(), out, stem)?;
        batch.draw()?;
        Ok(files)
    }

    /// The legend of the curves (in drawing order: parts, then totals).
    fn legend(&self, series: &[Trace]) -> Legend {
        let mut l = Legend::default();
        if !self.legend {
            return l;
        }
        for t in series
            .iter()
            .filter(|t| !t.total)
            .chain(series.iter().filter(|t| t.total))
        {
            let (c, w) = if t.total {
                (style::TOTAL_COLOUR, style::TOTAL_LINE)
            } else {
                (t.colour, style::LINE)
            };
            l.push(t.label.clone(), c, w, false);
        }
        l
    }

    /// Pixel size of the figure `width` px wide with `height` px for the
    /// axes (the legend strip added under them).
    fn size_for(&self, series: &[Trace], (width, height): (u32, u32)) -> (u32, u32) {
        (width, height + self.legend(series).height(width))
    }

    /// The x label as drawn (with the time unit of a time axis).
    fn x_label_drawn(&self, span: f64) -> String {
        if self.x_time {
            format!("{} ({})", self.x_label, style::time_unit(span).1)
        } else {
            self.x_label.clone()
        }
    }

    /// The curves to draw: points with no place on the axes dropped, and
    /// curves identical to an earlier one (same points, y within 1e-12
    /// relative) drawn once under one label that names them all.
    fn clean(&self) -> Vec<Trace> {
        let ok = |v: f64, sc: Scale| v.is_finite() && (sc == Scale::Linear || v > 0.0);
        let k = if self.x_time {
            style::time_unit(self.time_span()).0
        } else {
            1.0
        };
        let mut out: Vec<(Trace, Vec<String>)> = Vec::new();
        for s in &self.series {
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|&(x, y)| ok(x, self.x_scale) && ok(y, self.y_scale))
                .map(|(x, y)| (x * k, y))
                .collect();
            let same = |t: &Trace| {
                t.total == s.total
                    && t.pts.len() == pts.len()
                    && t.pts.iter().zip(&pts).all(|(a, b)| {
                        a.0 == b.0 && (a.1 - b.1).abs() <= 1e-12 * a.1.abs().max(b.1.abs())
                    })
            };
            match out.iter_mut().find(|(t, _)| !pts.is_empty() && same(t)) {
                Some((_, twins)) => twins.push(s.label.clone()),
                None => {
                    let n = out.iter().filter(|(t, _)| !t.total).count();
                    // a second curve of one material (a fibre and a
                    // ribbon of it) is drawn in its colour faded
                    let colour = match s.colour {
                        Some(c) if out.iter().any(|(t, _)| t.colour == c) => style::faded(c),
                        Some(c) => c,
                        None => style::colour(n),
                    };
                    out.push((
                        Trace {
                            label: s.label.clone(),
                            pts,
                            colour,
                            total: s.total,
                        },
                        Vec::new(),
                    ))
                }
            }
        }
        out.into_iter()
            .map(|(mut t, twins)| {
                if !twins.is_empty() {
                    t.label = identical_label(&t.label, &twins);
                }
                t
            })
            .collect()
    }

    /// The span of the x values (times, s) of all curves.
    fn time_span(&self) -> f64 {
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0));
        let (lo, hi) = xs
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        if hi > lo {
            hi - lo
        } else {
            hi.abs()
        }
    }

    /// Draw the plot on `root`: the axes, then the legend in a strip
    /// under them.
    fn draw<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
        series: Vec<Trace>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let all = series.iter().flat_map(|t| t.pts.iter().copied());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (x, y) in all {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if x0 > x1 {
            return Err(anyhow!("plot {:?} has no points to draw", self.title));
        }
        // on a log y axis with a total, the range is set by what matters:
        // parts more than TOTAL_DECADES below the total's lowest point are
        // cut at the axis (a negligible trace must not stretch it to 1e-32)
        if self.y_scale == Scale::Log {
            let floor = series
                .iter()
                .filter(|t| t.total)
                .flat_map(|t| t.pts.iter().map(|p| p.1))
                .fold(f64::INFINITY, f64::min)
                * 10f64.powi(-TOTAL_DECADES);
            if floor.is_finite() {
                y0 = y0.max(floor);
            }
        }
        let xa = Axis::new(self.x_scale, x0, x1, 0.0);
        let ya = Axis::new(self.y_scale, y0, y1, 0.05);
        let series: Vec<Trace> = series
            .into_iter()
            .map(|t| {
                let p = t
                    .pts
                    .into_iter()
                    .map(|(x, y)| (x / xa.s, y / ya.s))
                    .collect();
                Trace {
                    pts: decimate(p, &xa, DECIMATE_BINS),
                    ..t
                }
            })
            .collect();
        let legend = self.legend(&series);
        let (xr, yr) = (xa.lo..xa.hi, ya.lo..ya.hi);
        match (self.x_scale, self.y_scale) {
            (Scale::Log, Scale::Log) => self.render(
                &root,
                xr.log_scale(),
                yr.log_scale(),
                series,
                (&xa, &ya),
                &legend,
            ),
            (Scale::Log, Scale::Linear) => {
                self.render(&root, xr.log_scale(), yr, series, (&xa, &ya), &legend)
            }
            (Scale::Linear, Scale::Log) => {
                self.render(&root, xr, yr.log_scale(), series, (&xa, &ya), &legend)
            }
            (Scale::Linear, Scale::Linear) => {
                self.render(&root, xr, yr, series, (&xa, &ya), &legend)
            }
        }
    }

    fn render<DB, X, Y>(
        &self,
        root: &DrawingArea<DB, Shift>,
        xspec: X,
        yspec: Y,
        series: Vec<Trace>,
        (xa, ya): (&Axis, &Axis),
        legend: &Legend,
    ) -> Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let err = style::err(&self.title);
        root.fill(&WHITE).map_err(&err)?;
        let (axes, strip) = style::with_legend(root, legend);
        let mut builder = ChartBuilder::on(&axes);
        if !self.title.is_empty() {
            builder.caption(&self.title, (FONT, style::TITLE_PX));
        }
        let mut chart = builder
            .margin(style::MARGIN)
            .x_label_area_size(style::X_LABEL_AREA)
            .y_label_area_size(style::Y_LABEL_AREA)
            .build_cartesian_2d(xspec, yspec)
            .map_err(&err)?;
        let (sx, sy) = (xa.s, ya.s);
        // a tick within rounding of zero on a linear axis is zero (a log
        // axis has no zero: its small ticks are real values)
        let zero_band = |a: &Axis, scale: Scale| match scale {
            Scale::Linear => 1e-9 * (a.hi - a.lo).abs(),
            Scale::Log => 0.0,
        };
        let (zx, zy) = (zero_band(xa, self.x_scale), zero_band(ya, self.y_scale));
        let snap = |v: f64, z: f64| if v.abs() <= z { 0.0 } else { v };
        let x_label = self.x_label_drawn(self.time_span());
        crate::styled_mesh!(chart)
            .x_desc(x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&|v| tick(snap(*v, zx) * sx))
            .y_label_formatter(&|v| tick(snap(*v, zy) * sy))
            .draw()
            .map_err(&err)?;
        // the parts first, the totals last (on top), thicker and in black
        let (totals, parts): (Vec<Trace>, Vec<Trace>) = series.into_iter().partition(|t| t.total);
        for t in parts.into_iter().chain(totals) {
            let (color, width) = if t.total {
                (style::TOTAL_COLOUR, style::TOTAL_LINE)
            } else {
                (t.colour, style::LINE)
            };
            if self.points {
                chart
                    .draw_series(
                        t.pts
                            .iter()
                            .map(|&p| Circle::new(p, style::POINT_RADIUS, color.filled())),
                    )
                    .map_err(&err)?;
            }
            chart
                .draw_series(LineSeries::new(t.pts, color.stroke_width(width)))
                .map_err(&err)?;
        }
        // presented by the writer ([`style::write_svg`]), so that panels
        // can draw several plots on one canvas
        legend.draw(&strip)?;
        Ok(())
    }
}

impl Figure for LogLogPlot {
    fn write_svg(&self, path: &Path) -> Result<()> {
        let series = self.clean();
        style::write_svg(path, self.size_for(&series, SIZE), |root| {
            self.draw(root, series)
        })
    }

    fn write_png(&self, path: &Path) -> Result<()> {
        let series = self.clean();
        style::write_png(path, self.size_for(&series, SIZE), |root| {
            self.draw(root, series)
        })
    }
}

/// Several plots stacked in panels under one title, one quantity (one
/// unit) per panel: e.g. position, velocity and force of a simulation on
/// the same time axis. Each panel has its own y axis, numbers and legend.
#[derive(Clone, Debug)]
pub struct Panels {
    /// Title above the panels.
    pub title: String,
    /// The panels, top to bottom.
    pub panels: Vec<LogLogPlot>,
}

/// Height of the axes of one panel, px.
const PANEL_HEIGHT: u32 = 300;
/// Height of the title strip of [`Panels`], px.
const PANELS_TITLE: u32 = 50;

impl Panels {
    /// Panels under a title.
    pub fn new(title: impl Into<String>, panels: Vec<LogLogPlot>) -> Self {
        Panels {
            title: title.into(),
            panels,
        }
    }

    fn heights(&self) -> Vec<u32> {
        self.panels
            .iter()
            .map(|p| p.size_for(&p.clean(), (SIZE.0, PANEL_HEIGHT)).1)
            .collect()
    }

    fn size(&self) -> (u32, u32) {
        (SIZE.0, PANELS_TITLE + self.heights().iter().sum::<u32>())
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = style::err(&self.title);
        root.fill(&WHITE).map_err(&err)?;
        let (head, mut rest) = root.split_vertically(PANELS_TITLE);
        head.draw(&Text::new(
            self.title.clone(),
            (SIZE.0 as i32 / 2, PANELS_TITLE as i32 / 2),
            (FONT, style::TITLE_PX).into_font().color(&BLACK).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Center,
                ),
            ),
        ))
        .map_err(&err)?;
        for (p, h) in self.panels.iter().zip(self.heights()) {
            let (this, below) = rest.split_vertically(h);
            p.draw(this, p.clean())?;
            rest = below;
        }
        Ok(())
    }
}

impl Figure for Panels {
    fn write_svg(&self, path: &Path) -> Result<()> {
        style::write_svg(path, self.size(), |root| self.draw(root))
    }

    fn write_png(&self, path: &Path) -> Result<()> {
        style::write_png(path, self.size(), |root| self.draw(root))
    }
}

/// Plots named now and drawn later, all together: a command queues each
/// plot where it writes its other files (so the list of files keeps its
/// order) and [`PlotBatch::draw`] renders every SVG and PNG in parallel.
#[derive(Default)]
pub struct PlotBatch {
    /// (figure, SVG temporary path, PNG temporary path)
    jobs: Vec<(Box<dyn Figure>, PathBuf, PathBuf)>,
}

impl PlotBatch {
    /// Queue `plot` as `STEM.svg` and `STEM.png` in `out` (through its
    /// temporaries, see [`crate::output`]); returns both final paths.
    pub fn queue(
        &mut self,
        plot: impl Figure + 'static,
        out: &mut OutDir,
        stem: &str,
    ) -> Result<Vec<PathBuf>> {
        let (svg, png) = (format!("{stem}.svg"), format!("{stem}.png"));
        let (svg_path, png_path) = (out.path(&svg)?, out.path(&png)?);
        self.jobs.push((Box::new(plot), svg_path, png_path));
        Ok(vec![out.final_path(&svg), out.final_path(&png)])
    }

    /// Draw every queued plot (each SVG and each PNG one job, on rayon);
    /// the first error in queue order is returned.
    pub fn draw(self) -> Result<()> {
        use rayon::prelude::*;
        let results: Vec<Result<()>> = self
            .jobs
            .par_iter()
            .flat_map_iter(|(plot, svg, png)| [(plot, svg, false), (plot, png, true)])
            .map(|(plot, path, is_png)| {
                if is_png {
                    plot.write_png(path)
                } else {
                    plot.write_svg(path)
                }
            })
            .collect();
        results.into_iter().collect()
    }
}

/// Axis scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Scale {
    /// Logarithmic (the default; points <= 0 are skipped).
    #[default]
    Log,
    /// Linear.
    Linear,
}

/// The drawn range of one axis, in units of `s`.
struct Axis {
    scale: Scale,
    lo: f64,
    hi: f64,
    /// The data are divided by `s` before plotting; tick labels multiply
    /// back. plotters' log axis drops tick marks below f64::EPSILON (it
    /// takes them for its zero point), and displacement noise is ~1e-20 m.
    s: f64,
}

impl Axis {
    /// Range of data `lo..hi` with `pad` headroom at each end (fraction of
    /// the span, or of the decades for a log axis).
    fn new(scale: Scale, lo: f64, hi: f64, pad: f64) -> Axis {
        match scale {
            Scale::Log => {
                let s = 10f64.powf(lo.log10().floor());
                let (lo, hi) = (lo / s, hi / s);
                let (lo, hi) = if hi <= lo * (1.0 + 1e-12) {
                    (lo / 3.0, hi * 3.0)
                } else if pad > 0.0 {
                    let p = 10f64.powf(pad * (hi / lo).log10().max(0.2));
                    (lo / p, hi * p)
                } else {
                    (lo, hi)
                };
                // Under two decades, plotters labels only part of the
                // range; whole decades keep every label and grid line tidy.
                let (lo, hi) = if hi / lo < 100.0 {
                    (
                        10f64.powf(lo.log10().floor()),
                        10f64.powf(hi.log10().ceil()),
                    )
                } else {
                    (lo, hi)
                };
                Axis { scale, lo, hi, s }
            }
            Scale::Linear => {
                let m = lo.abs().max(hi.abs());
                let s = if m > 0.0 && !(1e-3..1e4).contains(&m) {
                    10f64.powf(m.log10().floor())
                } else {
                    1.0
                };
                let (lo, hi) = (lo / s, hi / s);
                let span = hi - lo;
                let (lo, hi) = if span <= 1e-12 * m.max(1e-300) / s {
                    (lo - 1.0, hi + 1.0)
                } else {
                    (lo - pad * span, hi + pad * span)
                };
                Axis { scale, lo, hi, s }
            }
        }
    }

    /// Position of `v` (already divided by `s`) as a fraction of the axis.
    fn frac(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Log => (v / self.lo).ln() / (self.hi / self.lo).ln(),
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
        }
    }
}

/// How far below a total's lowest point a log y axis reaches, decades.
const TOTAL_DECADES: i32 = 4;

/// Columns per plot width in [`decimate`]: about 1.4 pixels each on the
/// 1000-pixel PNG (plot area about 850 pixels).
const DECIMATE_BINS: usize = 600;

/// Thin a curve to what the plot can show: with x increasing and more than
/// two points per column of `bins` equal columns across the x axis, keep in
/// each column only its first, lowest, highest and last points (in their
/// order). Every drawn column then spans the same y range as the full
/// curve's, so resonance peaks and notches keep their exact heights; the
/// line within a column (under 1.5 pixels wide) is all that is simplified.
/// Curves with a decreasing x (a Nyquist-like path) are kept whole.
fn decimate(points: Vec<(f64, f64)>, xa: &Axis, bins: usize) -> Vec<(f64, f64)> {
    if points.len() <= 2 * bins || points.windows(2).any(|w| w[1].0 < w[0].0) {
        return points;
    }
    let column = |x: f64| ((xa.frac(x) * bins as f64).floor().max(-1.0) as i64).min(bins as i64);
    let mut kept = Vec::with_capacity(4 * bins + 4);
    let mut start = 0;
    while start < points.len() {
        let c = column(points[start].0);
        let mut end = start + 1;
        while end < points.len() && column(points[end].0) == c {
            end += 1;
        }
        let run = &points[start..end];
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in run.iter().enumerate() {
            if p.1 < run[lo].1 {
                lo = i;
            }
            if p.1 > run[hi].1 {
                hi = i;
            }
        }
        let mut idx = [0, lo.min(hi), lo.max(hi), run.len() - 1];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for i in idx {
            if i != last {
                kept.push(run[i]);
                last = i;
            }
        }
        start = end;
    }
    kept
}

/// The legend of a curve drawn once for several identical ones:
/// `a = b` for two, `a and 3 identical (b, c, d)` for more (the first three
/// named, then "...").
fn identical_label(first: &str, twins: &[String]) -> String {
    if twins.len() == 1 {
        return format!("{first} = {}", twins[0]);
    }
    let mut names: Vec<&str> = twins.iter().take(3).map(String::as_str).collect();
    if twins.len() > 3 {
        names.push("...");
    }
    format!(
        "{first} and {} identical ({})",
        twins.len(),
        names.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_svg_and_png_with_text() {
        let dir = std::env::temp_dir().join(format!("gwsus-plot-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // each set through its own output folder run, committed at once
        // (a second run of the same command would remove the first's files)
        let write_all = |p: &LogLogPlot, stem: &str| {
            let mut out = OutDir::create(&dir, stem).unwrap();
            let files = p.write_all(&mut out, stem);
            out.commit().unwrap();
            files
        };
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|i| {
                let f = 10f64.powf(i as f64 / 10.0);
                (f, 1e-7 / f)
            })
            .collect();
        let files = write_all(
            &LogLogPlot::new("test plot", "frequency (Hz)", "loss angle")
                .series("one over f", pts.clone())
                .series("with a zero", vec![(0.0, 1.0), (1.0, 2e-8), (100.0, 3e-9)]),
            "t",
        )
        .unwrap();
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        assert!(svg.contains("frequency (Hz)") && svg.contains("one over f"));
        let png = std::fs::read(&files[1]).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let phase: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(f, _)| (f, -90.0 * f / (1.0 + f)))
            .collect();
        let lin = write_all(
            &LogLogPlot::new("phase", "frequency (Hz)", "phase (deg)")
                .y_scale(Scale::Linear)
                .series("phase", phase),
            "lin",
        )
        .unwrap();
        assert!(std::fs::read_to_string(&lin[0])
            .unwrap()
            .contains("phase (deg)"));
        // sixteen decades on a log axis: the small ticks are values, not 0
        let deep: Vec<(f64, f64)> = (0..50)
            .map(|i| {
                (
                    10f64.powf(i as f64 / 10.0),
                    10f64.powf(-14.0 - 0.33 * i as f64),
                )
            })
            .collect();
        let deep_files = write_all(
            &LogLogPlot::new("deep", "f (Hz)", "x (m)").series("x", deep),
            "deep",
        )
        .unwrap();
        let deep_svg = std::fs::read_to_string(&deep_files[0]).unwrap();
        assert!(deep_svg.contains("\n1e-26\n"), "no 1e-26 tick");
        assert!(!deep_svg.contains("\n0\n"), "a log tick labelled 0");
        let tiny: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 1e-20 * i as f64)).collect();
        LogLogPlot::new("linear-linear", "t (s)", "x (m)")
            .x_scale(Scale::Linear)
            .y_scale(Scale::Linear)
            .series("x", tiny)
            .write_png(&dir.join("ll.png"))
            .unwrap();
        assert!(LogLogPlot::new("empty", "x", "y")
            .write_svg(&dir.join("e.svg"))
            .is_err());
        if std::env::var_os("GWSUS_KEEP_PLOTS").is_none() {
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }

    #[test]
    fn decimation_keeps_every_peak_and_the_ends() {
        // a Q = 1e4 resonance at 37 Hz on a 1/f^2 slope, 20 000 log points
        let n = 20_000;
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let f = 10f64.powf(4.0 * i as f64 / (n - 1) as f64);
                let (r, q) = (f / 37.0, 1e4);
                let y = 1.0 / (f * f) / ((1.0 - r * r).powi(2) + (r / q).powi(2)).sqrt();
                (f, y)
            })
            .collect();
        let xa = Axis::new(Scale::Log, 1.0, 1e4, 0.0);
        let thin = decimate(pts.clone(), &xa, 600);
        assert!(
            thin.len() <= 4 * 601 && thin.len() < n / 5,
            "{}",
            thin.len()
        );
        assert_eq!(thin[0], pts[0]);
        assert_eq!(thin[thin.len() - 1], pts[n - 1]);
        // every kept point is one of the curve's, in order
        assert!(thin.windows(2).all(|w| w[0].0 < w[1].0));
        let max = |v: &[(f64, f64)]| v.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = |v: &[(f64, f64)]| v.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert_eq!(max(&thin), max(&pts));
        assert_eq!(min(&thin), min(&pts));
        // in every column the thinned curve spans the full curve's y range
        for c in 0..600 {
            let col = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
                v.iter()
                    .copied()
                    .filter(|p| (xa.frac(p.0) * 600.0).floor() as usize == c)
                    .collect()
            };
            let (a, b) = (col(&pts), col(&thin));
            if !a.is_empty() {
                assert_eq!((min(&a), max(&a)), (min(&b), max(&b)), "column {c}");
            }
        }
        // short curves and curves going back in x are drawn whole
        assert_eq!(decimate(pts[..1000].to_vec(), &xa, 600).len(), 1000);
        let mut back = pts.clone();
        back.swap(10, 11);
        assert_eq!(decimate(back, &xa, 600).len(), n);
    }

    #[test]
    fn identical_curves_drawn_once_and_the_total_last() {
        let pts =
            |k: f64| -> Vec<(f64, f64)> { (1..200).map(|i| (i as f64, k / (i as f64))).collect() };
        let p = LogLogPlot::new("t", "x", "y")
            .total("the total", pts(4.0))
            .series("ribbon-1", pts(1.0))
            .series("ribbon-2", pts(1.0))
            .series("ribbon-3", pts(1.0 + 1e-14))
            .series("ribbon-4", pts(1.0))
            .series("clamp", pts(0.5));
        let t = p.clean();
        assert_eq!(
            t.len(),
            3,
            "{:?}",
            t.iter().map(|t| &t.label).collect::<Vec<_>>()
        );
        assert_eq!(
            t[1].label,
            "ribbon-1 and 3 identical (ribbon-2, ribbon-3, ribbon-4)"
        );
        assert_eq!(t[2].label, "clamp");
        // the parts take the palette in order, the total none
        assert!(
            t[0].total
                && !t[1].total
                && (t[1].colour, t[2].colour) == (style::colour(0), style::colour(1))
        );
        // two identical: a = b; a curve differing by 1e-9 stays its own
        let q = LogLogPlot::new("t", "x", "y")
            .series("a", pts(1.0))
            .series("b", pts(1.0))
            .series("c", pts(1.0 + 1e-9));
        let labels: Vec<String> = q.clean().into_iter().map(|t| t.label).collect();
        assert_eq!(labels, ["a = b", "c"]);
        // in the SVG the total is the last curve drawn, 3 px wide, black
        let dir = std::env::temp_dir().join(format!("gwsus-total-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.svg");
        p.write_svg(&path).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let last = svg.rfind("<polyline").unwrap();
        let tail = &svg[last..];
        assert!(
            tail.contains("stroke=\"#000000\"") && tail.contains("stroke-width=\"3\""),
            "the last polyline is the total, black and 3 px: {}",
            &tail[..tail.len().min(200)]
        );
        // a negligible part does not stretch a log axis under a total: the
        // axis stops 4 decades below the total's lowest point
        let tiny = LogLogPlot::new("t", "x", "y")
            .total(
                "total",
                (1..50).map(|i| (i as f64, 1e-18 / i as f64)).collect(),
            )
            .series("stretch", (1..50).map(|i| (i as f64, 1e-32)).collect());
        tiny.write_svg(&path).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains("\n1e-20\n"), "no 1e-20 tick");
        assert!(
            !svg.contains("\n1e-30\n") && !svg.contains("\n1e-32\n"),
            "axis stretched"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// `(x, y, w, h)` of each `<rect>` of an SVG with the given stroke.
    fn rects_with_stroke(svg: &str, stroke: &str) -> Vec<(f64, f64, f64, f64)> {
        let attr = |tag: &str, name: &str| -> f64 {
            let k = format!(" {name}=\"");
            let i = tag.find(&k).unwrap() + k.len();
            tag[i..i + tag[i..].find('"').unwrap()].parse().unwrap()
        };
        svg.split("<rect")
            .skip(1)
            .map(|t| &t[..t.find("/>").unwrap()])
            .filter(|t| t.contains(&format!("stroke=\"{stroke}\"")))
            .map(|t| {
                (
                    attr(t, "x"),
                    attr(t, "y"),
                    attr(t, "width"),
                    attr(t, "height"),
                )
            })
            .collect()
    }

    /// Every point of every `<polyline>` of an SVG (the curves: legend
    /// marks are bars, not polylines).
    fn polyline_points(svg: &str) -> Vec<(f64, f64)> {
        svg.split("<polyline")
            .skip(1)
            .flat_map(|t| {
                let i = t.find("points=\"").unwrap() + 8;
                let pts = &t[i..i + t[i..].find('"').unwrap()];
                pts.split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect::<Vec<(f64, f64)>>()
            })
            .collect()
    }

    #[test]
    fn the_legend_covers_no_data() {
        // curves filling every corner of the axes, and a long legend
        let dir = std::env::temp_dir().join(format!("gwsus-legend-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut p = LogLogPlot::new("legend", "x", "y")
            .x_scale(Scale::Linear)
            .y_scale(Scale::Linear);
        for k in 0..9 {
            let pts = (0..=100)
                .map(|i| {
                    let x = i as f64 / 100.0;
                    (x, (x * (k as f64 + 1.0) * 3.0).sin() * (1.0 + k as f64))
                })
                .collect();
            p = p.series(format!("a curve with a long name, number {k}"), pts);
        }
        let path = dir.join("l.svg");
        p.write_svg(&path).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let boxes = rects_with_stroke(&svg, "#505050");
        assert_eq!(boxes.len(), 1, "one legend box");
        let (bx, by, bw, bh) = boxes[0];
        let pts = polyline_points(&svg);
        assert!(pts.len() > 900, "{} points", pts.len());
        let under: Vec<_> = pts
            .iter()
            .filter(|&&(x, y)| x >= bx && x <= bx + bw && y >= by && y <= by + bh)
            .collect();
        assert!(under.is_empty(), "data under the legend: {:?}", &under[..1]);
        // every label is in the legend
        for k in 0..9 {
            assert!(svg.contains(&format!("number {k}\n")), "label {k}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_material_keeps_its_colour_across_figures() {
        let pts =
            |k: f64| -> Vec<(f64, f64)> { (1..50).map(|i| (i as f64, k * i as f64)).collect() };
        // sapphire is the first curve of one plot and the third of another
        let a = LogLogPlot::new("a", "x", "y")
            .material("sapphire", "sapphire", pts(1.0))
            .material("silicon", "silicon", pts(2.0));
        let b = LogLogPlot::new("b", "x", "y")
            .series("something else", pts(3.0))
            .material("niobium", "niobium", pts(4.0))
            .material("sapphire", "sapphire fibre 20 K", pts(5.0))
            .material("sapphire", "sapphire ribbon 300 K", pts(6.0));
        let col = |p: &LogLogPlot, label: &str| {
            p.clean()
                .into_iter()
                .find(|t| t.label == label)
                .unwrap()
                .colour
        };
        let sapphire = style::material_colour("sapphire");
        assert_eq!(col(&a, "sapphire"), sapphire);
        assert_eq!(col(&b, "sapphire fibre 20 K"), sapphire);
        // a second curve of the same material: the colour faded
        assert_eq!(col(&b, "sapphire ribbon 300 K"), style::faded(sapphire));
        assert_ne!(col(&a, "silicon"), sapphire);
    }

    #[test]
    fn time_axes_take_the_unit_of_the_span() {
        let dir = std::env::temp_dir().join(format!("gwsus-time-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // a 2 ms response: the axis reads ms, the ticks 0 .. 2
        let pts: Vec<(f64, f64)> = (0..=200)
            .map(|i| (i as f64 * 1e-5, (i as f64).sqrt()))
            .collect();
        let p = LogLogPlot::new("t", "time", "x (m)")
            .time_axis()
            .y_scale(Scale::Linear)
            .series("x", pts.clone());
        let panels = Panels::new(
            "two quantities",
            vec![
                p.clone(),
                LogLogPlot::new("", "time", "force (N)")
                    .time_axis()
                    .y_scale(Scale::Linear)
                    .series("force", pts.iter().map(|&(t, y)| (t, -y)).collect()),
            ],
        );
        let path = dir.join("p.svg");
        panels.write_svg(&path).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            svg.matches("\ntime (ms)\n").count(),
            2,
            "a time axis in ms per panel"
        );
        assert!(svg.contains("\nx (m)\n") && svg.contains("\nforce (N)\n"));
        assert!(
            svg.contains("\n2\n") && !svg.contains("\n0.002\n"),
            "ticks in ms"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
