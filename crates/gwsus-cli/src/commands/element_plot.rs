//! Plots for the element commands (`modes --out`, `violin-noise --out`),
//! drawn through [`crate::plot`].

use crate::plot::{LogLogPlot, Scale};

/// One curve: label and (x, y) points.
pub struct Curve {
    /// legend label
    pub label: String,
    /// points
    pub points: Vec<(f64, f64)>,
}

/// Mode shapes: displacement (x axis) against height (y axis).
pub fn shapes_plot(title: &str, curves: Vec<Curve>) -> LogLogPlot {
    let mut p = LogLogPlot::new(
        title,
        "mass-normalised displacement (1/sqrt(kg))",
        "height above the bottom end (m)",
    )
    .x_scale(Scale::Linear)
    .y_scale(Scale::Linear);
    for c in curves {
        p = p.series(c.label, c.points);
    }
    p
}

/// A log-log spectrum plot against frequency.
pub fn spectrum_plot(title: &str, y_desc: &str, curves: Vec<Curve>) -> LogLogPlot {
    let mut p = LogLogPlot::new(title, "frequency (Hz)", y_desc);
    for c in curves {
        p = p.series(c.label, c.points);
    }
    p
}
