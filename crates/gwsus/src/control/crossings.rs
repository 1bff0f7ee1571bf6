//! Certified search for every crossing of a rational loop: every
//! unity-gain crossing (`|L(i w)| = 1`) and every phase crossing (`arg L(i w)`
//! an odd multiple of pi, that is `L` on the negative real axis), on the
//! whole axis `0 < w < inf`, independent of any sampling grid.
//!
//! # Method and proof
//!
//! In factored form `L(s) = k s^m prod_r (s - r)^{e_r}` (`e_r = +1` for a
//! zero, `-1` for a pole, roots `r = a + i b` off the origin, the `m` roots
//! at the origin combined), the phase and log-magnitude on the axis are
//! sums of one-root terms:
//!
//! - `phi(w) = arg k + m pi/2 + sum_r e_r theta_r(w)`,
//!   `theta_r(w) = atan2(w - b, -a)`;
//! - `g(w) = ln|k| + m ln w + sum_r e_r lambda_r(w)`,
//!   `lambda_r(w) = ln hypot(a, w - b)`.
//!
//! `phi` so defined is continuous in `w` (it is the unwrapped phase) except
//! at a root on the axis (`a = 0`, `b > 0`), where the domain is split.
//! Two facts about the single terms give certificates on any interval
//! `[lo, hi]`:
//!
//! 1. **Enclosure.** `theta_r` is monotone in `w` (its derivative
//!    `-a / (a^2 + (w - b)^2)` has the fixed sign of `-a`), so its range on
//!    `[lo, hi]` is exactly the segment between its end values;
//!    `lambda_r` is monotone on each side of `w = b`, so its range is
//!    between `ln|a|` (if `b` is inside) and the larger end value. Summing
//!    the ranges (with the signs `e_r`) encloses `phi` and `g` on the
//!    interval. If the enclosure of `phi` contains no odd multiple of pi
//!    (of `g`: no zero), the interval holds no crossing.
//! 2. **Monotonicity.** Each term of `phi'` is `c / (a^2 + d^2)` with `c =
//!    -e_r a` and `d = w - b`, whose range on the interval follows from the
//!    range of `|d|`; each term of `g'` is `e_r d / (a^2 + d^2)`, whose
//!    extremes on a `d`-interval are at its ends or at `d = +-|a|`. If the
//!    summed range excludes 0, the function is strictly monotone on the
//!    interval, and its crossings there are exactly the targets between its
//!    end values, each found by bisection on the monotone function (to
//!    relative 1e-15 in frequency).
//!
//! An interval that passes neither test is halved (geometrically while
//! `hi / lo > 2`, else arithmetically). Both tests become exact as the
//! interval shrinks (the enclosure width tends to `|phi'| (hi - lo)`, the
//! derivative range to a point), so every interval is resolved, except
//! one where the function is stationary within rounding exactly at a
//! target (a tangency); intervals narrower than 1e-13 relative are then
//! resolved by their end values and counted in
//! [`CrossingSearch::uncertified`]. The two half-lines are certified the same
//! way: `[0, w_lo]` (phase; the log-magnitude uses the sign of `m ln w`) and
//! `[w_hi, inf)`, where the phase's monotonicity uses `w^2 phi'(w) = sum c
//! h_r(w)`, `h_r = w^2 / (a^2 + (w - b)^2)`, whose range on `[w_hi, inf)`
//! is between `h_r(w_hi)`, 1 and, if `w* = |r|^2 / b > w_hi`, `h_r(w*)`
//! (`h_r` rises up to `w*` and falls after). A half-line that cannot be
//! certified is shortened a decade at a time (up to 40 decades; a loop with
//! `|L(0)| = 1` or `|L(inf)| = 1` within rounding has no crossing reported
//! at the end point itself).

use super::zpk::Zpk;
use super::C64;
use std::f64::consts::PI;

/// One root off the origin: `r = a + i b`, `e` = +1 (zero) or -1 (pole).
#[derive(Clone, Copy, Debug)]
struct Term {
    a: f64,
    b: f64,
    e: f64,
}

/// Which function is searched.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// `phi(w)` against odd multiples of pi.
    Phase,
    /// `ln|L(i w)|` against 0.
    LogMag,
}

/// The crossings of a rational loop found by the certified search.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CrossingSearch {
    /// Unity-gain crossings, rad/s, increasing.
    pub unity_gain_omega: Vec<f64>,
    /// Phase crossings (L on the negative real axis), rad/s, increasing.
    pub phase_crossing_omega: Vec<f64>,
    /// Intervals that could not be certified (tangencies within rounding);
    /// resolved from their end values. 0 for a generic loop.
    pub uncertified: usize,
}

/// The factored loop on the imaginary axis.
struct Axis {
    ln_k: f64,
    arg_k: f64,
    m: f64,
    terms: Vec<Term>,
}

const HALF_PI: f64 = PI / 2.0;
const TWO_PI_: f64 = 2.0 * PI;
/// Rounding allowance on enclosures (rad, or nepers): far above the
/// accumulated rounding of a sum of ~100 atan2/ln terms (~1e-13).
const SLACK: f64 = 1e-11;
/// Below this distance (rad, nepers) from a target at both ends of a
/// monotone interval, the function equals the target within rounding there
/// (|L| = 1 to 1e-12): no crossing is reported.
const NOISE: f64 = 1e-12;

impl Axis {
    fn new(l: &Zpk) -> Axis {
        let mut m = 0.0;
        let mut terms = Vec::new();
        // A zero identical to a pole cancels exactly (L is the same off
        // that point); dropping both keeps the enclosures tight there.
        let mut poles: Vec<C64> = l.poles.clone();
        let mut zeros: Vec<C64> = Vec::with_capacity(l.zeros.len());
        for z in &l.zeros {
            match poles.iter().position(|p| p == z) {
                Some(i) => {
                    poles.swap_remove(i);
                }
                None => zeros.push(*z),
            }
        }
        for (roots, e) in [(&zeros, 1.0), (&poles, -1.0)] {
            for r in roots.iter() {
                if r.re == 0.0 && r.im == 0.0 {
                    m += e;
                } else {
                    terms.push(Term {
                        a: r.re,
                        b: r.im,
                        e,
                    });
                }
            }
        }
        Axis {
            ln_k: l.gain.abs().ln(),
            arg_k: if l.gain < 0.0 { PI } else { 0.0 },
            m,
            terms,
        }
    }

    fn value(&self, kind: Kind, w: f64) -> f64 {
        match kind {
            Kind::Phase => {
                // The end values are exact multiples of pi/2 (of pi at 0,
                // where L is real), formed as `PI * n` like the targets so
                // that a limit equal to a target compares equal: at w = 0
                // the conjugate pairs cancel and a real root contributes 0
                // (left half-plane) or pi; at infinity every root pi/2.
                if w.is_infinite() {
                    let n = self.arg_k / PI
                        + 0.5 * (self.m + self.terms.iter().map(|t| t.e).sum::<f64>());
                    return PI * n;
                }
                if w == 0.0 {
                    let n = self.arg_k / PI
                        + 0.5 * self.m
                        + self
                            .terms
                            .iter()
                            .filter(|t| t.b == 0.0 && t.a > 0.0)
                            .map(|t| t.e)
                            .sum::<f64>();
                    return PI * n;
                }
                self.arg_k
                    + self.m * HALF_PI
                    + self
                        .terms
                        .iter()
                        .map(|t| t.e * (w - t.b).atan2(-t.a))
                        .sum::<f64>()
            }
            Kind::LogMag => {
                self.ln_k
                    + if self.m != 0.0 { self.m * w.ln() } else { 0.0 }
                    + self
                        .terms
                        .iter()
                        .map(|t| t.e * t.a.hypot(w - t.b).ln())
                        .sum::<f64>()
            }
        }
    }

    /// Enclosure of the function on `[lo, hi]` (`hi` may be infinite for
    /// the phase; `lo` may be 0 for the phase).
    fn enclosure(&self, kind: Kind, lo: f64, hi: f64) -> (f64, f64) {
        let (mut min, mut max) = (0.0, 0.0);
        match kind {
            Kind::Phase => {
                min += self.arg_k + self.m * HALF_PI;
                max += self.arg_k + self.m * HALF_PI;
                for t in &self.terms {
                    let x = (lo - t.b).atan2(-t.a);
                    let y = if hi.is_infinite() {
                        HALF_PI
                    } else {
                        (hi - t.b).atan2(-t.a)
                    };
                    let (p, q) = (t.e * x, t.e * y);
                    min += p.min(q);
                    max += p.max(q);
                }
            }
            Kind::LogMag => {
                min += self.ln_k;
                max += self.ln_k;
                if self.m != 0.0 {
                    let (p, q) = (
                        if lo > 0.0 {
                            self.m * lo.ln()
                        } else {
                            -self.m * f64::INFINITY
                        },
                        self.m * hi.ln(),
                    );
                    min += p.min(q);
                    max += p.max(q);
                }
                for t in &self.terms {
                    let (x1, x2) = (lo - t.b, hi - t.b);
                    let far = t.a.hypot(x1.abs().max(x2.abs())).ln();
                    let near = if x1 <= 0.0 && x2 >= 0.0 {
                        t.a.abs().ln()
                    } else {
                        t.a.hypot(x1.abs().min(x2.abs())).ln()
                    };
                    let (p, q) = (t.e * near, t.e * far);
                    min += p.min(q);
                    max += p.max(q);
                }
            }
        }
        (min - SLACK, max + SLACK)
    }

    /// Range of the derivative (phase: of `w^2 phi'` on a half-line to
    /// infinity) on `[lo, hi]`.
    fn derivative(&self, kind: Kind, lo: f64, hi: f64) -> (f64, f64) {
        let (mut min, mut max) = (0.0, 0.0);
        let mut add = |p: f64, q: f64| {
            min += p.min(q);
            max += p.max(q);
        };
        match kind {
            Kind::Phase if hi.is_infinite() => {
                for t in &self.terms {
                    let c = -t.e * t.a;
                    let h = |w: f64| w * w / (t.a * t.a + (w - t.b) * (w - t.b));
                    let hw = h(lo);
                    let (mut hmin, mut hmax) = (hw.min(1.0), hw.max(1.0));
                    if t.b > 0.0 {
                        let ws = (t.a * t.a + t.b * t.b) / t.b;
                        if ws > lo {
                            let hs = h(ws);
                            hmin = hmin.min(hs);
                            hmax = hmax.max(hs);
                        }
                    }
                    add(c * hmin, c * hmax);
                }
            }
            Kind::Phase => {
                for t in &self.terms {
                    let c = -t.e * t.a;
                    let (x1, x2) = (lo - t.b, hi - t.b);
                    let dmax = x1.abs().max(x2.abs());
                    let dmin = if x1 <= 0.0 && x2 >= 0.0 {
                        0.0
                    } else {
                        x1.abs().min(x2.abs())
                    };
                    let a2 = t.a * t.a;
                    add(c / (a2 + dmin * dmin), c / (a2 + dmax * dmax));
                }
            }
            Kind::LogMag => {
                if self.m != 0.0 {
                    add(self.m / lo, self.m / hi);
                }
                for t in &self.terms {
                    let (x1, x2) = (lo - t.b, hi - t.b);
                    let a = t.a.abs();
                    let q = |x: f64| x / (a * a + x * x);
                    let (mut qmin, mut qmax) = (q(x1).min(q(x2)), q(x1).max(q(x2)));
                    for s in [-a, a] {
                        if s > x1 && s < x2 {
                            qmin = qmin.min(q(s));
                            qmax = qmax.max(q(s));
                        }
                    }
                    add(t.e * qmin, t.e * qmax);
                }
            }
        }
        (min, max)
    }
}

/// Targets (odd multiples of pi, or 0) in the closed range `[lo, hi]`.
fn targets_in(kind: Kind, lo: f64, hi: f64) -> Vec<f64> {
    match kind {
        Kind::LogMag => {
            if lo <= 0.0 && hi >= 0.0 {
                vec![0.0]
            } else {
                vec![]
            }
        }
        Kind::Phase => {
            let j0 = ((lo - PI) / TWO_PI_).ceil();
            let j1 = ((hi - PI) / TWO_PI_).floor();
            let mut v = Vec::new();
            let mut j = j0 - 1.0;
            while j <= j1 + 1.0 && v.len() < 100_000 {
                let t = PI * (2.0 * j + 1.0);
                if t >= lo && t <= hi {
                    v.push(t);
                }
                j += 1.0;
            }
            v
        }
    }
}

/// Targets crossed between end values `va` (at lo) and `vb` (at hi),
/// half-open on the `lo` side (a crossing exactly at `lo` belongs to the
/// interval before) and, when `open_hi`, open on the `hi` side too.
fn crossed(kind: Kind, va: f64, vb: f64, open_hi: bool) -> Vec<f64> {
    let (lo, hi) = (va.min(vb), va.max(vb));
    targets_in(kind, lo, hi)
        .into_iter()
        .filter(|&t| t != va && !(open_hi && t == vb))
        .collect()
}

/// Bisection for `f(w) = t` on `[lo, hi]` with `f(lo) - t` and `f(hi) - t`
/// of opposite signs (or zero at `hi`).
fn bisect(ax: &Axis, kind: Kind, t: f64, mut lo: f64, mut hi: f64) -> f64 {
    let s_lo = ax.value(kind, lo) - t;
    if (ax.value(kind, hi) - t) == 0.0 {
        return hi;
    }
    for _ in 0..300 {
        let mid = if lo > 0.0 && hi > 2.0 * lo {
            (lo * hi).sqrt()
        } else {
            0.5 * (lo + hi)
        };
        if !(mid > lo && mid < hi) || hi - lo <= 1e-15 * hi {
            break;
        }
        let fm = ax.value(kind, mid) - t;
        if fm == 0.0 {
            return mid;
        }
        if (fm > 0.0) == (s_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Resolve the finite interval `[lo, hi]` into crossings (appended to
/// `out`); returns the number of uncertified leaves.
fn resolve(ax: &Axis, kind: Kind, lo: f64, hi: f64, count_flat: bool, out: &mut Vec<f64>) -> usize {
    let mut uncertified = 0;
    let mut stack = vec![(lo, hi, ax.value(kind, lo), ax.value(kind, hi))];
    while let Some((lo, hi, va, vb)) = stack.pop() {
        let (emin, emax) = ax.enclosure(kind, lo, hi);
        if targets_in(kind, emin, emax).is_empty() {
            continue;
        }
        let (dmin, dmax) = ax.derivative(kind, lo, hi);
        let monotone = dmin > 0.0 || dmax < 0.0;
        // Leaves. Flat: the function varies by less than the rounding
        // allowance over the interval while a target is inside its
        // enclosure (it equals the target within rounding there, e.g. |L|
        // = 1 on the plateau below the lowest root when L(0) = 1): no
        // crossing is meaningful, none is reported (end values would only
        // report rounding noise). Tiny: the interval is at the resolution
        // of the frequency (a tangency): the end values decide.
        let flat = emax - emin <= 4.0 * SLACK;
        let tiny = hi - lo <= 1e-13 * hi;
        if flat {
            if count_flat {
                uncertified += 1;
            }
            continue;
        }
        if monotone || tiny {
            if !monotone {
                uncertified += 1;
            }
            for t in crossed(kind, va, vb, false) {
                // Monotone with both ends within the rounding allowance
                // of the target: the function equals it within rounding
                // over the whole interval (a flat stretch whose per-term
                // enclosure is wide because the terms cancel); the sign
                // of the computed difference is noise. Not a crossing.
                if (va - t).abs() <= NOISE && (vb - t).abs() <= NOISE {
                    if count_flat {
                        uncertified += 1;
                    }
                    continue;
                }
                out.push(bisect(ax, kind, t, lo, hi));
            }
            continue;
        }
        let mid = if lo > 0.0 && hi > 2.0 * lo {
            (lo * hi).sqrt()
        } else {
            0.5 * (lo + hi)
        };
        let vm = ax.value(kind, mid);
        stack.push((mid, hi, vm, vb));
        stack.push((lo, mid, va, vm));
    }
    uncertified
}

/// Every crossing of `kind` for `w` in the domain pieces, with `grid` the
/// initial partition (increasing, positive).
fn search(ax: &Axis, kind: Kind, grid: &[f64], gaps: &[(f64, f64)]) -> (Vec<f64>, usize) {
    let mut out = Vec::new();
    let mut unc = 0;
    let in_gap = |x: f64| gaps.iter().any(|&(g0, g1)| x > g0 && x < g1);
    for w in grid.windows(2) {
        if !in_gap(0.5 * (w[0] + w[1])) {
            unc += resolve(ax, kind, w[0], w[1], true, &mut out);
        }
    }
    // Low half-line (0, w_lo].
    let mut wl = grid[0];
    for _ in 0..40 {
        let done = match kind {
            Kind::Phase => {
                let (emin, emax) = ax.enclosure(kind, 0.0, wl);
                let (dmin, dmax) = ax.derivative(kind, 0.0, wl);
                targets_in(kind, emin, emax).is_empty()
                    || ((dmin > 0.0 || dmax < 0.0)
                        && crossed(kind, ax.value(kind, 0.0), ax.value(kind, wl), false).is_empty())
            }
            Kind::LogMag => {
                let (emin, emax) = ax.enclosure(kind, 0.0, wl);
                targets_in(kind, emin, emax).is_empty()
            }
        };
        if done {
            break;
        }
        let w0 = wl / 10.0;
        unc += resolve(ax, kind, w0, wl, false, &mut out);
        wl = w0;
    }
    // High half-line [w_hi, inf).
    let mut wh = grid[grid.len() - 1];
    for _ in 0..40 {
        let done = match kind {
            Kind::Phase => {
                let (emin, emax) = ax.enclosure(kind, wh, f64::INFINITY);
                let (dmin, dmax) = ax.derivative(kind, wh, f64::INFINITY);
                targets_in(kind, emin, emax).is_empty()
                    || ((dmin > 0.0 || dmax < 0.0)
                        && crossed(
                            kind,
                            ax.value(kind, wh),
                            ax.value(kind, f64::INFINITY),
                            true,
                        )
                        .is_empty())
            }
            Kind::LogMag => {
                // ln|L| = ln|k| + m_high ln w - sum e_r ln(h_r)/2 with the
                // h_r ranges of the module comment.
                let m_high = ax.m + ax.terms.iter().map(|t| t.e).sum::<f64>();
                let (mut min, mut max) = (ax.ln_k, ax.ln_k);
                for t in &ax.terms {
                    let h = |w: f64| w * w / (t.a * t.a + (w - t.b) * (w - t.b));
                    let hw = h(wh);
                    let (mut hmin, mut hmax) = (hw.min(1.0), hw.max(1.0));
                    if t.b > 0.0 {
                        let ws = (t.a * t.a + t.b * t.b) / t.b;
                        if ws > wh {
                            hmin = hmin.min(h(ws));
                            hmax = hmax.max(h(ws));
                        }
                    }
                    let (p, q) = (-0.5 * t.e * hmin.ln(), -0.5 * t.e * hmax.ln());
                    min += p.min(q);
                    max += p.max(q);
                }
                if m_high > 0.0 {
                    max = f64::INFINITY;
                    min += m_high * wh.ln();
                } else if m_high < 0.0 {
                    min = f64::NEG_INFINITY;
                    max += m_high * wh.ln();
                }
                min - SLACK > 0.0 || max + SLACK < 0.0
            }
        };
        if done {
            break;
        }
        let w1 = wh * 10.0;
        unc += resolve(ax, kind, wh, w1, false, &mut out);
        wh = w1;
    }
    out.sort_by(|a, b| a.total_cmp(b));
    (out, unc)
}

/// Every unity-gain crossing and phase crossing of the rational loop `l`
/// on `0 < w < inf` (see the module documentation for the certificate),
/// starting from the partition `grid` (rad/s, increasing, positive; e.g.
/// [`super::margins::rational_grid`]). Roots exactly on the imaginary axis
/// (other than the origin) split the domain: a phase jump through such a
/// pole or zero is not a crossing.
pub fn find_crossings(l: &Zpk, grid: &[f64]) -> CrossingSearch {
    if l.gain == 0.0 || !l.gain.is_finite() || grid.len() < 2 {
        return CrossingSearch::default();
    }
    let ax = Axis::new(l);
    let mut pts: Vec<f64> = grid.to_vec();
    let mut gaps = Vec::new();
    for t in &ax.terms {
        if t.a == 0.0 && t.b > 0.0 {
            let g = (t.b * (1.0 - 1e-12), t.b * (1.0 + 1e-12));
            pts.push(g.0);
            pts.push(g.1);
            gaps.push(g);
        }
    }
    pts.retain(|x| x.is_finite() && *x > 0.0);
    pts.sort_by(|a, b| a.total_cmp(b));
    pts.dedup();
    let (ug, u1) = search(&ax, Kind::LogMag, &pts, &gaps);
    let (pc, u2) = search(&ax, Kind::Phase, &pts, &gaps);
    CrossingSearch {
        unity_gain_omega: ug,
        phase_crossing_omega: pc,
        uncertified: u1 + u2,
    }
}

/// `L(i w)` from the factored form (for margins at the crossings).
pub(crate) fn eval_axis(l: &Zpk, w: f64) -> C64 {
    l.eval(C64::new(0.0, w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::margins::{margins_rational, phase_margin_deg, rational_grid};
    use crate::control::{GainMargin, PhaseCrossing, TWO_PI};
    use proptest::prelude::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    /// An independent dense brute force: a log grid at 200 points a decade
    /// over [1e-9, 1e18] rad/s (400 over [1e-2, 1e5], the roots' span), plus, around every root `a + i b`, points at
    /// quarter half-widths out to 50 half-widths and geometric (ratio 1.03)
    /// from there to 30 % of `|b|`; every sign change of `ln|L|` (unity
    /// gain) and of `Im L` (with `Re L < 0` at the root: a phase crossing)
    /// is refined by bisection on `L(i w)` itself.
    fn brute_force(l: &Zpk) -> (Vec<PhaseCrossing>, Vec<GainMargin>) {
        let mut w: Vec<f64> = (0..=5400)
            .map(|i| 1e-9 * 10f64.powf(i as f64 / 200.0))
            .chain((0..=2800).map(|i| 1e-2 * 10f64.powf(i as f64 / 400.0)))
            .collect();
        for r in l.zeros.iter().chain(&l.poles) {
            let (a, b) = (r.re.abs(), r.im.abs());
            if a == 0.0 && b == 0.0 {
                continue;
            }
            let hw = a.max(1e-300);
            let centre = if b > 0.0 { b } else { a };
            for k in -200..=200 {
                w.push(centre + 0.25 * hw * k as f64);
            }
            let mut d = 50.0 * hw;
            while d < 0.3 * centre {
                w.push(centre + d);
                w.push(centre - d);
                d *= 1.03;
            }
        }
        w.retain(|x| *x > 0.0 && x.is_finite());
        w.sort_by(|a, b| a.total_cmp(b));
        w.dedup();
        let ev = |x: f64| l.eval(c(0.0, x));
        let v: Vec<C64> = w.iter().map(|&x| ev(x)).collect();
        let bis = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
            let fa = f(a) > 0.0;
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if !(m > a && m < b) {
                    break;
                }
                if (f(m) > 0.0) == fa {
                    a = m;
                } else {
                    b = m;
                }
            }
            0.5 * (a + b)
        };
        let (mut ug, mut pc) = (Vec::new(), Vec::new());
        for k in 0..w.len() - 1 {
            let (x, y) = (v[k], v[k + 1]);
            if (x.norm() > 1.0) != (y.norm() > 1.0) {
                let wc = bis(&|s| ev(s).norm().ln(), w[k], w[k + 1]);
                ug.push(PhaseCrossing {
                    ugf_hz: wc / TWO_PI,
                    phase_margin_deg: phase_margin_deg(ev(wc)),
                });
            }
            if (x.im > 0.0) != (y.im > 0.0) {
                let wp = bis(&|s| ev(s).im, w[k], w[k + 1]);
                let lp = ev(wp);
                if lp.re < 0.0 {
                    pc.push(GainMargin {
                        freq_hz: wp / TWO_PI,
                        gain_margin_db: -20.0 * lp.norm().log10(),
                    });
                }
            }
        }
        (ug, pc)
    }

    /// Compare with tolerances: frequency 1e-9 relative (both sides
    /// bisect to ~1e-15; 1e-9 leaves room for the conditioning of a
    /// crossing where the phase or gain is nearly stationary), margins 1e-6
    /// (deg, dB).
    ///
    /// Every brute-force crossing must be in the certified list. The grid
    /// can miss a pair of crossings closer together than its spacing (a
    /// resonance peak grazing unity gain: seed 6519355250827914036 has two
    /// at 0.760659 and 0.760847 Hz, 2.5e-4 apart, where the grid's step is
    /// 3e-3), so a certified crossing the grid lacks is accepted only when
    /// checked on its own: `ln|L|` (or `Im L`, with `Re L < 0`) changes
    /// sign across `w (1 +- 1e-9)` and its margin is that of `L` there.
    fn assert_same(l: &Zpk, what: &str) {
        let (ug, pc) = margins_rational(l);
        let (bug, bpc) = brute_force(l);
        let ev = |x: f64| l.eval(c(0.0, x));
        let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b;
        let straddles = |w: f64, f: &dyn Fn(C64) -> f64| {
            let (lo, hi) = (w * (1.0 - 1e-9), w * (1.0 + 1e-9));
            (f(ev(lo)) > 0.0) != (f(ev(hi)) > 0.0)
        };
        for y in &bug {
            let x = ug.iter().find(|x| near(x.ugf_hz, y.ugf_hz));
            let x = x.unwrap_or_else(|| {
                panic!("{what}: brute-force crossing {y:?} missing from {ug:?}")
            });
            assert!(
                (x.phase_margin_deg - y.phase_margin_deg).abs() <= 1e-6,
                "{what}: {x:?} {y:?}"
            );
        }
        for x in &ug {
            if bug.iter().any(|y| near(x.ugf_hz, y.ugf_hz)) {
                continue;
            }
            let w = x.ugf_hz * TWO_PI;
            assert!(
                straddles(w, &|z: C64| z.norm().ln()),
                "{what}: {x:?} is not a unity-gain crossing ({bug:?})"
            );
            assert!(
                (x.phase_margin_deg - phase_margin_deg(ev(w))).abs() <= 1e-6,
                "{what}: {x:?}"
            );
        }
        let mut f: Vec<f64> = ug.iter().map(|x| x.ugf_hz).collect();
        f.dedup_by(|a, b| near(*a, *b));
        assert_eq!(f.len(), ug.len(), "{what}: a crossing twice in {ug:?}");
        for y in &bpc {
            let x = pc.iter().find(|x| near(x.freq_hz, y.freq_hz));
            let x = x.unwrap_or_else(|| {
                panic!("{what}: brute-force phase crossing {y:?} missing from {pc:?}")
            });
            assert!(
                (x.gain_margin_db - y.gain_margin_db).abs() <= 1e-6,
                "{what}: {x:?} {y:?}"
            );
        }
        for x in &pc {
            if bpc.iter().any(|y| near(x.freq_hz, y.freq_hz)) {
                continue;
            }
            let w = x.freq_hz * TWO_PI;
            assert!(
                straddles(w, &|z: C64| z.im) && ev(w).re < 0.0,
                "{what}: {x:?} is not a phase crossing ({bpc:?})"
            );
            let gm = -20.0 * ev(w).norm().log10();
            assert!((x.gain_margin_db - gm).abs() <= 1e-6, "{what}: {x:?}");
        }
        let mut f: Vec<f64> = pc.iter().map(|x| x.freq_hz).collect();
        f.dedup_by(|a, b| near(*a, *b));
        assert_eq!(f.len(), pc.len(), "{what}: a crossing twice in {pc:?}");
    }

    /// The seed where the grid misses a grazing pair (see `assert_same`).
    #[test]
    fn a_grazing_pair_the_grid_misses() {
        let l = random_loop(6519355250827914036, 37);
        let (ug, _) = margins_rational(&l);
        let (bug, _) = brute_force(&l);
        assert_eq!(ug.len(), bug.len() + 2);
        let pair: Vec<_> = ug
            .iter()
            .filter(|x| x.ugf_hz > 0.7606 && x.ugf_hz < 0.7609)
            .collect();
        assert_eq!(pair.len(), 2, "{ug:?}");
        // Between the two, the loop gain is above one: a real excursion.
        let mid = 0.5 * (pair[0].ugf_hz + pair[1].ugf_hz) * TWO_PI;
        assert!(l.eval(c(0.0, mid)).norm() > 1.0);
        assert_same(&l, "grazing pair");
    }

    /// splitmix64
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
            lo * (hi / lo).powf(self.next())
        }
    }

    fn pair(w0: f64, q: f64) -> [C64; 2] {
        let z = 1.0 / (2.0 * q);
        let (re, im) = (-z * w0, w0 * (1.0 - z * z).sqrt());
        [c(re, im), c(re, -im)]
    }

    /// A random lightly damped loop: `n_poles` poles (pairs at 1 to 1e3
    /// rad/s with Q from 0.6 to 1e7, the odd one real), zeros two to five
    /// fewer: pairs next to some poles (violin-like pole-zero pairs), real
    /// ones elsewhere, one right-half-plane zero sometimes; the gain puts
    /// unity gain at a random frequency in the span.
    fn random_loop(seed: u64, n_poles: usize) -> Zpk {
        let mut r = Rng(seed);
        let mut poles = Vec::new();
        while poles.len() + 2 <= n_poles {
            let w0 = r.log_uniform(1.0, 1e3);
            let q = r.log_uniform(0.6, 1e7);
            poles.extend(pair(w0, q));
        }
        if poles.len() < n_poles {
            poles.push(c(-r.log_uniform(1.0, 1e3), 0.0));
        }
        let n_zeros = n_poles - 2 - (r.next() * 4.0) as usize;
        let mut zeros = Vec::new();
        let pole_freqs: Vec<f64> = poles
            .iter()
            .filter(|p| p.im > 0.0)
            .map(|p| p.norm())
            .collect();
        let mut i = 0;
        while zeros.len() + 2 <= n_zeros {
            let w0 = if i < pole_freqs.len() && r.next() < 0.6 {
                pole_freqs[i] * (1.0 + 0.05 * (r.next() - 0.5))
            } else {
                r.log_uniform(1.0, 1e3)
            };
            i += 1;
            zeros.extend(pair(w0, r.log_uniform(0.6, 1e7)));
        }
        while zeros.len() < n_zeros {
            let s = if r.next() < 0.15 { 1.0 } else { -1.0 };
            zeros.push(c(s * r.log_uniform(1.0, 1e3), 0.0));
        }
        let unit = Zpk::new(zeros.clone(), poles.clone(), 1.0).unwrap();
        let wu = r.log_uniform(3.0, 300.0);
        let k = 1.0 / unit.eval(c(0.0, wu)).norm();
        Zpk::new(zeros, poles, k).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

        /// Every crossing of random lightly damped loops with 20-80 poles
        /// and Q up to 1e7, against the dense brute force.
        #[test]
        fn every_crossing_of_random_lightly_damped_loops(seed in any::<u64>(), n in 20usize..=80) {
            let l = random_loop(seed, n);
            assert_same(&l, &format!("seed {seed}, {n} poles"));
        }
    }

    fn example_loop(text: &str) -> Zpk {
        let spec = crate::model::loopfile::LoopSpec::from_toml(text).unwrap();
        match spec.plant(&|_: &str| unreachable!()).unwrap() {
            crate::model::loopfile::Plant::Rational(g) => g.series(&spec.controller().unwrap()),
            _ => panic!("rational plant"),
        }
    }

    /// The thesis example loops (examples/control): every crossing, as the
    /// brute force, all certified.
    #[test]
    fn thesis_example_loops_match_the_brute_force() {
        for (name, text) in [
            (
                "initial_lock",
                include_str!("../../../../examples/control/initial_lock.toml"),
            ),
            (
                "initial_lock_emphasis",
                include_str!("../../../../examples/control/initial_lock_emphasis.toml"),
            ),
            ("yaw", include_str!("../../../../examples/control/yaw.toml")),
        ] {
            let l = example_loop(text);
            assert_same(&l, name);
            assert_eq!(
                find_crossings(&l, &rational_grid(&l)).uncertified,
                0,
                "{name}"
            );
        }
    }

    /// The local horizontal loops (Table 5.2 plant with unit DC gain, with
    /// the Table 5.3 filter of unit DC gain, and unity feedback): |L| = 1
    /// at w -> 0 (a "crossing at 0" that rounding turns into noise). The
    /// search ends, reports nothing on the plateau, and the same crossings
    /// as the brute force above 1e-3 Hz (below it the brute force sees the
    /// rounding noise of |L| - 1 ~ 1e-16, like python-control's spurious
    /// crossing at 3e-10 Hz, docs/control.md); tolerances as `assert_same`.
    #[test]
    fn unit_dc_gain_loops_match_above_the_plateau() {
        for text in [
            include_str!("../../../../examples/control/local_horizontal.toml"),
            include_str!("../../../../examples/control/local_horizontal_unity.toml"),
        ] {
            let l = example_loop(text);
            let (ug, pc) = margins_rational(&l);
            assert!(
                ug.iter().all(|c| c.ugf_hz > 1e-3),
                "nothing on the plateau: {ug:?}"
            );
            let (bug, bpc) = brute_force(&l);
            let above = |f: f64| f > 1e-3;
            let ug: Vec<(f64, f64)> = ug
                .iter()
                .map(|c| (c.ugf_hz, c.phase_margin_deg))
                .filter(|f| above(f.0))
                .collect();
            let bug: Vec<(f64, f64)> = bug
                .iter()
                .map(|c| (c.ugf_hz, c.phase_margin_deg))
                .filter(|f| above(f.0))
                .collect();
            let pc: Vec<(f64, f64)> = pc
                .iter()
                .map(|c| (c.freq_hz, c.gain_margin_db))
                .filter(|f| above(f.0))
                .collect();
            let bpc: Vec<(f64, f64)> = bpc
                .iter()
                .map(|c| (c.freq_hz, c.gain_margin_db))
                .filter(|f| above(f.0))
                .collect();
            assert!(!ug.is_empty() && !pc.is_empty());
            assert_eq!(ug.len(), bug.len(), "{ug:?} {bug:?}");
            assert_eq!(pc.len(), bpc.len(), "{pc:?} {bpc:?}");
            for (x, y) in ug.iter().zip(&bug).chain(pc.iter().zip(&bpc)) {
                assert!(
                    (x.0 - y.0).abs() <= 1e-9 * y.0 && (x.1 - y.1).abs() <= 1e-6,
                    "{x:?} {y:?}"
                );
            }
        }
    }

    #[test]
    fn closed_forms_and_end_cases() {
        // L = K / (s (1 + s/p)): one crossing (closed form in margins.rs).
        let l = Zpk::new(vec![], vec![c(0.0, 0.0), c(-40.0, 0.0)], 400.0).unwrap();
        let s = find_crossings(&l, &rational_grid(&l));
        assert_eq!(s.unity_gain_omega.len(), 1);
        assert!(s.phase_crossing_omega.is_empty());
        assert_eq!(s.uncertified, 0);
        // K / (s+a)^3: phase crossing at sqrt(3) a exactly.
        let a = 5.0;
        let l = Zpk::new(vec![], vec![c(-a, 0.0); 3], 20.0 * a * a * a).unwrap();
        let s = find_crossings(&l, &rational_grid(&l));
        assert_eq!(s.phase_crossing_omega.len(), 1);
        assert!((s.phase_crossing_omega[0] - 3f64.sqrt() * a).abs() < 1e-12 * a);
        // 1/s^2 rolls the phase to -180 only at infinity: no crossing
        // there (the phase tends to an odd multiple of pi), none reported.
        let l = Zpk::new(vec![c(-1.0, 0.0)], vec![c(-2.0, 0.0); 3], 1.0).unwrap();
        let s = find_crossings(&l, &rational_grid(&l));
        assert!(s.phase_crossing_omega.is_empty(), "{s:?}");
        // L(0) = -3 (RHP pole): the phase starts at -180 deg exactly; the
        // start is not a crossing at positive frequency.
        let l = Zpk::new(vec![], vec![c(1.0, 0.0)], 3.0).unwrap();
        let s = find_crossings(&l, &rational_grid(&l));
        assert!(s.phase_crossing_omega.is_empty(), "{s:?}");
        assert_eq!(s.unity_gain_omega.len(), 1);
        assert!((s.unity_gain_omega[0] - 8f64.sqrt()).abs() < 1e-12);
        // An undamped pole pair: the phase jumps through it (no crossing),
        // the gain crosses unity on both sides.
        let l = Zpk::new(
            vec![],
            vec![c(0.0, 10.0), c(0.0, -10.0), c(-1.0, 0.0)],
            50.0,
        )
        .unwrap();
        let s = find_crossings(&l, &rational_grid(&l));
        assert_eq!(s.unity_gain_omega.len(), 2, "{s:?}");
        // An exactly cancelled lightly damped pair changes nothing.
        let base = Zpk::new(vec![], vec![c(-a, 0.0); 3], 20.0 * a * a * a).unwrap();
        let pr = pair(30.0, 1e7).to_vec();
        let cancelled = Zpk::new(pr.clone(), [base.poles.clone(), pr].concat(), base.gain).unwrap();
        let x = find_crossings(&cancelled, &rational_grid(&cancelled));
        assert_eq!(x.phase_crossing_omega.len(), 1);
        assert!((x.phase_crossing_omega[0] - 3f64.sqrt() * a).abs() < 1e-12 * a);
        assert_eq!(x.uncertified, 0);
        // Zero gain: nothing, no panic.
        let l = Zpk::new(vec![], vec![c(-1.0, 0.0)], 0.0).unwrap();
        assert_eq!(
            find_crossings(&l, &rational_grid(&l)),
            CrossingSearch::default()
        );
    }

    /// Issue 12 item 4: a 44-pole loop, the thesis eq. 5.6 controller
    /// (gain 1e12, 9 poles at 0.2 Hz, 10 zeros at 1.5 Hz, 5 poles at 500
    /// Hz, `initial_lock.toml`) and an 8th-order Butterworth low-pass at 1
    /// kHz, on the AIGO pendulum (0.9099 Hz, Q 100, DC gain 0.007281 m/N)
    /// with ten lightly damped violin pairs: five groups at multiples of the
    /// AIGO ribbons' 211.25 Hz, split x/y by 0.6 %, Q 1e5 to 1e7, each pole
    /// pair with its anti-resonance zero pair 0.2 %/n below (a collocated
    /// force-to-displacement plant alternates zeros and poles), unit DC
    /// gain each. Each violin pair swings the phase by +180 deg and back
    /// within a few widths, so the phase crossings crowd the violin groups;
    /// the count must equal the brute force's (19; the former sign-change
    /// scan of the production grid finds 17), every margin within the
    /// tolerances.
    #[test]
    fn forty_four_pole_violin_loop_has_every_crossing() {
        let text = r#"
            name = "eq. 5.6 with a Butterworth"
            [plant]
            zpk = { gain = 1.0 }
            [[filter]]
            type = "gain"
            value = 1e12
            [[filter]]
            type = "lowpass"
            f = "0.2 Hz"
            order = 9
            [[filter]]
            type = "zeros_term"
            f = "1.5 Hz"
            order = 10
            [[filter]]
            type = "lowpass"
            f = "500 Hz"
            order = 5
            [[filter]]
            type = "butterworth"
            f = "1 kHz"
            order = 8
            "#;
        let spec = crate::model::loopfile::LoopSpec::from_toml(text).unwrap();
        let mut g = crate::control::filters::resonance(0.9099, 100.0)
            .unwrap()
            .scaled(0.007281);
        for n in 1..=5 {
            for (split, q) in [(1.0, 1e5 * n as f64), (1.006, 1e7 / n as f64)] {
                let wp = TWO_PI * 211.25 * n as f64 * split;
                let wz = wp * (1.0 - 2e-3 / n as f64);
                let v = Zpk::new(
                    pair(wz, q).to_vec(),
                    pair(wp, q).to_vec(),
                    (wp / wz).powi(2),
                )
                .unwrap();
                g = g.series(&v);
            }
        }
        let l = g.series(&spec.controller().unwrap());
        assert_eq!(l.poles.len(), 44);
        let (_, bpc) = brute_force(&l);
        // The old 60-per-decade grid scan, for the record (not asserted).
        let w = rational_grid(&l);
        let v = l.response_omega(&w);
        let old = (0..w.len() - 1)
            .filter(|&k| {
                (v[k].im > 0.0) != (v[k + 1].im > 0.0) && (v[k].re < 0.0 || v[k + 1].re < 0.0)
            })
            .count();
        eprintln!("44-pole loop: brute force {} phase crossings, sign changes on the production grid {old}", bpc.len());
        for g in &bpc {
            eprintln!("  {:.6} Hz  {:.3} dB", g.freq_hz, g.gain_margin_db);
        }
        assert!(
            bpc.len() >= 15,
            "the case should have many phase crossings: {bpc:?}"
        );
        assert_same(&l, "44-pole loop");
        assert_eq!(find_crossings(&l, &w).uncertified, 0);
    }
}
