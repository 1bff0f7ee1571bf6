//! Colour maps of a scalar field on a rectangle (the potential of `gwsus
//! field`), with a colour bar carrying numbers and units, and the outlines
//! of the bodies in the field (electrodes, substrate, test mass) drawn
//! and named on top.

use super::style::{self, Figure, FONT};
use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// A body drawn as an outline over the map: an axis-aligned rectangle in
/// the map's units, clipped to the view.
#[derive(Clone, Debug)]
pub struct Outline {
    /// Name written inside the outline (`electrode 1`, `substrate`).
    pub label: String,
    /// (x0, x1, y0, y1), the map's units.
    pub rect: (f64, f64, f64, f64),
}

/// A colour map of values on a regular grid of cells.
#[derive(Clone, Debug)]
pub struct FieldMap {
    /// Title.
    pub title: String,
    /// x label (with units).
    pub x_label: String,
    /// y label (with units).
    pub y_label: String,
    /// x range of the view.
    pub x: (f64, f64),
    /// y range of the view.
    pub y: (f64, f64),
    /// `values[i][j]`: the cell `i` of `nx` across, `j` of `ny` up (NaN:
    /// no value, drawn grey).
    pub values: Vec<Vec<f64>>,
    /// Values mapped to the ends of the colour bar.
    pub range: (f64, f64),
    /// Label of the colour bar (quantity and unit, `potential (V)`).
    pub bar_label: String,
    /// Bodies drawn on top.
    pub outlines: Vec<Outline>,
}

/// Width of the colour-bar strip, px.
const BAR_STRIP: u32 = 150;
/// Size of a field map, px.
const MAP_SIZE: (u32, u32) = (1000, 620);
/// Text size of outline names, px.
const OUTLINE_PX: u32 = 13;

impl FieldMap {
    fn colour(&self, v: f64) -> RGBColor {
        if !v.is_finite() {
            return style::NO_VALUE;
        }
        let (lo, hi) = self.range;
        style::diverging(if hi > lo { (v - lo) / (hi - lo) } else { 0.5 })
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = style::err(&self.title);
        let nx = self.values.len();
        let ny = self.values.first().map_or(0, Vec::len);
        if nx == 0 || ny == 0 || self.x.1 <= self.x.0 || self.y.1 <= self.y.0 {
            return Err(anyhow!("plot {:?}: an empty map", self.title));
        }
        root.fill(&WHITE).map_err(&err)?;
        let (w, _) = root.dim_in_pixel();
        let (left, bar) = root.split_horizontally(w - BAR_STRIP);
        let mut chart = ChartBuilder::on(&left)
            .caption(&self.title, (FONT, style::TITLE_PX - 4))
            .margin(style::MARGIN)
            .x_label_area_size(style::X_LABEL_AREA)
            .y_label_area_size(style::Y_LABEL_AREA - 25)
            .build_cartesian_2d(self.x.0..self.x.1, self.y.0..self.y.1)
            .map_err(&err)?;
        crate::styled_mesh!(chart)
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&|v| style::tick(*v))
            .y_label_formatter(&|v| style::tick(*v))
            .draw()
            .map_err(&err)?;
        let (dx, dy) = (
            (self.x.1 - self.x.0) / nx as f64,
            (self.y.1 - self.y.0) / ny as f64,
        );
        let mut cells = Vec::with_capacity(nx * ny);
        for (i, col) in self.values.iter().enumerate() {
            for (j, &v) in col.iter().enumerate() {
                let (x0, y0) = (self.x.0 + i as f64 * dx, self.y.0 + j as f64 * dy);
                cells.push(Rectangle::new(
                    [(x0, y0), (x0 + dx, y0 + dy)],
                    self.colour(v).filled(),
                ));
            }
        }
        chart.draw_series(cells).map_err(&err)?;
        // the outlines, clipped to the view, each named inside; a body
        // thinner than MIN_PX (an electrode of microns) is drawn MIN_PX
        // thick about its centre so that it shows
        const MIN_PX: f64 = 4.0;
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let min_dx = MIN_PX * (self.x.1 - self.x.0) / pw.max(1) as f64;
        let min_dy = MIN_PX * (self.y.1 - self.y.0) / ph.max(1) as f64;
        let widen = |a: f64, b: f64, min: f64| {
            if b - a < min {
                let c = 0.5 * (a + b);
                (c - 0.5 * min, c + 0.5 * min)
            } else {
                (a, b)
            }
        };
        for o in &self.outlines {
            let (x0, x1) = (o.rect.0.max(self.x.0), o.rect.1.min(self.x.1));
            let (y0, y1) = (o.rect.2.max(self.y.0), o.rect.3.min(self.y.1));
            if x1 < x0 || y1 < y0 {
                continue;
            }
            let (x0, x1) = widen(x0, x1, min_dx);
            let (y0, y1) = widen(y0, y1, min_dy);
            chart
                .draw_series([PathElement::new(
                    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)],
                    style::INK.stroke_width(style::LINE),
                )])
                .map_err(&err)?;
            let (px0, py0) = chart.backend_coord(&(x0, y0));
            let (px1, py1) = chart.backend_coord(&(x1, y1));
            let size = (FONT, OUTLINE_PX).into_font().box_size(&o.label).ok();
            let fits = size.is_some_and(|(tw, th)| {
                (px1 - px0).unsigned_abs() > tw + 4 && (py0 - py1).unsigned_abs() > th + 2
            });
            if fits {
                chart
                    .plotting_area()
                    .draw(&Text::new(
                        o.label.clone(),
                        ((x0 + x1) / 2.0, (y0 + y1) / 2.0),
                        (FONT, OUTLINE_PX)
                            .into_font()
                            .color(&style::INK)
                            .pos(Pos::new(HPos::Center, VPos::Center)),
                    ))
                    .map_err(&err)?;
            }
        }
        // the colour bar: the ramp over the range, with numbers and units
        let (lo, hi) = self.range;
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 1.0, lo + 1.0)
        };
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(style::MARGIN + style::TITLE_PX + 10)
            .margin_bottom(style::MARGIN + style::X_LABEL_AREA)
            .margin_right(style::MARGIN)
            .y_label_area_size(0)
            .right_y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(&err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .label_style((FONT, style::TICK_PX))
            .axis_desc_style((FONT, style::AXIS_PX - 2))
            .y_desc(self.bar_label.as_str())
            .y_label_formatter(&|v| style::tick(*v))
            .draw()
            .map_err(&err)?;
        let steps = 100;
        cb.draw_series((0..steps).map(|k| {
            let (a, b) = (
                lo + (hi - lo) * k as f64 / steps as f64,
                lo + (hi - lo) * (k + 1) as f64 / steps as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                style::diverging(k as f64 / (steps - 1) as f64).filled(),
            )
        }))
        .map_err(&err)?;
        root.present().map_err(&err)?;
        Ok(())
    }
}

impl Figure for FieldMap {
    fn write_svg(&self, path: &Path) -> Result<()> {
        style::write_svg(path, MAP_SIZE, |root| self.draw(root))
    }

    fn write_png(&self, path: &Path) -> Result<()> {
        style::write_png(path, MAP_SIZE, |root| self.draw(root))
    }
}
