//! Heat maps with contour lines for 2-D sweeps (`gwsus sweep`): one cell
//! per point on the grid of the two varied parameters (cells in index
//! space, axes labelled with the values), the colour a linear or log ramp
//! of the metric, infeasible or failed points grey, and contours at five
//! levels by marching squares on the cell centres.

use crate::plot::style::{self, Figure, FONT};
use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::path::Path;

/// A 2-D grid of a metric: `z[i][j]` at `x[i]`, `y[j]` (`None`: no value
/// or infeasible).
pub struct Grid2 {
    /// Title.
    pub title: String,
    /// x label.
    pub x_label: String,
    /// y label.
    pub y_label: String,
    /// x values.
    pub x: Vec<f64>,
    /// y values.
    pub y: Vec<f64>,
    /// values.
    pub z: Vec<Vec<Option<f64>>>,
}

impl Grid2 {
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, plotters::coord::Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |x: &dyn std::fmt::Display| anyhow!("heat map: {x}");
        root.fill(&style::BACKGROUND).map_err(|x| e(&x))?;
        let vals: Vec<f64> = self.z.iter().flatten().flatten().copied().collect();
        if vals.is_empty() {
            return Err(anyhow!("heat map {:?}: no values", self.title));
        }
        let (lo, hi) = vals
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let log = lo > 0.0 && hi / lo > 20.0;
        let norm = |v: f64| -> f64 {
            if hi == lo {
                0.5
            } else if log {
                (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
            } else {
                (v - lo) / (hi - lo)
            }
        };
        let (nx, ny) = (self.x.len(), self.y.len());
        let xs = self.x.clone();
        let ys = self.y.clone();
        let fx = move |v: &f64| -> String {
            let i = v.round();
            if (v - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < xs.len() {
                format!("{:.3e}", xs[i as usize])
            } else {
                String::new()
            }
        };
        let fy = move |v: &f64| -> String {
            let i = v.round();
            if (v - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < ys.len() {
                format!("{:.3e}", ys[i as usize])
            } else {
                String::new()
            }
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, (FONT, style::TITLE_PX))
            .margin(style::MARGIN)
            .x_label_area_size(style::X_LABEL_AREA)
            .y_label_area_size(style::Y_LABEL_AREA)
            .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)
            .map_err(|x| e(&x))?;
        crate::styled_mesh!(chart)
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_labels(nx.min(10))
            .y_labels(ny.min(10))
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .draw()
            .map_err(|x| e(&x))?;
        let mut cells = Vec::new();
        for i in 0..nx {
            for j in 0..ny {
                let colour = match self.z[i][j] {
                    Some(v) => style::sequential(norm(v)),
                    None => style::NO_VALUE,
                };
                let (x, y) = (i as f64, j as f64);
                cells.push(Rectangle::new(
                    [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                    colour.filled(),
                ));
            }
        }
        chart.draw_series(cells).map_err(|x| e(&x))?;
        // contours at five levels of the colour scale (marching squares)
        let mut segs: Vec<[(f64, f64); 2]> = Vec::new();
        for l in 1..=5 {
            let lev = l as f64 / 6.0;
            for i in 0..nx.saturating_sub(1) {
                for j in 0..ny.saturating_sub(1) {
                    let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                    let v: Vec<Option<f64>> =
                        c.iter().map(|&(a, b)| self.z[a][b].map(norm)).collect();
                    if v.iter().any(|x| x.is_none()) {
                        continue;
                    }
                    let v: Vec<f64> = v.into_iter().flatten().collect();
                    let mut pts = Vec::new();
                    for k in 0..4 {
                        let (a, b) = (v[k], v[(k + 1) % 4]);
                        if (a < lev) != (b < lev) {
                            let t = (lev - a) / (b - a);
                            let (p, q) = (c[k], c[(k + 1) % 4]);
                            pts.push((
                                p.0 as f64 + t * (q.0 as f64 - p.0 as f64),
                                p.1 as f64 + t * (q.1 as f64 - p.1 as f64),
                            ));
                        }
                    }
                    if pts.len() >= 2 {
                        segs.push([pts[0], pts[1]]);
                    }
                    if pts.len() == 4 {
                        segs.push([pts[2], pts[3]]);
                    }
                }
            }
        }
        chart
            .draw_series(
                segs.into_iter().map(|s| {
                    PathElement::new(vec![s[0], s[1]], style::INK.stroke_width(style::THIN))
                }),
            )
            .map_err(|x| e(&x))?;
        root.draw(&Text::new(
            format!(
                "colour: {} {:.4e} .. {:.4e}; grey: infeasible or failed; contours at 1/6 .. 5/6",
                if log { "log" } else { "linear" },
                lo,
                hi
            ),
            (
                style::MARGIN as i32,
                style::SIZE.1 as i32 - style::MARGIN as i32,
            ),
            (FONT, style::LEGEND_PX),
        ))
        .map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
        Ok(())
    }
}

impl Figure for Grid2 {
    fn write_svg(&self, path: &Path) -> Result<()> {
        style::write_svg(path, style::SIZE, |root| self.draw(root))
    }

    fn write_png(&self, path: &Path) -> Result<()> {
        style::write_png(path, style::SIZE, |root| self.draw(root))
    }
}
