//! Cumulative RMS from the top down (thesis eq. 5.4) and spectra helpers.

use super::ControlError;
use super::TWO_PI;

/// Integral of `x(f)^2` over one interval, with `x` a power law between the
/// samples (exact for power-law spectra; trapezoid if a sample is zero).
fn segment_power(f0: f64, f1: f64, x0: f64, x1: f64) -> f64 {
    let (p0, p1) = (x0 * x0, x1 * x1);
    if p0 <= 0.0 || p1 <= 0.0 {
        return 0.5 * (p0 + p1) * (f1 - f0);
    }
    // p(f) = p0 (f/f0)^a
    let a = (p1 / p0).ln() / (f1 / f0).ln();
    if (a + 1.0).abs() < 1e-9 {
        p0 * f0 * (f1 / f0).ln()
    } else {
        p0 * f0 / (a + 1.0) * ((f1 / f0).powf(a + 1.0) - 1.0)
    }
}

/// Cumulative RMS from the top down, thesis eq. 5.4:
/// `x_rms(f) = sqrt( int_f^inf x~(v)^2 dv )`, with the integral truncated at
/// the highest frequency given. `asd` is an amplitude spectral density
/// (unit/sqrt(Hz)); the result has the unit.
pub fn cumulative_rms(freq_hz: &[f64], asd: &[f64]) -> Result<Vec<f64>, ControlError> {
    if freq_hz.len() != asd.len() {
        return Err(ControlError::GridMismatch {
            what: format!(
                "{} frequencies but {} spectrum values",
                freq_hz.len(),
                asd.len()
            ),
        });
    }
    if freq_hz.windows(2).any(|w| !(w[1] > w[0])) || freq_hz.first().is_some_and(|f| !(*f > 0.0)) {
        return Err(ControlError::Data {
            what: "cumulative RMS needs positive, increasing frequencies".into(),
        });
    }
    let n = freq_hz.len();
    let mut out = vec![0.0; n];
    let mut acc = 0.0;
    for k in (0..n.saturating_sub(1)).rev() {
        acc += segment_power(freq_hz[k], freq_hz[k + 1], asd[k].abs(), asd[k + 1].abs());
        out[k] = acc.sqrt();
    }
    Ok(out)
}

/// Velocity spectrum `2 pi f x~(f)` from a displacement spectrum.
pub fn velocity_asd(freq_hz: &[f64], asd: &[f64]) -> Vec<f64> {
    freq_hz
        .iter()
        .zip(asd)
        .map(|(f, x)| TWO_PI * f * x)
        .collect()
}

/// The worst-case (urban) seismic displacement spectrum of thesis sec. 5.2:
/// 1e-6 m/sqrt(Hz) at 1 Hz, falling 40 dB/decade above; taken flat at the
/// 1 Hz level below 1 Hz (the thesis gives no low-frequency shape; fig. 5.1
/// shows the microseismic region roughly flat at that level).
pub fn urban_seismic_asd(freq_hz: f64) -> f64 {
    if freq_hz <= 1.0 {
        1e-6
    } else {
        1e-6 / (freq_hz * freq_hz)
    }
}

/// Read a `freq_hz,asd` CSV and interpolate it (log-log) onto `freq_hz`;
/// outside the table the end values are held.
pub fn interpolate_asd_csv(text: &str, freq_hz: &[f64]) -> Result<Vec<f64>, ControlError> {
    let mut f = Vec::new();
    let mut a = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') || t.to_lowercase().starts_with("freq") {
            continue;
        }
        let cols: Vec<&str> = t.split(',').collect();
        let parse = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
        };
        match (
            cols.len(),
            cols.first().and_then(|s| parse(s)),
            cols.get(1).and_then(|s| parse(s)),
        ) {
            (2, Some(x), Some(y)) => {
                f.push(x);
                a.push(y);
            }
            _ => {
                return Err(ControlError::Data {
                    what: format!(
                        "line {}: {t:?} is not 'freq_hz,asd' with positive numbers",
                        ln + 1
                    ),
                })
            }
        }
    }
    if f.len() < 2 || f.windows(2).any(|w| !(w[1] > w[0])) {
        return Err(ControlError::Data {
            what: "an ASD table needs at least 2 rows with increasing frequency".into(),
        });
    }
    Ok(freq_hz
        .iter()
        .map(|&x| {
            if x <= f[0] {
                return a[0];
            }
            if x >= f[f.len() - 1] {
                return a[a.len() - 1];
            }
            let k = f.partition_point(|v| *v <= x) - 1;
            let t = (x / f[k]).ln() / (f[k + 1] / f[k]).ln();
            (a[k].ln() * (1.0 - t) + a[k + 1].ln() * t).exp()
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::filters::resonance;
    use crate::control::logspace_hz;

    #[test]
    fn power_law_closed_form() {
        // x = A f^-2 from f to F: int = A^2/3 (f^-3 - F^-3).
        let f = logspace_hz(0.1, 100.0, 50).unwrap();
        let x: Vec<f64> = f.iter().map(|v| 3.0 * v.powi(-2)).collect();
        let r = cumulative_rms(&f, &x).unwrap();
        for (k, fk) in f.iter().enumerate() {
            let top = *f.last().unwrap();
            let want = (9.0 / 3.0 * (fk.powi(-3) - top.powi(-3))).sqrt();
            assert!(
                (r[k] - want).abs() <= 1e-12 * want.max(1e-300),
                "{fk}: {} {want}",
                r[k]
            );
        }
    }

    #[test]
    fn single_resonance_total_power() {
        // H = w0^2/(s^2 + s w0/Q + w0^2): int_0^inf |H|^2 df = w0 Q / 4 / (2 pi)
        // ... in Hz: int |H(i 2 pi f)|^2 df = (1/2pi) * pi Q w0 / 2 = Q w0 / 4 / ... see below.
        // int_0^inf dw / ((w0^2 - w^2)^2 + w^2 w0^2/Q^2) = pi Q / (2 w0^3).
        let (f0, q) = (1.3, 30.0);
        let w0 = TWO_PI * f0;
        let h = resonance(f0, q).unwrap();
        let f = logspace_hz(1e-4, 1e4, 400_000).unwrap();
        let x: Vec<f64> = h.response_hz(&f).iter().map(|v| v.norm()).collect();
        let r = cumulative_rms(&f, &x).unwrap();
        let want = (w0.powi(4) * std::f64::consts::PI * q / (2.0 * w0.powi(3)) / TWO_PI).sqrt();
        assert!((r[0] - want).abs() < 1e-6 * want, "{} {want}", r[0]);
    }

    #[test]
    fn mismatched_lengths_are_errors() {
        assert!(cumulative_rms(&[1.0, 2.0], &[1.0]).is_err());
    }
}
