//! Plots of the `field` and `esd` commands, drawn through [`crate::plot`]:
//! line plots of the studies and the colour map of the potential with its
//! colour bar and the outlines of the electrodes, substrate and test mass.

use crate::plot::map::{FieldMap, Outline};
use crate::plot::{LogLogPlot, Scale};
use anyhow::Result;
use gwsus::electrostatic::fem::FieldSolution;
use gwsus::electrostatic::geometry::ElectrodeProblem;

/// Linear line plot of named series, each point marked.
pub fn line_plot(
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: Vec<(String, Vec<(f64, f64)>)>,
) -> LogLogPlot {
    let mut p = LogLogPlot::new(title, xlabel, ylabel)
        .x_scale(Scale::Linear)
        .y_scale(Scale::Linear)
        .with_points();
    for (name, pts) in series {
        p = p.series(name, pts);
    }
    p
}

/// Colour map of the potential near the electrodes: lateral coordinate
/// across, gap direction x up, in mm; the colour bar in volts from -V/2 to
/// +V/2; the electrodes, the substrate and the test mass outlined.
pub fn potential_map(sol: &FieldSolution, p: &ElectrodeProblem) -> Result<FieldMap> {
    let w = p.actuator_width();
    let (ya, yb) = (sol.domain.y0, sol.domain.y0 + 0.75 * w);
    let (xa, xb) = (-0.3 * w, 0.3 * w);
    let vmax = 0.5 * p.voltage.si.abs();
    let (gw, gh) = (140usize, 84usize);
    let values: Vec<Vec<f64>> = (0..gw)
        .map(|a| {
            (0..gh)
                .map(|b| {
                    let y = ya + (a as f64 + 0.5) / gw as f64 * (yb - ya);
                    let x = xa + (b as f64 + 0.5) / gh as f64 * (xb - xa);
                    // the P2 field itself (outside the box: no value)
                    sol.field.at(y, x).unwrap_or(f64::NAN)
                })
                .collect()
        })
        .collect();
    let layout = p.layout()?;
    let mm = |r: &gwsus::electrostatic::fem::Rect| (r.y0 * 1e3, r.y1 * 1e3, r.x0 * 1e3, r.x1 * 1e3);
    let outlines = layout
        .conductors
        .iter()
        .map(|c| (c.name.clone(), &c.region))
        .chain(
            layout
                .dielectrics
                .iter()
                .map(|d| (d.name.replace('_', " "), &d.region)),
        )
        .map(|(label, r)| Outline { label, rect: mm(r) })
        .collect();
    let mut bodies: Vec<&str> = Vec::new();
    for (present, name) in [
        (!layout.conductors.is_empty(), "electrodes"),
        (p.substrate.is_some(), "substrate"),
        (p.test_mass.is_some(), "test mass"),
    ] {
        if present {
            bodies.push(name);
        }
    }
    Ok(FieldMap {
        title: format!(
            "Potential, half cross-section (outlined: {})",
            bodies.join(", ")
        ),
        x_label: "y or r (mm)".into(),
        y_label: "x (mm)".into(),
        x: (ya * 1e3, yb * 1e3),
        y: (xa * 1e3, xb * 1e3),
        values,
        range: (-vmax, vmax),
        bar_label: "potential (V)".into(),
        outlines,
    })
}
