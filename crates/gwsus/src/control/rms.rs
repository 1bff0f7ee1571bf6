//! Cumulative RMS from the top down (thesis eq. 5.4) on a grid, for plots;
//! adaptive integration of power spectra to a stated tolerance, for RMS
//! values; and spectra helpers.

use super::ControlError;
use super::TWO_PI;

/// An integral (or an RMS) with an estimate of its integration error.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Estimate {
    /// The value.
    pub value: f64,
    /// Estimated bound on the integration error of `value` (same unit).
    pub error: f64,
}

impl Estimate {
    /// The RMS `sqrt(P)` of a power integral `P`, with the error propagated
    /// as the largest change of the square root over `[P - dP, P + dP]`.
    pub fn sqrt(self) -> Estimate {
        let p = self.value.max(0.0);
        let lo = (p - self.error).max(0.0).sqrt();
        Estimate {
            value: p.sqrt(),
            error: p.sqrt() - lo,
        }
    }
}

/// Relative tolerance of the power integrals behind loop RMS values: the
/// adaptive integration stops when the summed error estimate of every
/// component is below this fraction of its value (so the RMS is good to
/// about half of it).
pub const POWER_REL_TOL: f64 = 1e-9;

/// Most subintervals of one adaptive integral (each 15 evaluations).
const MAX_INTERVALS: usize = 40_000;

// Gauss-Kronrod 7-15 nodes and weights (QUADPACK qk15).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One Gauss-Kronrod 7-15 panel of `p(f)` on `[u0, u1]` (Hz): (Kronrod
/// value, |Kronrod - Gauss|) per component. The variable is `f` itself, not
/// `ln f`: a node `c + h x` is then placed to one ulp of `f`, the best
/// possible, where in `ln f` one ulp of `u` is `|u|` times coarser (at a
/// Q = 1e7 resonance near 600 Hz, 2e-8 of a half-width in `ln f` against
/// 4e-9 in `f`).
fn panel<const N: usize>(p: &dyn Fn(f64) -> [f64; N], u0: f64, u1: f64) -> ([f64; N], [f64; N]) {
    let c = 0.5 * (u0 + u1);
    let h = 0.5 * (u1 - u0);
    let g = |u: f64| p(u);
    let fc = g(c);
    let mut k = fc.map(|y| y * WGK[7]);
    let mut gs = fc.map(|y| y * WG[3]);
    for j in 0..7 {
        let d = h * XGK[j];
        let (a, b) = (g(c - d), g(c + d));
        for n in 0..N {
            let s = a[n] + b[n];
            k[n] += WGK[j] * s;
            if j % 2 == 1 {
                gs[n] += WG[j / 2] * s;
            }
        }
    }
    let mut err = [0.0; N];
    for n in 0..N {
        err[n] = ((k[n] - gs[n]) * h).abs();
        k[n] *= h;
    }
    (k, err)
}

/// Adaptive integral of a vector of power spectral densities,
/// `int_lo^hi p(f) df` per component, independent of any plotting grid.
///
/// Method: Gauss-Kronrod 7-15 panels in `f` (QUADPACK qk15; the
/// panel error is estimated by `|K15 - G7|`, which for smooth integrands
/// bounds the error of the Kronrod value by a wide margin), starting from
/// a partition with 4 panels per decade and the given `breaks_hz` (for
/// lightly damped resonances: the centre and several half-widths either
/// side, so that no peak hides inside a panel), then repeatedly halving
/// the panel with the largest error relative to its component's total
/// (at the geometric mean if its ends differ by more than 1.5, else at the
/// middle),
/// until every component's summed error is below `rel_tol` times its
/// value (or [`MAX_INTERVALS`] panels; the error returned is then larger
/// than asked, never hidden).
pub fn integrate_psd<const N: usize>(
    p: &dyn Fn(f64) -> [f64; N],
    lo_hz: f64,
    hi_hz: f64,
    breaks_hz: &[f64],
    rel_tol: f64,
) -> Result<[Estimate; N], ControlError> {
    if !(lo_hz > 0.0 && hi_hz > lo_hz && hi_hz.is_finite()) {
        return Err(ControlError::Data {
            what: format!(
                "integration band {lo_hz} Hz to {hi_hz} Hz: needs 0 < start < stop, finite"
            ),
        });
    }
    if !(rel_tol > 0.0) {
        return Err(ControlError::Parameter {
            name: "rel_tol".into(),
            value: rel_tol,
            expected: "a positive relative tolerance".into(),
        });
    }
    let (u_lo, u_hi) = (lo_hz.ln(), hi_hz.ln());
    let decades = (hi_hz / lo_hz).log10();
    let n0 = (4.0 * decades).ceil().max(1.0) as usize;
    let mut cuts: Vec<f64> = (0..=n0)
        .map(|i| (u_lo + (u_hi - u_lo) * i as f64 / n0 as f64).exp())
        .collect();
    cuts[0] = lo_hz;
    cuts[n0] = hi_hz;
    cuts.extend(breaks_hz.iter().filter(|f| **f > lo_hz && **f < hi_hz));
    cuts.sort_by(|a, b| a.total_cmp(b));
    cuts.dedup();
    let mut panels: Vec<(f64, f64, [f64; N], [f64; N])> = Vec::new();
    let mut total = [0.0; N];
    let mut error = [0.0; N];
    for w in cuts.windows(2) {
        let (v, e) = panel(p, w[0], w[1]);
        for n in 0..N {
            total[n] += v[n];
            error[n] += e[n];
        }
        panels.push((w[0], w[1], v, e));
    }
    let check = |t: &[f64; N]| {
        t.iter().all(|x| x.is_finite()).then_some(()).ok_or_else(|| ControlError::Data {
            what: format!(
                "the power spectrum is not finite somewhere in {lo_hz} Hz to {hi_hz} Hz (a pole on the axis, or an ASD that is not finite)"
            ),
        })
    };
    check(&total)?;
    // Priority: panel error relative to its component's initial total.
    let scale: [f64; N] = total.map(|t| t.abs().max(f64::MIN_POSITIVE));
    let key = |e: &[f64; N]| (0..N).map(|n| e[n] / scale[n]).fold(0.0, f64::max);
    let mut heap: std::collections::BinaryHeap<(Key, usize)> = panels
        .iter()
        .enumerate()
        .map(|(i, p)| (Key(key(&p.3)), i))
        .collect();
    let done = |t: &[f64; N], e: &[f64; N]| (0..N).all(|n| e[n] <= rel_tol * t[n].abs());
    while !done(&total, &error) && panels.len() < MAX_INTERVALS {
        let Some((_, i)) = heap.pop() else { break };
        let (u0, u1, v, e) = panels[i];
        let um = if u1 > 1.5 * u0 {
            (u0 * u1).sqrt()
        } else {
            0.5 * (u0 + u1)
        };
        if !(um > u0 && um < u1) {
            continue; // cannot split further
        }
        let (va, ea) = panel(p, u0, um);
        let (vb, eb) = panel(p, um, u1);
        for n in 0..N {
            total[n] += va[n] + vb[n] - v[n];
            error[n] += ea[n] + eb[n] - e[n];
        }
        check(&total)?;
        panels[i] = (u0, um, va, ea);
        heap.push((Key(key(&ea)), i));
        panels.push((um, u1, vb, eb));
        heap.push((Key(key(&eb)), panels.len() - 1));
    }
    // Exact sums (the running ones accumulate cancellation).
    let mut out = [Estimate {
        value: 0.0,
        error: 0.0,
    }; N];
    for (_, _, v, e) in &panels {
        for n in 0..N {
            out[n].value += v[n];
            out[n].error += e[n];
        }
    }
    Ok(out)
}

/// A total order on the panel heap's keys.
struct Key(f64);
impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        self.0.total_cmp(&other.0).is_eq()
    }
}
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Key {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Breakpoints (Hz) for [`integrate_psd`] from the roots (rad/s) of the
/// rational functions in an integrand: for a complex root `a + i b`, its
/// frequency `|b|/2 pi` and offsets of 1/2 to 128 half-widths `|a|/2 pi`
/// either side (a resonance of any Q is then spread over several panels
/// before any adaptivity); for a real root, its corner `|a|/2 pi`.
pub fn resonance_breaks_hz(roots: &[super::C64]) -> Vec<f64> {
    let mut out = Vec::new();
    for r in roots {
        if r.im != 0.0 {
            let (f0, hw) = (r.im.abs() / TWO_PI, r.re.abs() / TWO_PI);
            out.push(f0);
            let mut k = 0.5;
            while k <= 128.0 {
                out.push(f0 + k * hw);
                out.push(f0 - k * hw);
                k *= 2.0;
            }
        } else if r.re != 0.0 {
            out.push(r.re.abs() / TWO_PI);
        }
    }
    out.retain(|f| f.is_finite() && *f > 0.0);
    out
}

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
    let (f, a) = parse_asd_csv(text)?;
    Ok(freq_hz
        .iter()
        .map(|&x| loglog_interpolate(&f, &a, x))
        .collect())
}

/// Log-log interpolation of a positive table `a(f)` (`f` increasing, at
/// least 2 rows) at `x`; outside the table the end values are held.
pub fn loglog_interpolate(f: &[f64], a: &[f64], x: f64) -> f64 {
    if x <= f[0] {
        return a[0];
    }
    if x >= f[f.len() - 1] {
        return a[a.len() - 1];
    }
    let k = f.partition_point(|v| *v <= x) - 1;
    let t = (x / f[k]).ln() / (f[k + 1] / f[k]).ln();
    (a[k].ln() * (1.0 - t) + a[k + 1].ln() * t).exp()
}

/// The rows of a `freq_hz,asd` CSV: positive numbers, increasing
/// frequency, at least 2 rows; `#` comments and a `freq...` header skipped.
pub fn parse_asd_csv(text: &str) -> Result<(Vec<f64>, Vec<f64>), ControlError> {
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
    Ok((f, a))
}

#[cfg(test)]
pub(crate) mod tests {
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

    /// `int_{w1}^{w2} dw / (A B)` and `int (w^2 + kappa) / (A B) dw` for the
    /// resonance poles `-g +- i W` (`g = w0/2Q`, `W^2 = w0^2 - g^2`), with `A
    /// = g^2 + (w - W)^2`, `B = g^2 + (w + W)^2`, by partial fractions
    /// `(c1 w + c2)/A + (-c1 w + c2)/B` (the integrand is even in w):
    /// matching `(c1 w + c2) B + (-c1 w + c2) A = (4 W c1 + 2 c2) w^2 + 2 c2
    /// w0^2` to the numerator gives c1, c2; each part integrates to
    /// `+-(c1/2) ln(A or B) + ((c1 W + c2)/g) atan((w -+ W)/g)`.
    fn resonance_antiderivative(w0: f64, q: f64, kappa: Option<f64>, w: f64) -> f64 {
        let g = w0 / (2.0 * q);
        let big_w = (w0 * w0 - g * g).sqrt();
        let (c1, c2) = match kappa {
            // numerator 1: c2 = 1/(2 w0^2), c1 = -c2 / (2 W)
            None => (-1.0 / (4.0 * big_w * w0 * w0), 1.0 / (2.0 * w0 * w0)),
            // numerator w^2 + kappa: c2 = kappa/(2 w0^2), c1 = (1 - 2 c2)/(4 W)
            Some(k) => ((1.0 - k / (w0 * w0)) / (4.0 * big_w), k / (2.0 * w0 * w0)),
        };
        let a = g * g + (w - big_w) * (w - big_w);
        let b = g * g + (w + big_w) * (w + big_w);
        0.5 * c1 * (a / b).ln()
            + (c1 * big_w + c2) / g * (((w - big_w) / g).atan() + ((w + big_w) / g).atan())
    }

    /// Closed form of `int_f1^f2 |H(i 2 pi f)|^2 df` for the unit-DC-gain
    /// resonance `H = w0^2 / (s^2 + s w0/Q + w0^2)` driven by white noise of
    /// unit ASD: `(w0^4 / 2 pi) [F(w2) - F(w1)]`, F from
    /// [`resonance_antiderivative`] (over 0..inf it is `Q w0 / 4`, the
    /// classic `pi Q / (2 w0^3)` in w times `w0^4 / 2 pi`).
    pub(crate) fn white_closed_form(f0: f64, q: f64, f1: f64, f2: f64) -> f64 {
        let w0 = TWO_PI * f0;
        let fw = |f: f64| resonance_antiderivative(w0, q, None, TWO_PI * f);
        w0.powi(4) / TWO_PI * (fw(f2) - fw(f1))
    }

    /// Closed form of `int_f1^f2 |H|^2 (A0/f)^2 df` (noise with PSD
    /// `A0^2 / f^2`, i.e. ASD `A0 / f`): with `df/f^2 = 2 pi dw / w^2`, it
    /// is `2 pi A0^2 int w0^4 / (w^2 A B) dw`, and `1/(w^2 A B) =
    /// 1/(w0^4 w^2) - (w^2 + kappa)/(w0^4 A B)` with `kappa = 2 w0^2 - 4
    /// W^2` (from `A B = w^4 + (2 w0^2 - 4 W^2) w^2 + w0^4`); so the
    /// integral is `2 pi A0^2 [(1/w1 - 1/w2) - (G(w2) - G(w1))]`, G the
    /// antiderivative with numerator `w^2 + kappa`.
    pub(crate) fn red_closed_form(f0: f64, q: f64, a0: f64, f1: f64, f2: f64) -> f64 {
        let w0 = TWO_PI * f0;
        let g = w0 / (2.0 * q);
        let kappa = 2.0 * w0 * w0 - 4.0 * (w0 * w0 - g * g);
        let gw = |f: f64| resonance_antiderivative(w0, q, Some(kappa), TWO_PI * f);
        let (w1, w2) = (TWO_PI * f1, TWO_PI * f2);
        TWO_PI * a0 * a0 * ((1.0 / w1 - 1.0 / w2) - (gw(f2) - gw(f1)))
    }

    #[test]
    fn closed_forms_agree_with_the_infinite_band_limit() {
        // Guard on the closed forms themselves: over a very wide band the
        // white-noise one tends to Q w0 / 4 (tails ~ f1 + f0^4 / (3 f2^3)).
        let (f0, q) = (2.0f64, 50.0);
        let (f1, f2) = (1e-9f64, 1e6f64);
        let want = q * TWO_PI * f0 / 4.0 - f1 - f0.powi(4) / (3.0 * f2.powi(3));
        let got = white_closed_form(f0, q, f1, f2);
        assert!((got - want).abs() < 1e-9 * want, "{got} {want}");
    }

    /// The adaptive integral against the closed forms, for Q from 3 to 1e7
    /// and bands over and beside the resonance; tolerance: the stated
    /// relative tolerance [`POWER_REL_TOL`], and the error estimate must
    /// cover the true error (plus 1e-13 relative for the rounding of the
    /// closed forms).
    #[test]
    fn adaptive_integral_matches_closed_forms() {
        let a0 = 3e-7;
        for &(f0, q) in &[
            (0.9, 3.0),
            (1.3, 30.0),
            (20.0, 1e3),
            (211.25, 1e5),
            (623.5, 1e7),
        ] {
            let h = resonance(f0, q).unwrap();
            let breaks = resonance_breaks_hz(&h.poles);
            for &(f1, f2) in &[
                (f0 / 100.0, f0 * 100.0),
                (f0 / 7.0, f0 * 0.999),
                (f0 * 0.3, f0 * 1e4),
            ] {
                let p = |f: f64| {
                    let m = h.eval(crate::control::C64::new(0.0, TWO_PI * f)).norm_sqr();
                    [m, m * a0 * a0 / (f * f)]
                };
                let r = integrate_psd(&p, f1, f2, &breaks, POWER_REL_TOL).unwrap();
                for (est, want) in r.iter().zip([
                    white_closed_form(f0, q, f1, f2),
                    red_closed_form(f0, q, a0, f1, f2),
                ]) {
                    let err = (est.value - want).abs();
                    assert!(
                        err <= POWER_REL_TOL * want,
                        "f0 {f0} Q {q} band {f1}..{f2}: {} vs {want}",
                        est.value
                    );
                    assert!(
                        err <= est.error + 1e-13 * want,
                        "f0 {f0} Q {q}: error {err:e} above the estimate {:e}",
                        est.error
                    );
                    assert!(est.error <= POWER_REL_TOL * want * 1.0001);
                }
            }
        }
    }

    #[test]
    fn bad_bands_are_errors() {
        let p = |_: f64| [1.0];
        assert!(integrate_psd(&p, 0.0, 1.0, &[], 1e-9).is_err());
        assert!(integrate_psd(&p, 2.0, 1.0, &[], 1e-9).is_err());
        assert!(integrate_psd(&p, 1.0, 2.0, &[], 0.0).is_err());
        let nan = |f: f64| [if f > 1.5 { f64::NAN } else { 1.0 }];
        assert!(integrate_psd(&nan, 1.0, 2.0, &[], 1e-9).is_err());
        // A constant integrates exactly.
        let r = integrate_psd(&p, 1.0, 2.0, &[], 1e-9).unwrap();
        assert!((r[0].value - 1.0).abs() < 1e-14);
    }

    #[test]
    fn mismatched_lengths_are_errors() {
        assert!(cumulative_rms(&[1.0, 2.0], &[1.0]).is_err());
    }
}
