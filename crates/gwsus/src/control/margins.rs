//! Loop analysis: every unity-gain crossing with its phase margin, every
//! phase crossing with its gain margin (rational loops: certified, see
//! [`super::crossings`]), and stability by closed-loop poles
//! (rational loops) or the Nyquist criterion (sampled loops).
//!
//! Conventions: the open-loop gain `L` is in negative feedback; the phase
//! margin at a unity-gain frequency is `180 deg + arg L` wrapped to
//! [-180, 180); a phase crossing is where `L` crosses the negative real
//! axis (`Im L = 0`, `Re L < 0`), with gain margin `-20 log10 |L|` dB.

use super::crossings::{eval_axis, find_crossings, CrossingSearch};
use super::response::Response;
use super::zpk::Zpk;
use super::{ControlError, C64, TWO_PI};
use std::f64::consts::PI;

/// A unity-gain crossing of the open-loop gain.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PhaseCrossing {
    /// Unity-gain frequency, Hz.
    pub ugf_hz: f64,
    /// Phase margin, degrees, in [-180, 180).
    pub phase_margin_deg: f64,
}

/// A phase crossing (L on the negative real axis).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GainMargin {
    /// Frequency of the phase crossing, Hz (JSON `frequency_hz`).
    #[serde(rename = "frequency_hz")]
    pub freq_hz: f64,
    /// Gain margin `-20 log10 |L|`, dB (negative when |L| > 1 there).
    pub gain_margin_db: f64,
}

/// Stability verdict of the closed loop.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "verdict", rename_all = "snake_case")]
pub enum Stability {
    /// All closed-loop poles in the open left half-plane.
    Stable,
    /// Closed-loop poles in the right half-plane.
    Unstable {
        /// How many.
        closed_loop_rhp_poles: usize,
    },
    /// A closed-loop pole on the imaginary axis (within rounding).
    Marginal,
    /// Stability could not be judged; the reason says what is missing.
    Undetermined {
        /// Why.
        reason: String,
    },
}

impl Stability {
    /// `Some(true)` when stable, `Some(false)` when unstable or marginal,
    /// `None` when undetermined.
    pub fn is_stable(&self) -> Option<bool> {
        match self {
            Stability::Stable => Some(true),
            Stability::Unstable { .. } | Stability::Marginal => Some(false),
            Stability::Undetermined { .. } => None,
        }
    }
}

/// Result of the Nyquist criterion.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Nyquist {
    /// Counter-clockwise encirclements of -1 by L over the full contour.
    pub ccw_encirclements: i64,
    /// Declared open-loop right-half-plane poles.
    pub open_loop_rhp_poles: usize,
    /// Closed-loop right-half-plane poles, `P - ccw`.
    pub closed_loop_rhp_poles: i64,
    /// Smallest |1 + L| seen, a robustness measure (1 / peak sensitivity).
    pub min_return_difference: f64,
}

/// The result of analysing a loop.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LoopAnalysis {
    /// Every unity-gain crossing, in increasing frequency.
    pub crossings: Vec<PhaseCrossing>,
    /// Every phase crossing, in increasing frequency.
    pub gain_margins: Vec<GainMargin>,
    /// Stability verdict.
    pub stability: Stability,
    /// How stability was judged: "closed-loop poles" or "nyquist".
    pub method: String,
    /// True when every crossing is certified found (rational loops, see
    /// [`super::crossings`]); false for sampled loops (interpolated between
    /// samples) and for a rational loop with a tangency within rounding.
    pub crossings_certified: bool,
    /// Closed-loop poles (rational loops), rad/s.
    #[serde(skip)]
    pub closed_loop_poles: Vec<C64>,
    /// Nyquist details (sampled loops, and rational ones as a cross-check).
    pub nyquist: Option<Nyquist>,
}

impl LoopAnalysis {
    /// The smallest phase margin over all crossings.
    pub fn min_phase_margin_deg(&self) -> Option<f64> {
        self.crossings
            .iter()
            .map(|c| c.phase_margin_deg)
            .reduce(f64::min)
    }
    /// The smallest gain margin over all phase crossings.
    pub fn min_gain_margin_db(&self) -> Option<f64> {
        self.gain_margins
            .iter()
            .map(|c| c.gain_margin_db)
            .reduce(f64::min)
    }
}

/// Phase margin from the open-loop value at a unity-gain crossing.
pub fn phase_margin_deg(l: C64) -> f64 {
    // 180 + phase, wrapped to [-180, 180)
    l.arg().to_degrees().rem_euclid(360.0) - 180.0
}

/// An analysis grid (rad/s) for a rational loop: log-spaced at 60 points a
/// decade over the span of the roots (two decades beyond), plus points
/// spread over the half-power width of each lightly damped root, plus the
/// asymptotic unity-gain frequencies beyond the outermost roots.
pub fn rational_grid(l: &Zpk) -> Vec<f64> {
    let mags: Vec<f64> = l
        .zeros
        .iter()
        .chain(&l.poles)
        .map(|r| r.norm())
        .filter(|m| *m > 0.0)
        .collect();
    let (mut lo, mut hi) = if mags.is_empty() {
        (1e-3, 1e3)
    } else {
        let lo = mags.iter().copied().fold(f64::INFINITY, f64::min) / 100.0;
        let hi = mags.iter().copied().fold(0.0, f64::max) * 100.0;
        (lo, hi)
    };
    // Asymptotic slopes: |L| ~ c w^m at both ends.
    let n_origin_z = l.zeros.iter().filter(|z| z.norm() == 0.0).count() as i32;
    let n_origin_p = l.origin_pole_count() as i32;
    let m_low = (n_origin_z - n_origin_p) as f64;
    let m_high = l.zeros.len() as f64 - l.poles.len() as f64;
    let g_lo = l.eval(C64::new(0.0, lo)).norm();
    if m_low != 0.0 && g_lo > 0.0 && g_lo.is_finite() {
        let wc = lo * g_lo.powf(-1.0 / m_low);
        if wc < lo {
            lo = wc / 100.0;
        }
    }
    let g_hi = l.eval(C64::new(0.0, hi)).norm();
    if m_high != 0.0 && g_hi > 0.0 && g_hi.is_finite() {
        let wc = hi * g_hi.powf(-1.0 / m_high);
        if wc > hi {
            hi = wc * 100.0;
        }
    }
    let lo = lo.max(1e-300);
    let decades = (hi / lo).log10().max(1.0);
    let n = (60.0 * decades).ceil() as usize + 1;
    let mut w: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    for r in l.zeros.iter().chain(&l.poles) {
        let m = r.norm();
        if m == 0.0 {
            continue;
        }
        let width = r.re.abs().max(1e-9 * m);
        if width < 0.2 * m {
            for k in -12..=12 {
                let x = m + width * (k as f64) * 0.5;
                if x > 0.0 {
                    w.push(x);
                }
            }
        }
    }
    w.retain(|x| x.is_finite() && *x > 0.0);
    w.sort_by(|a, b| a.total_cmp(b));
    w.dedup_by(|a, b| (*a - *b).abs() <= 1e-14 * *b);
    w
}

/// Margins at the crossings found by the certified search.
fn margins_at(l: &Zpk, s: &CrossingSearch) -> (Vec<PhaseCrossing>, Vec<GainMargin>) {
    let crossings = s
        .unity_gain_omega
        .iter()
        .map(|&w| PhaseCrossing {
            ugf_hz: w / TWO_PI,
            phase_margin_deg: phase_margin_deg(eval_axis(l, w)),
        })
        .collect();
    let margins = s
        .phase_crossing_omega
        .iter()
        .map(|&w| GainMargin {
            freq_hz: w / TWO_PI,
            gain_margin_db: -20.0 * eval_axis(l, w).norm().log10(),
        })
        .collect();
    (crossings, margins)
}

/// Crossings of a sampled loop, refined by interpolation in `ln f` (the only
/// information there is): linear in `ln |L|` for unity gain, linear in
/// `Im L / |L|` for phase crossings.
fn crossings_by_interpolation(r: &Response) -> (Vec<PhaseCrossing>, Vec<GainMargin>) {
    let mut crossings = Vec::new();
    let mut margins = Vec::new();
    for k in 0..r.freq_hz.len() - 1 {
        let (fa, fb) = (r.freq_hz[k].ln(), r.freq_hz[k + 1].ln());
        let (a, b) = (r.value[k], r.value[k + 1]);
        let interp = |t: f64| {
            // log-magnitude and unwrapped phase interpolation
            let dphi = (b / a).arg();
            let lm = a.norm().ln() * (1.0 - t) + b.norm().ln() * t;
            C64::from_polar(lm.exp(), a.arg() + dphi * t)
        };
        let (ga, gb) = (a.norm().ln(), b.norm().ln());
        if ga.is_finite() && gb.is_finite() && (ga > 0.0) != (gb > 0.0) {
            let t = ga / (ga - gb);
            crossings.push(PhaseCrossing {
                ugf_hz: (fa + t * (fb - fa)).exp(),
                phase_margin_deg: phase_margin_deg(interp(t)),
            });
        }
        let (sa, sb) = (a.im / a.norm(), b.im / b.norm());
        if a.norm() > 0.0
            && b.norm() > 0.0
            && (sa > 0.0) != (sb > 0.0)
            && (a.re < 0.0 || b.re < 0.0)
        {
            // find t where the interpolated phase is +-pi
            let dphi = (b / a).arg();
            let pa = a.arg();
            let target = if pa > 0.0 { PI } else { -PI };
            let t = ((target - pa) / dphi).clamp(0.0, 1.0);
            let l = interp(t);
            if l.re < 0.0 {
                margins.push(GainMargin {
                    freq_hz: (fa + t * (fb - fa)).exp(),
                    gain_margin_db: -20.0 * l.norm().log10(),
                });
            }
        }
    }
    (crossings, margins)
}

/// Snap an angle to the nearest value `offset + k pi`.
fn snap(angle: f64, offset: f64) -> (f64, f64) {
    let k = ((angle - offset) / PI).round();
    let s = offset + k * PI;
    (s, (angle - s).abs())
}

/// The Nyquist criterion on samples of `L(i w)` at increasing `w > 0`.
///
/// With `n` poles at the origin (indented to the right), the full contour
/// gives a change of arg(1 + L) of `2 D - n pi`, where D is the change over
/// (0+, inf); the counter-clockwise encirclement count is that over 2 pi and
/// the closed loop has `P - ccw` right-half-plane poles. The ends are
/// snapped to their asymptotic directions (real at w = inf; real, or along
/// the integrator direction, at w = 0+); `refine`, when given, is used to
/// subdivide intervals where arg(1 + L) turns by more than pi/4.
pub fn nyquist(
    omega: &[f64],
    values: &[C64],
    open_loop_rhp_poles: usize,
    origin_poles: usize,
    refine: Option<&dyn Fn(f64) -> C64>,
) -> Result<Nyquist, ControlError> {
    if omega.len() != values.len() || omega.len() < 2 {
        return Err(ControlError::Data {
            what: "Nyquist needs at least two samples, one value per frequency".into(),
        });
    }
    let mut total = 0.0;
    let mut min_rd = f64::INFINITY;
    let mut budget = MAX_REFINEMENTS;
    for k in 0..omega.len() - 1 {
        let (a, b) = (1.0 + values[k], 1.0 + values[k + 1]);
        min_rd = min_rd.min(a.norm()).min(b.norm());
        total += arg_change(
            refine,
            omega[k],
            omega[k + 1],
            a,
            b,
            0,
            &mut min_rd,
            &mut budget,
        )?;
    }
    let mut first = 1.0 + values[0];
    let last = 1.0 + values[values.len() - 1];
    let start_offset = if origin_poles % 2 == 1 { PI / 2.0 } else { 0.0 };
    // A closed-loop pole far below the grid (L(0) close to -1) leaves 1 + L
    // still turning at the lowest sample. With an exact response at hand,
    // walk down a decade at a time until 1 + L settles on its w -> 0
    // direction, adding the turn on the way.
    if let Some(f) = refine {
        let mut w_low = omega[0];
        for _ in 0..60 {
            if snap(first.arg(), start_offset).1 <= PI / 8.0 || w_low < 1e-250 {
                break;
            }
            let w_next = w_low / 10.0;
            let v = 1.0 + f(w_next);
            min_rd = min_rd.min(v.norm());
            total += arg_change(refine, w_next, w_low, v, first, 0, &mut min_rd, &mut budget)?;
            first = v;
            w_low = w_next;
        }
    }
    let (s0, e0) = snap(first.arg(), start_offset);
    if e0 > PI / 4.0 {
        return Err(ControlError::NyquistInconclusive {
            reason: format!(
                "at the lowest frequency 1 + L = {first:.3e} is not near its w -> 0 direction: extend the grid to lower frequency (or declare poles at the origin)"
            ),
        });
    }
    if values[values.len() - 1].norm() >= 1.0 {
        return Err(ControlError::NyquistInconclusive {
            reason: format!(
                "|L| = {:.3e} >= 1 at the highest frequency: extend the grid until the loop gain has rolled off",
                values[values.len() - 1].norm()
            ),
        });
    }
    let (s1, _) = snap(last.arg(), 0.0);
    let half = total + (s1 - last.arg()) - (s0 - first.arg());
    let full = 2.0 * half - origin_poles as f64 * PI;
    let ccw_f = full / (2.0 * PI);
    let ccw = ccw_f.round();
    if (ccw_f - ccw).abs() > 0.05 {
        return Err(ControlError::NyquistInconclusive {
            reason: format!("winding number {ccw_f:.3} is not an integer: the samples do not resolve the response"),
        });
    }
    let ccw = ccw as i64;
    let z = open_loop_rhp_poles as i64 - ccw;
    if z < 0 {
        return Err(ControlError::NyquistInconclusive {
            reason: format!(
                "{ccw} counter-clockwise encirclements of -1 but only {open_loop_rhp_poles} open-loop unstable poles declared: the declared count is wrong"
            ),
        });
    }
    Ok(Nyquist {
        ccw_encirclements: ccw,
        open_loop_rhp_poles,
        closed_loop_rhp_poles: z,
        min_return_difference: min_rd,
    })
}

/// Most evaluations of L that one Nyquist count may add to its grid.
const MAX_REFINEMENTS: usize = 1_000_000;

#[allow(clippy::too_many_arguments)]
fn arg_change(
    refine: Option<&dyn Fn(f64) -> C64>,
    wa: f64,
    wb: f64,
    a: C64,
    b: C64,
    depth: usize,
    min_rd: &mut f64,
    budget: &mut usize,
) -> Result<f64, ControlError> {
    let finite = |z: C64| z.re.is_finite() && z.im.is_finite();
    if !(finite(a) && finite(b)) {
        return Err(ControlError::NyquistInconclusive {
            reason: format!(
                "1 + L is not finite between {:.6e} Hz and {:.6e} Hz (the loop gain overflows a double): check the plant's and the filters' gains",
                wa / TWO_PI,
                wb / TWO_PI
            ),
        });
    }
    let d = (b / a).arg();
    if d.abs() <= PI / 4.0 {
        return Ok(d);
    }
    match refine {
        Some(f) if depth < 40 => {
            // each refinement is one evaluation of L; a bound on their
            // number keeps a pathological loop from running for ever
            if *budget == 0 {
                return Err(ControlError::NyquistInconclusive {
                    reason: format!(
                        "arg(1 + L) still turns faster than pi/4 per step after {MAX_REFINEMENTS} refinements (near {:.6e} Hz)",
                        wa / TWO_PI
                    ),
                });
            }
            *budget -= 1;
            let wm = (wa * wb).sqrt();
            let m = 1.0 + f(wm);
            *min_rd = min_rd.min(m.norm());
            Ok(arg_change(refine, wa, wm, a, m, depth + 1, min_rd, budget)?
                + arg_change(refine, wm, wb, m, b, depth + 1, min_rd, budget)?)
        }
        Some(_) => Ok(d),
        None => {
            if d.abs() > 0.75 * PI {
                Err(ControlError::NyquistInconclusive {
                    reason: format!(
                        "arg(1 + L) turns by {:.0} deg between {:.6e} Hz and {:.6e} Hz: the grid is too coarse there",
                        d.to_degrees(),
                        wa / TWO_PI,
                        wb / TWO_PI
                    ),
                })
            } else {
                Ok(d)
            }
        }
    }
}

/// Every unity-gain crossing and phase crossing of a rational loop, found
/// by the certified search of [`super::crossings`] (no stability).
pub fn margins_rational(l: &Zpk) -> (Vec<PhaseCrossing>, Vec<GainMargin>) {
    let w = rational_grid(l);
    margins_at(l, &find_crossings(l, &w))
}

/// Analyse a rational loop: crossings refined on the factored response,
/// stability from the closed-loop poles, Nyquist as a cross-check.
pub fn analyse_rational(l: &Zpk) -> Result<LoopAnalysis, ControlError> {
    let w = rational_grid(l);
    let eval = |x: f64| l.eval(C64::new(0.0, x));
    let values = l.response_omega(&w);
    let search = find_crossings(l, &w);
    let (crossings, gain_margins) = margins_at(l, &search);
    let mut poles = l.closed_loop_poles()?;
    let scale = poles
        .iter()
        .map(|p| p.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    let tol = 1e-10 * scale;
    // An eigenvalue is accurate to about eps times the largest: a pole far
    // below the largest that looks marginal is polished on 1 + L = 0 in
    // the factored form (relative accuracy) and judged against its own
    // magnitude, so a stiff loop (poles 1e30 apart) is not called marginal.
    let mut polished = vec![false; poles.len()];
    for (p, done) in poles.iter_mut().zip(polished.iter_mut()) {
        if p.re.abs() <= tol && p.norm() < 1e-6 * scale {
            if let Some(q) = polish_closed_loop_pole(l, *p) {
                *p = q;
                *done = true;
            }
        }
    }
    let tols: Vec<f64> = poles
        .iter()
        .zip(&polished)
        .map(|(p, &done)| if done { 1e-10 * p.norm() } else { tol })
        .collect();
    let rhp = poles.iter().zip(&tols).filter(|(p, t)| p.re > **t).count();
    let marginal = poles.iter().zip(&tols).any(|(p, t)| p.re.abs() <= *t);
    let stability = if rhp > 0 {
        Stability::Unstable {
            closed_loop_rhp_poles: rhp,
        }
    } else if marginal {
        Stability::Marginal
    } else {
        Stability::Stable
    };
    // Nyquist on the same loop, when the open loop has no poles on the
    // imaginary axis other than at the origin.
    let axis_poles = l
        .poles
        .iter()
        .any(|p| p.norm() > 0.0 && p.re.abs() <= 1e-12 * p.norm());
    let nyq = if axis_poles {
        None
    } else {
        nyquist(
            &w,
            &values,
            l.unstable_pole_count(),
            l.origin_pole_count(),
            Some(&eval),
        )
        .ok()
    };
    Ok(LoopAnalysis {
        crossings,
        gain_margins,
        stability,
        method: "closed-loop poles".into(),
        crossings_certified: search.uncertified == 0,
        closed_loop_poles: poles,
        nyquist: nyq,
    })
}

/// `a / b` by Smith's algorithm: no overflow or underflow of |b|^2.
fn smith_div(a: C64, b: C64) -> C64 {
    if b.re.abs() >= b.im.abs() {
        let r = b.im / b.re;
        let d = b.re + b.im * r;
        C64::new((a.re + a.im * r) / d, (a.im - a.re * r) / d)
    } else {
        let r = b.re / b.im;
        let d = b.re * r + b.im;
        C64::new((a.re * r + a.im) / d, (a.im * r - a.re) / d)
    }
}

/// Newton on `1 + L(s) = 0` from `s`, with `L'/L = sum 1/(s - z) - sum
/// 1/(s - p)` of the factored loop; `None` unless it converges to 1e-13
/// relative within 60 steps (or lands on an open-loop zero, which a very
/// high gain makes the root to rounding).
fn polish_closed_loop_pole(l: &Zpk, mut s: C64) -> Option<C64> {
    for _ in 0..60 {
        let lv = l.eval(s);
        let mut dlog = C64::new(0.0, 0.0);
        for z in &l.zeros {
            dlog += 1.0 / (s - z);
        }
        for p in &l.poles {
            dlog -= 1.0 / (s - p);
        }
        // (1 + L) / (L L'/L) without forming |L|^2 (L reaches 1e300)
        let step = smith_div(smith_div(1.0 + lv, lv), dlog);
        if !(step.re.is_finite() && step.im.is_finite()) {
            // on an open-loop zero exactly: at a gain so high that the
            // closed-loop pole equals the zero to rounding
            return (lv == C64::new(0.0, 0.0)).then_some(s);
        }
        s -= step;
        if step.norm() <= 1e-13 * s.norm() {
            return Some(s);
        }
    }
    None
}

/// Analyse a sampled loop. Stability by the Nyquist criterion needs the
/// number of open-loop right-half-plane poles; without it the verdict is
/// [`Stability::Undetermined`].
pub fn analyse_sampled(
    r: &Response,
    open_loop_rhp_poles: Option<usize>,
    origin_poles: usize,
) -> Result<LoopAnalysis, ControlError> {
    let (crossings, gain_margins) = crossings_by_interpolation(r);
    let omega: Vec<f64> = r.freq_hz.iter().map(|f| TWO_PI * f).collect();
    let (stability, nyq) = match open_loop_rhp_poles {
        None => (
            Stability::Undetermined {
                reason: ControlError::UnstablePoleCountMissing.to_string(),
            },
            None,
        ),
        Some(p) => match nyquist(&omega, &r.value, p, origin_poles, None) {
            Ok(n) => (
                if n.closed_loop_rhp_poles == 0 {
                    if n.min_return_difference < 1e-9 {
                        Stability::Marginal
                    } else {
                        Stability::Stable
                    }
                } else {
                    Stability::Unstable {
                        closed_loop_rhp_poles: n.closed_loop_rhp_poles as usize,
                    }
                },
                Some(n),
            ),
            Err(e) => (
                Stability::Undetermined {
                    reason: e.to_string(),
                },
                None,
            ),
        },
    };
    Ok(LoopAnalysis {
        crossings,
        gain_margins,
        stability,
        method: "nyquist".into(),
        crossings_certified: false,
        closed_loop_poles: vec![],
        nyquist: nyq,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stiff loop: a PD controller of gain K from 1e10 to 1e300 on a
    /// pendulum, L = K (s + z) / (s^2 + s w0/Q + w0^2). The closed loop
    /// s^2 + (w0/Q + K) s + w0^2 + K z has one pole near -K and one at
    /// -(w0^2 + K z) / (its partner), within rounding of -z: the verdict
    /// is stable for every K (it was "marginal" from K ~ 1e30, the slow
    /// pole lost in the eigenvalue error of the fast one, and the Nyquist
    /// refinement ran for ever on the overflowing response beyond 1e200).
    #[test]
    fn a_stiff_high_gain_loop_is_stable_with_its_slow_pole_in_place() {
        let (w0, q, z): (f64, f64, f64) = (2.0 * PI * 0.9099, 100.0, 30.4309);
        let wd = w0 * (1.0 - 1.0 / (4.0 * q * q)).sqrt();
        for k in [1e10, 1e20, 1e30, 1e60, 1e100, 1e200, 1e300] {
            let l = Zpk::new(
                vec![C64::new(-z, 0.0)],
                vec![
                    C64::new(-w0 / (2.0 * q), wd),
                    C64::new(-w0 / (2.0 * q), -wd),
                ],
                k,
            )
            .unwrap();
            let a = analyse_rational(&l).unwrap();
            assert_eq!(a.stability, Stability::Stable, "K = {k:e}");
            // closed form: b = w0/Q + K, c = w0^2 + K z; fast root -(b +
            // sqrt(b^2 - 4c))/2 (no cancellation), slow = c / fast
            let (b, c) = (w0 / q + k, w0 * w0 + k * z);
            let fast = -(b + (b * b - 4.0 * c).sqrt()) / 2.0;
            let (fast, slow) = if (b * b).is_finite() {
                (fast, c / fast)
            } else {
                // b^2 overflows: fast = -b (1 - c/b^2 ...), slow = -c/b
                (-b, -c / b)
            };
            let mut p: Vec<f64> = a.closed_loop_poles.iter().map(|p| p.re).collect();
            p.sort_by(f64::total_cmp);
            assert!(
                (p[0] - fast).abs() <= 1e-9 * fast.abs(),
                "K = {k:e}: {p:?} vs {fast}"
            );
            assert!(
                (p[1] - slow).abs() <= 1e-9 * slow.abs(),
                "K = {k:e}: {p:?} vs {slow}"
            );
        }
    }

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    #[test]
    fn integrator_with_lag_closed_form() {
        // L = K / (s (1 + s/p)): |L| = 1 at w_c with w_c^2 (1 + w_c^2/p^2) = K^2,
        // PM = 90 - atan(w_c/p) deg; no phase crossing.
        let (k, p) = (10.0, 40.0);
        let l = Zpk::new(vec![], vec![c(0.0, 0.0), c(-p, 0.0)], k * p).unwrap();
        let a = analyse_rational(&l).unwrap();
        assert_eq!(a.crossings.len(), 1);
        let x2 = (-1.0 + (1.0 + 4.0 * k * k / (p * p)).sqrt()) / 2.0 * p * p;
        let wc = x2.sqrt();
        assert!((a.crossings[0].ugf_hz * TWO_PI - wc).abs() < 1e-12 * wc);
        let pm = 90.0 - (wc / p).atan().to_degrees();
        assert!((a.crossings[0].phase_margin_deg - pm).abs() < 1e-9);
        assert!(a.gain_margins.is_empty());
        assert_eq!(a.stability, Stability::Stable);
        assert_eq!(a.nyquist.as_ref().unwrap().closed_loop_rhp_poles, 0);
    }

    #[test]
    fn triple_pole_gain_margin_closed_form() {
        // L = K / (1 + s/a)^3: phase -180 at w = sqrt(3) a, |L| = K/8 there.
        for &k in &[2.0, 7.9, 8.1, 20.0] {
            let a = 5.0;
            let l = Zpk::new(vec![], vec![c(-a, 0.0); 3], k * a * a * a).unwrap();
            let an = analyse_rational(&l).unwrap();
            assert_eq!(an.gain_margins.len(), 1, "{k}");
            let gm = &an.gain_margins[0];
            assert!((gm.freq_hz * TWO_PI - 3f64.sqrt() * a).abs() < 1e-10);
            assert!((gm.gain_margin_db - 20.0 * (8.0 / k).log10()).abs() < 1e-10);
            let stable = k < 8.0;
            assert_eq!(an.stability.is_stable(), Some(stable), "{k}");
            let n = an.nyquist.unwrap();
            assert_eq!(n.closed_loop_rhp_poles == 0, stable);
        }
    }

    #[test]
    fn no_crossing_is_an_empty_list_not_a_panic() {
        let l = Zpk::new(vec![], vec![c(-1.0, 0.0)], 0.5).unwrap();
        let a = analyse_rational(&l).unwrap();
        assert!(a.crossings.is_empty() && a.gain_margins.is_empty());
        assert_eq!(a.stability, Stability::Stable);
        assert_eq!(a.min_phase_margin_deg(), None);
    }

    #[test]
    fn unstable_open_loop_stabilised_by_feedback() {
        // L = K/(s - a), K > a: stable closed loop despite P = 1.
        let (k, a) = (3.0, 1.0);
        let l = Zpk::new(vec![], vec![c(a, 0.0)], k).unwrap();
        let an = analyse_rational(&l).unwrap();
        assert_eq!(an.stability, Stability::Stable);
        let w: Vec<f64> = (0..2000)
            .map(|i| 1e-3 * 1e6f64.powf(i as f64 / 1999.0))
            .collect();
        let v: Vec<C64> = w.iter().map(|&x| l.eval(c(0.0, x))).collect();
        let n = nyquist(&w, &v, 1, 0, None).unwrap();
        assert_eq!(n.ccw_encirclements, 1);
        assert_eq!(n.closed_loop_rhp_poles, 0);
        let r = Response::new(w.iter().map(|x| x / TWO_PI).collect(), v).unwrap();
        let s = analyse_sampled(&r, None, 0).unwrap();
        assert!(matches!(s.stability, Stability::Undetermined { .. }));
        let s = analyse_sampled(&r, Some(1), 0).unwrap();
        assert_eq!(s.stability, Stability::Stable);
        // Declaring 0 unstable poles contradicts one ccw encirclement.
        let s = analyse_sampled(&r, Some(0), 0).unwrap();
        assert!(matches!(s.stability, Stability::Undetermined { .. }));
    }

    #[test]
    fn sampled_margins_close_to_rational() {
        let a = 5.0;
        let l = Zpk::new(
            vec![c(-1.0, 0.0)],
            vec![c(0.0, 0.0), c(-a, 0.0), c(-a, 0.0), c(-30.0, 0.0)],
            300.0,
        )
        .unwrap();
        let exact = analyse_rational(&l).unwrap();
        let f = super::super::logspace_hz(1e-3, 1e3, 4000).unwrap();
        let r = Response::of_zpk(&l, &f);
        let s = analyse_sampled(&r, Some(0), 1).unwrap();
        assert_eq!(exact.crossings.len(), s.crossings.len());
        for (x, y) in exact.crossings.iter().zip(&s.crossings) {
            assert!((x.ugf_hz - y.ugf_hz).abs() < 1e-4 * x.ugf_hz);
            assert!((x.phase_margin_deg - y.phase_margin_deg).abs() < 0.01);
        }
        assert_eq!(s.stability.is_stable(), exact.stability.is_stable());
    }

    #[test]
    fn coarse_or_short_grids_are_inconclusive() {
        let l = Zpk::new(vec![], vec![c(-1.0, 0.0); 3], 4.0).unwrap();
        // Stops before the gain has rolled off.
        let f = super::super::logspace_hz(1e-3, 0.05, 100).unwrap();
        let r = Response::of_zpk(&l, &f);
        let s = analyse_sampled(&r, Some(0), 0).unwrap();
        assert!(
            matches!(s.stability, Stability::Undetermined { .. }),
            "{:?}",
            s.stability
        );
    }
}
