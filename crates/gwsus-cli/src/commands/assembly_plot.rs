//! Plots for the assembly commands, drawn through [`crate::plot`].

use crate::plot::LogLogPlot;
use gwsus::assembly::NoiseSpectrum;

/// Log-log plot of a thermal-noise spectrum: the total (drawn last and
/// thickest), the mechanisms and the motions.
pub fn noise_plot(title: &str, s: &NoiseSpectrum) -> LogLogPlot {
    let pts = |v: &[f64]| -> Vec<(f64, f64)> {
        s.frequency_hz
            .iter()
            .copied()
            .zip(v.iter().copied())
            .collect()
    };
    let mut p = LogLogPlot::new(
        format!("Suspension thermal noise at the readout: {title}"),
        "frequency (Hz)",
        "displacement (m/sqrt(Hz))",
    )
    .total("total", pts(&s.total));
    for t in s.by_mechanism.iter().chain(&s.by_motion) {
        if t.asd.iter().any(|v| *v > 0.0) {
            p = p.series(t.name.clone(), pts(&t.asd));
        }
    }
    p
}
