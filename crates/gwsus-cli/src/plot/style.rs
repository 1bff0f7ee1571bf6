//! The one plot style of every `gwsus` figure: the font, the palette and
//! the colour of each material, stroke widths, text sizes, tick and time
//! formatting, the legend (drawn in a strip under the axes, off the data)
//! and the backends (every plot an SVG and a PNG of the same drawing).
//!
//! Command files draw through this module and [`crate::plot`]: they name
//! no colours, widths, fonts or backends of their own (a test in
//! `crates/gwsus-cli/tests/plot_style.rs` reads them for that).

use crate::output::OutDir;
use anyhow::{anyhow, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use std::sync::Once;

/// Font family name under which the embedded font is registered.
pub const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Register the embedded DejaVu Sans font (`assets/DejaVuSans.ttf`, through
/// plotters' `ab_glyph` backend), so text renders the same on every
/// machine and needs no system fonts. Idempotent.
pub fn register_font() {
    REGISTER.call_once(|| {
        // The font is part of the binary; failure here is a build defect
        // that the plot tests catch.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// Pixel size of a standard plot (PNG, and the SVG view box), before the
/// legend strip is added under it.
pub const SIZE: (u32, u32) = (1000, 700);

/// Title text size, px.
pub const TITLE_PX: u32 = 24;
/// Axis description text size, px.
pub const AXIS_PX: u32 = 19;
/// Tick label text size, px.
pub const TICK_PX: u32 = 16;
/// Legend text size, px.
pub const LEGEND_PX: u32 = 15;
/// Outer margin of a chart, px.
pub const MARGIN: u32 = 20;
/// Height of the x tick-label area, px.
pub const X_LABEL_AREA: u32 = 55;
/// Width of the y tick-label area, px (room for `1.0e-20`).
pub const Y_LABEL_AREA: u32 = 95;

/// Stroke width of an ordinary curve, px.
pub const LINE: u32 = 2;
/// Stroke width of a total (drawn last, in [`TOTAL_COLOUR`]), px.
pub const TOTAL_LINE: u32 = 3;
/// Stroke width of markers, outlines and contours, px.
pub const THIN: u32 = 1;
/// Radius of a data-point marker, px.
pub const POINT_RADIUS: u32 = 3;
/// Background of every figure.
pub const BACKGROUND: RGBColor = WHITE;
/// Dash and gap of a dashed marker line (a UGF), px.
pub const DASH: (u32, u32) = (6, 4);
/// Size of a cross marker (the -1 point), px.
pub const CROSS_PX: u32 = 6;
/// Colour of a total.
pub const TOTAL_COLOUR: RGBColor = BLACK;
/// Colour of reference lines and markers (unity gain, UGF, outlines).
pub const INK: RGBColor = BLACK;
/// Colour of a point to avoid (the -1 point of a Nyquist plot).
pub const ALERT: RGBColor = RGBColor(214, 39, 40);
/// Grid lines.
pub const GRID: RGBColor = RGBColor(235, 235, 235);
/// Cells with no value (infeasible or failed points of a heat map).
pub const NO_VALUE: RGBColor = RGBColor(200, 200, 200);
/// Border of the legend box (a colour of its own, so tests find the box
/// in an SVG).
pub const LEGEND_BORDER: RGBColor = RGBColor(80, 80, 80);

/// The palette of curves in order (matplotlib's "tab10" without the grey
/// and olive, which read poorly on white).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The `i`-th colour of the palette (repeating).
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The colour of a material, the same in every figure that colours by
/// material. Matched on the material's name as the database spells it
/// (`gwsus materials`), case-insensitive, with any suffix (`sapphire
/// fibre 20 K`) allowed after the name; other names get a colour from a
/// hash of the name, still the same in every figure.
pub fn material_colour(name: &str) -> RGBColor {
    const KNOWN: [(&str, RGBColor); 9] = [
        ("fused-silica", RGBColor(31, 119, 180)),
        ("sapphire", RGBColor(214, 39, 40)),
        ("silicon", RGBColor(44, 160, 44)),
        ("niobium", RGBColor(255, 127, 14)),
        ("tungsten", RGBColor(148, 103, 189)),
        ("steel-c85", RGBColor(140, 86, 75)),
        ("stainless-steel", RGBColor(227, 119, 194)),
        ("aluminium", RGBColor(23, 190, 207)),
        ("brass", RGBColor(188, 189, 34)),
    ];
    let key = name.trim().to_ascii_lowercase().replace([' ', '_'], "-");
    if let Some((_, c)) = KNOWN
        .iter()
        .filter(|(k, _)| key == *k || key.starts_with(&format!("{k}-")))
        .max_by_key(|(k, _)| k.len())
    {
        return *c;
    }
    // FNV-1a of the name picks a hue; fixed saturation and value
    let h = key.bytes().fold(0xcbf29ce484222325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100000001b3)
    });
    let hue = (h % 360) as f64;
    let c = HSLColor(hue / 360.0, 0.65, 0.42).to_rgba();
    RGBColor(c.0, c.1, c.2)
}

/// `c` faded towards white (40 % of the colour): mirror images and
/// reference lines drawn under the data.
pub fn faded(c: RGBColor) -> RGBColor {
    let f = |v: u8| (255.0 - 0.4 * (255.0 - v as f64)).round() as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

/// A sequential colour ramp for values in 0..1 (viridis through five
/// anchors): heat maps.
pub fn sequential(t: f64) -> RGBColor {
    ramp(
        &[
            (68.0, 1.0, 84.0),
            (59.0, 82.0, 139.0),
            (33.0, 145.0, 140.0),
            (94.0, 201.0, 98.0),
            (253.0, 231.0, 37.0),
        ],
        t,
    )
}

/// A diverging colour ramp for values in 0..1, blue through white to red:
/// potentials from -V/2 to +V/2.
pub fn diverging(t: f64) -> RGBColor {
    ramp(
        &[
            (33.0, 102.0, 172.0),
            (146.0, 197.0, 222.0),
            (247.0, 247.0, 247.0),
            (244.0, 165.0, 130.0),
            (178.0, 24.0, 43.0),
        ],
        t,
    )
}

fn ramp(a: &[(f64, f64, f64); 5], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.5
    } * 4.0;
    let k = (t.floor() as usize).min(3);
    let f = t - k as f64;
    let (p, q) = (a[k], a[k + 1]);
    let mix = |u: f64, v: f64| (u + (v - u) * f).round() as u8;
    RGBColor(mix(p.0, q.0), mix(p.1, q.1), mix(p.2, q.2))
}

/// Tick label: plain numbers for 0.01..10000, otherwise `1e-7` style.
pub fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        if (m - 1.0).abs() < 1e-9 {
            format!("1e{e}")
        } else {
            format!("{m:.1}e{e}")
        }
    }
}

/// The unit of a time axis chosen from the span of the times: `(factor,
/// unit)` with `t * factor` in `unit`; s from 1 s up, ms from 1 ms, us
/// from 1 us, ns below.
pub fn time_unit(span_s: f64) -> (f64, &'static str) {
    let a = span_s.abs();
    if !a.is_finite() || a >= 1.0 {
        (1.0, "s")
    } else if a >= 1e-3 {
        (1e3, "ms")
    } else if a >= 1e-6 {
        (1e6, "us")
    } else {
        (1e9, "ns")
    }
}

/// Map a plotters drawing error to an error naming the plot.
pub fn err<E: std::fmt::Display>(what: &str) -> impl Fn(E) -> anyhow::Error + '_ {
    move |e| anyhow!("plot {what}: {e}")
}

/// One entry of a legend.
#[derive(Clone, Debug)]
pub struct LegendEntry {
    /// Text.
    pub label: String,
    /// Colour of the mark.
    pub colour: RGBColor,
    /// Stroke width of the curve it names.
    pub width: u32,
    /// A dashed reference line (a marker) rather than a curve.
    pub dashed: bool,
}

/// A legend drawn in a strip under the axes, so it never covers data:
/// entries in as many columns as fit the width, each a coloured mark and
/// its text, in a box with a [`LEGEND_BORDER`] frame.
#[derive(Clone, Debug, Default)]
pub struct Legend {
    /// The entries, in order.
    pub entries: Vec<LegendEntry>,
}

const LEGEND_ROW: u32 = 22;
const LEGEND_MARK: i32 = 26;
const LEGEND_PAD: i32 = 10;

impl Legend {
    /// Add an entry.
    pub fn push(&mut self, label: impl Into<String>, colour: RGBColor, width: u32, dashed: bool) {
        self.entries.push(LegendEntry {
            label: label.into(),
            colour,
            width,
            dashed,
        });
    }

    fn text_width(label: &str) -> i32 {
        register_font();
        (FONT, LEGEND_PX)
            .into_font()
            .box_size(label)
            .map(|(w, _)| w as i32)
            // without the font, a generous estimate
            .unwrap_or(label.chars().count() as i32 * LEGEND_PX as i32 * 6 / 10)
    }

    /// Width of the widest entry, px.
    fn widest(&self) -> i32 {
        self.entries
            .iter()
            .map(|e| Self::text_width(&e.label))
            .max()
            .unwrap_or(0)
            + LEGEND_MARK
            + 3 * LEGEND_PAD
    }

    /// Columns and rows for a figure `width` px wide.
    fn grid(&self, width: u32) -> (usize, usize) {
        if self.entries.is_empty() {
            return (0, 0);
        }
        let room = width as i32 - 2 * MARGIN as i32 - 2 * LEGEND_PAD;
        let cols = ((room / self.widest().max(1)).max(1) as usize).min(self.entries.len());
        (cols, self.entries.len().div_ceil(cols))
    }

    /// Height of the strip the legend needs in a figure `width` px wide
    /// (0 without entries).
    pub fn height(&self, width: u32) -> u32 {
        let (_, rows) = self.grid(width);
        if rows == 0 {
            0
        } else {
            rows as u32 * LEGEND_ROW + 2 * LEGEND_PAD as u32 + MARGIN / 2
        }
    }

    /// Draw the legend in `area` (the strip of [`Legend::height`]).
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        if self.entries.is_empty() {
            return Ok(());
        }
        let e = err("legend");
        let (w, _) = area.dim_in_pixel();
        let (cols, rows) = self.grid(w);
        // columns as wide as the widest entry, spread over the width when
        // the entries fill a row, else the box just fits them
        let full = w as i32 - 2 * MARGIN as i32;
        let col_w = if rows > 1 {
            full / cols as i32
        } else {
            self.widest().min(full / cols as i32)
        };
        let x0 = MARGIN as i32;
        let x1 = (x0 + cols as i32 * col_w + LEGEND_PAD).min(w as i32 - MARGIN as i32);
        let y0 = 0;
        let box_h = rows as i32 * LEGEND_ROW as i32 + 2 * LEGEND_PAD;
        area.draw(&Rectangle::new(
            [(x0, y0), (x1, y0 + box_h)],
            ShapeStyle::from(&WHITE).filled(),
        ))
        .map_err(&e)?;
        area.draw(&Rectangle::new(
            [(x0, y0), (x1, y0 + box_h)],
            LEGEND_BORDER.stroke_width(THIN),
        ))
        .map_err(&e)?;
        for (k, entry) in self.entries.iter().enumerate() {
            let (c, r) = ((k % cols) as i32, (k / cols) as i32);
            let x = x0 + LEGEND_PAD + c * col_w;
            let y = y0 + LEGEND_PAD + r * LEGEND_ROW as i32 + LEGEND_ROW as i32 / 2;
            // the mark is a bar (a rect), so every polyline of the SVG is
            // a curve of the plot
            let half = (entry.width.max(1) as i32 + 1) / 2;
            if entry.dashed {
                for d in 0..3 {
                    let a = x + d * 10;
                    area.draw(&Rectangle::new(
                        [(a, y - half), (a + 6, y + half)],
                        entry.colour.filled(),
                    ))
                    .map_err(&e)?;
                }
            } else {
                area.draw(&Rectangle::new(
                    [(x, y - half), (x + LEGEND_MARK, y + half)],
                    entry.colour.filled(),
                ))
                .map_err(&e)?;
            }
            area.draw(&Text::new(
                entry.label.clone(),
                (x + LEGEND_MARK + LEGEND_PAD, y),
                (FONT, LEGEND_PX)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(&e)?;
        }
        Ok(())
    }
}

/// Split a figure into the area for the axes and the strip for `legend`
/// under it.
pub fn with_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    legend: &Legend,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let (w, h) = root.dim_in_pixel();
    root.split_vertically(h.saturating_sub(legend.height(w)))
}

/// Draw with `draw` on an RGB bitmap of `size` pixels and write it to `path`
/// as a PNG with the encoder's fast compression and adaptive filtering:
/// the same pixels as plotters' own `BitMapBackend::new(path, ..)` (whose
/// default zlib level took most of the time of a `gwsus report`), in files
/// about 1.3x larger.
pub fn write_png<F>(path: &Path, size: (u32, u32), draw: F) -> Result<()>
where
    F: FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<()>,
{
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    register_font();
    let mut pixels = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        draw(root.clone())?;
        root.present().map_err(err("PNG"))?;
    }
    let file =
        std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
    PngEncoder::new_with_quality(
        std::io::BufWriter::new(file),
        CompressionType::Fast,
        FilterType::Adaptive,
    )
    .write_image(&pixels, size.0, size.1, image::ColorType::Rgb8)
    .with_context(|| format!("writing {}", path.display()))
}

/// Draw with `draw` on an SVG of `size` pixels written to `path`.
pub fn write_svg<F>(path: &Path, size: (u32, u32), draw: F) -> Result<()>
where
    F: FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> Result<()>,
{
    register_font();
    let root = SVGBackend::new(path, size).into_drawing_area();
    draw(root.clone()).with_context(|| format!("drawing {}", path.display()))?;
    root.present()
        .map_err(err("SVG"))
        .with_context(|| format!("writing {}", path.display()))
}

/// A figure that can be written as SVG and as PNG (the same drawing on
/// both backends): every plot of `gwsus` is one.
pub trait Figure: Send + Sync {
    /// Write the figure as an SVG file.
    fn write_svg(&self, path: &Path) -> Result<()>;
    /// Write the figure as a PNG file.
    fn write_png(&self, path: &Path) -> Result<()>;

    /// Write one file, SVG or PNG by the extension of `path` (the older
    /// `--plot FILE` spellings); other extensions are refused before
    /// anything is drawn.
    fn write_by_extension(&self, path: &Path) -> Result<()> {
        match plot_format(path)? {
            PlotFormat::Png => OutDir::write_file_with(path, |tmp| self.write_png(tmp)),
            PlotFormat::Svg => OutDir::write_file_with(path, |tmp| self.write_svg(tmp)),
        }
    }
}

/// The format of a `--plot FILE`, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlotFormat {
    /// `.svg`
    Svg,
    /// `.png`
    Png,
}

/// The format a `--plot FILE` names: `.svg` or `.png` (case-insensitive);
/// anything else is an error naming the file.
pub fn plot_format(path: &Path) -> Result<PlotFormat> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("svg") => Ok(PlotFormat::Svg),
        Some("png") => Ok(PlotFormat::Png),
        _ => Err(anyhow!(
            "--plot {}: the plot is written as SVG or PNG: name the file .svg or .png",
            path.display()
        )),
    }
}

/// Write `figure` as `STEM.svg` and `STEM.png` into `out` (through its
/// temporaries, see [`crate::output`]); returns both final paths.
pub fn write_pair(out: &mut OutDir, stem: &str, figure: &dyn Figure) -> Result<Vec<PathBuf>> {
    let (svg, png) = (format!("{stem}.svg"), format!("{stem}.png"));
    figure.write_svg(&out.path(&svg)?)?;
    figure.write_png(&out.path(&png)?)?;
    Ok(vec![out.final_path(&svg), out.final_path(&png)])
}

/// A chart's common mesh style: grid colour, fonts and the tick formatter
/// [`tick`] on both axes (y numbers on every plot).
#[macro_export]
macro_rules! styled_mesh {
    ($chart:expr) => {
        $chart
            .configure_mesh()
            .label_style(($crate::plot::style::FONT, $crate::plot::style::TICK_PX))
            .axis_desc_style(($crate::plot::style::FONT, $crate::plot::style::AXIS_PX))
            .light_line_style($crate::plot::style::GRID)
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels() {
        assert_eq!(tick(100.0), "100");
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(1e-7), "1e-7");
        assert_eq!(tick(3e5), "3.0e5");
    }

    #[test]
    fn time_units_follow_the_span() {
        assert_eq!(time_unit(5.0), (1.0, "s"));
        assert_eq!(time_unit(0.02), (1e3, "ms"));
        assert_eq!(time_unit(5e-4), (1e6, "us"));
        assert_eq!(time_unit(3e-8), (1e9, "ns"));
    }

    #[test]
    fn material_colours_are_stable_and_distinct() {
        assert_eq!(material_colour("sapphire"), material_colour("Sapphire"));
        assert_eq!(
            material_colour("sapphire"),
            material_colour("sapphire fibre 20 K")
        );
        assert_eq!(
            material_colour("fused-silica"),
            material_colour("fused silica")
        );
        let names = [
            "fused-silica",
            "sapphire",
            "silicon",
            "niobium",
            "tungsten",
            "steel-c85",
            "stainless-steel",
            "aluminium",
            "brass",
        ];
        for (i, a) in names.iter().enumerate() {
            for b in &names[i + 1..] {
                assert_ne!(material_colour(a), material_colour(b), "{a} {b}");
            }
        }
        // an unknown material: the same colour each time
        assert_eq!(
            material_colour("unobtainium"),
            material_colour("unobtainium")
        );
    }
}
