//! Sampled frequency responses: a plant measured or computed on a grid.
use super::zpk::Zpk;
use super::{ControlError, C64};

/// A frequency response sampled at increasing frequencies (Hz).
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// Frequencies in Hz, strictly increasing and positive.
    pub freq_hz: Vec<f64>,
    /// Complex response at each frequency.
    pub value: Vec<C64>,
}

impl Response {
    /// A response from frequencies and values; checks lengths, ordering and
    /// finiteness.
    pub fn new(freq_hz: Vec<f64>, value: Vec<C64>) -> Result<Self, ControlError> {
        if freq_hz.len() != value.len() {
            return Err(ControlError::Data {
                what: format!("{} frequencies but {} values", freq_hz.len(), value.len()),
            });
        }
        if freq_hz.len() < 2 {
            return Err(ControlError::Data {
                what: "a sampled response needs at least 2 frequencies".into(),
            });
        }
        for (i, w) in freq_hz.windows(2).enumerate() {
            if !(w[1] > w[0]) {
                return Err(ControlError::Data {
                    what: format!(
                        "frequencies must increase: row {} has {} Hz after {} Hz",
                        i + 2,
                        w[1],
                        w[0]
                    ),
                });
            }
        }
        if !(freq_hz[0] > 0.0) {
            return Err(ControlError::Data {
                what: format!("frequencies must be positive, found {} Hz", freq_hz[0]),
            });
        }
        if let Some(i) = value
            .iter()
            .position(|v| !(v.re.is_finite() && v.im.is_finite()))
        {
            return Err(ControlError::Data {
                what: format!("non-finite response at {} Hz", freq_hz[i]),
            });
        }
        Ok(Response { freq_hz, value })
    }

    /// The response of a [`Zpk`] on a grid in Hz.
    pub fn of_zpk(z: &Zpk, freq_hz: &[f64]) -> Self {
        Response {
            freq_hz: freq_hz.to_vec(),
            value: z.response_hz(freq_hz),
        }
    }

    /// Read a CSV with a header: either `freq_hz, re, im` or
    /// `freq_hz, mag, phase_deg`. Lines starting with `#` are comments.
    pub fn from_csv(text: &str) -> Result<Self, ControlError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| ControlError::Data {
            what: "empty CSV: expected a header freq_hz,re,im or freq_hz,mag,phase_deg".into(),
        })?;
        let cols: Vec<String> = header.split(',').map(|c| c.trim().to_lowercase()).collect();
        let polar = match cols
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>()
            .as_slice()
        {
            ["freq_hz" | "frequency_hz", "re", "im"] => false,
            ["freq_hz" | "frequency_hz", "mag", "phase_deg"] => true,
            _ => {
                return Err(ControlError::Data {
                    what: format!(
                        "CSV header {header:?}: expected frequency_hz,re,im or frequency_hz,mag,phase_deg (or freq_hz for frequency_hz)"
                    ),
                })
            }
        };
        let mut f = Vec::new();
        let mut v = Vec::new();
        for (ln, line) in lines {
            let nums: Result<Vec<f64>, _> =
                line.split(',').map(|x| x.trim().parse::<f64>()).collect();
            let nums = nums.map_err(|_| ControlError::Data {
                what: format!("CSV line {}: {:?} is not three numbers", ln + 1, line),
            })?;
            if nums.len() != 3 {
                return Err(ControlError::Data {
                    what: format!(
                        "CSV line {}: expected 3 columns, found {}",
                        ln + 1,
                        nums.len()
                    ),
                });
            }
            f.push(nums[0]);
            v.push(if polar {
                C64::from_polar(nums[1], nums[2].to_radians())
            } else {
                C64::new(nums[1], nums[2])
            });
        }
        Response::new(f, v)
    }

    /// Check that `other` is on the same grid (relative 1e-9).
    pub fn check_grid(&self, other: &Response) -> Result<(), ControlError> {
        if self.freq_hz.len() != other.freq_hz.len() {
            return Err(ControlError::GridMismatch {
                what: format!(
                    "{} points vs {} points",
                    self.freq_hz.len(),
                    other.freq_hz.len()
                ),
            });
        }
        for (a, b) in self.freq_hz.iter().zip(&other.freq_hz) {
            if (a - b).abs() > 1e-9 * a.abs() {
                return Err(ControlError::GridMismatch {
                    what: format!("{a} Hz vs {b} Hz"),
                });
            }
        }
        Ok(())
    }

    /// Product of two responses on the same grid.
    pub fn series(&self, other: &Response) -> Result<Response, ControlError> {
        self.check_grid(other)?;
        Ok(Response {
            freq_hz: self.freq_hz.clone(),
            value: self
                .value
                .iter()
                .zip(&other.value)
                .map(|(a, b)| a * b)
                .collect(),
        })
    }

    /// Multiply by a rational filter evaluated on this grid.
    pub fn times_zpk(&self, z: &Zpk) -> Response {
        Response {
            freq_hz: self.freq_hz.clone(),
            value: self
                .value
                .iter()
                .zip(z.response_hz(&self.freq_hz))
                .map(|(a, b)| a * b)
                .collect(),
        }
    }

    /// Apply `f` to each value.
    pub fn map(&self, f: impl Fn(C64) -> C64) -> Response {
        Response {
            freq_hz: self.freq_hz.clone(),
            value: self.value.iter().map(|&v| f(v)).collect(),
        }
    }

    /// Sensitivity `1 / (1 + L)` of an open-loop gain `L`.
    pub fn sensitivity(&self) -> Response {
        self.map(|l| 1.0 / (1.0 + l))
    }

    /// Closed loop (complementary sensitivity) `L / (1 + L)`.
    pub fn closed_loop(&self) -> Response {
        self.map(|l| l / (1.0 + l))
    }

    /// Magnitudes.
    pub fn magnitude(&self) -> Vec<f64> {
        self.value.iter().map(|v| v.norm()).collect()
    }

    /// The response at `f_hz` inside the sampled range, interpolated as
    /// the crossings of a sampled loop are (`control::margins`): between
    /// the neighbouring samples `a` (at `fa`) and `b` (at `fb`), `ln |v|`
    /// and the phase are linear in `ln f`, the phase going the short way
    /// from `arg a` by `arg(b / a)` (so the samples must be closer than
    /// 180 deg in phase). Exact at a sample and for any `A f^n e^(i c ln
    /// f)` between samples; where a neighbour is 0, `v` is linear in `ln
    /// f`. `None` outside `[freq_hz[0], freq_hz[last]]` (or for a
    /// non-finite `f_hz`): a table says nothing beyond its ends.
    pub fn interpolate(&self, f_hz: f64) -> Option<C64> {
        let (f, v) = (&self.freq_hz, &self.value);
        if !(f_hz >= f[0] && f_hz <= f[f.len() - 1]) {
            return None;
        }
        let k = f.partition_point(|&x| x < f_hz);
        if f[k] == f_hz {
            return Some(v[k]);
        }
        // f[k - 1] < f_hz < f[k], k >= 1
        let (fa, fb, a, b) = (f[k - 1], f[k], v[k - 1], v[k]);
        let t = (f_hz / fa).ln() / (fb / fa).ln();
        if a.norm() == 0.0 || b.norm() == 0.0 {
            return Some(a * (1.0 - t) + b * t);
        }
        let lm = a.norm().ln() * (1.0 - t) + b.norm().ln() * t;
        Some(C64::from_polar(lm.exp(), a.arg() + (b / a).arg() * t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `A f^n e^(i (c ln f + p))` has `ln |v|` and phase linear in `ln f`:
    /// the interpolation reproduces it between samples to rounding, gives
    /// the samples themselves, and nothing outside the table.
    #[test]
    fn interpolation_is_exact_for_power_laws_and_refuses_outside() {
        let law = |f: f64| C64::from_polar(3.0 * f.powi(-2), -0.4 * f.ln() + 0.3);
        let f = vec![1.0, 2.0, 4.0, 8.0];
        let r = Response::new(f.clone(), f.iter().map(|&x| law(x)).collect()).unwrap();
        for x in [1.0, 1.37, 2.0, 3.999, 5.5, 8.0] {
            let (got, want) = (r.interpolate(x).unwrap(), law(x));
            assert!(
                (got - want).norm() <= 1e-13 * want.norm(),
                "{x}: {got} vs {want}"
            );
        }
        assert_eq!(r.interpolate(4.0), Some(r.value[2]));
        for x in [0.999, 8.001, f64::NAN, f64::INFINITY] {
            assert_eq!(r.interpolate(x), None, "{x}");
        }
        // a zero neighbour: linear in ln f, halfway at the geometric mean
        let z =
            Response::new(vec![1.0, 4.0], vec![C64::new(0.0, 0.0), C64::new(2.0, 2.0)]).unwrap();
        assert!((z.interpolate(2.0).unwrap() - C64::new(1.0, 1.0)).norm() < 1e-15);
    }
}
