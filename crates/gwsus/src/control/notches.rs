//! Violin notches designed from the plant's own modes.
//!
//! A loop around a suspension whose wires or ribbons have their own
//! (violin) modes sees each harmonic as a group of near-degenerate, very
//! lightly damped resonances (one per wire; Q ~ 1e7 for niobium ribbons).
//! Their peaks can lift the loop gain through unity again far above the
//! unity-gain frequency, and the loop needs a notch per troublesome group
//! (thesis sec. 4.3.1: "notch filters will be required within the length
//! control systems. The number of filters and their Q will depend on the
//! suspension violin modes"; sec. 4.4.1: "a notch filter is required for
//! every troublesome violin mode"; sec. 3.2: "the knowledge of the likely
//! frequencies and Q-factors is often enough to design control systems in
//! the presence of these violin modes"; the eq. 5.6 lock loop of sec. 5.4.1
//! has none).
//!
//! [`design_violin_notches`] designs one proper notch
//! ([`filters::notch`]) per group from the group's modes (frequencies and
//! Q) and the un-notched open loop `L` at the modes:
//!
//! - group band: `f_lo`, `f_hi` the lowest and highest mode, spread
//!   `df = f_hi - f_lo`, mode width `w = max_i f_i / Q_i`, covered width
//!   `W = df + w` (the peaks' half-power bands all lie in `[f_lo - w/2,
//!   f_hi + w/2]`);
//! - centre `f0 = sqrt(f_lo f_hi)` (the geometric mean);
//! - peak `p = max |L|` at the modes (each probed at `f_i (1 + u/(2 Q_i))`,
//!   `u` in {-1, -1/2, 0, 1/2, 1}) and the requested margin `M` dB: the
//!   target `t = 10^(-M/20)` and the attenuation needed `A = p / t`; a
//!   group with `A <= 1` gets no notch;
//! - notch bandwidth `B = f0 / Q_n = 2 A W` and depth `D = 20 log10(A) + 6`
//!   dB (`Q_z = Q_n 10^(D/20)`).
//!
//! With `x = 2 Q_n |f - f0| / f0 <= Q_n W / f0 = 1/(2A)` over the covered
//! band, the notch's magnitude `|N|^2 = (x^2 + (Q_n/Q_z)^2) / (x^2 + 1)` is
//! at most `1/(4A^2) + 1/(4A^2)`, so `|N| <= 1/(A sqrt 2)` and `|L N| <= t /
//! sqrt 2` at every mode: the margin with 3 dB to spare (to first order in
//! `W / f0`). The design is then checked on the loop itself (every notch in
//! series) and, where a peak still misses the target, redone with `A`
//! raised by the shortfall. A proper notch has `|N| <= 1` at every
//! frequency (its zeros are less damped than its poles at the same `w0`),
//! so notches never raise the loop gain elsewhere; they cost phase below
//! their centre, about `f f0 / (Q_n (f0^2 - f^2))` rad at `f`.

use super::filters;
use super::zpk::Zpk;
use super::{ControlError, C64, TWO_PI};

/// The open loop `L` at any frequencies (Hz).
pub type OpenLoopFn<'a> = dyn Fn(&[f64]) -> Result<Vec<C64>, ControlError> + 'a;

/// A designed notch: pole Q, depth (dB) and the filter.
type Designed = Option<(f64, f64, Zpk)>;

/// A lightly damped mode of the plant: frequency and quality factor.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ResonantMode {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Quality factor.
    pub q: f64,
}

/// A group of near-degenerate modes (e.g. one violin harmonic of the four
/// ribbons of a suspension), to be covered by one notch.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModeGroup {
    /// A label for reports (e.g. `"group 1 (bending x)"`).
    pub label: String,
    /// The group's modes.
    pub modes: Vec<ResonantMode>,
}

/// The notch designed for one group (or why none was needed).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GroupNotch {
    /// The group's label.
    pub label: String,
    /// Number of modes in the group.
    pub mode_count: usize,
    /// Lowest mode frequency `f_lo`, Hz.
    pub f_lo_hz: f64,
    /// Highest mode frequency `f_hi`, Hz.
    pub f_hi_hz: f64,
    /// Notch centre `sqrt(f_lo f_hi)`, Hz.
    pub centre_hz: f64,
    /// Spread `f_hi - f_lo`, Hz.
    pub spread_hz: f64,
    /// Widest mode's half-power width `max f_i / Q_i`, Hz.
    pub mode_width_hz: f64,
    /// Peak open-loop gain at the modes without the notches, dB.
    pub peak_db: f64,
    /// Peak open-loop gain at the modes with every notch in series, dB.
    pub notched_peak_db: f64,
    /// The notch's pole Q `f0 / B` (`None`: no notch needed).
    pub notch_q: Option<f64>,
    /// The notch's depth at its centre, dB (`None`: no notch needed).
    pub depth_db: Option<f64>,
}

/// The probes of a mode's peak: `f (1 + u/(2Q))`, `u` in {-1, -1/2, 0,
/// 1/2, 1}.
fn probes(m: &ResonantMode) -> [f64; 5] {
    let h = 1.0 / (2.0 * m.q);
    [-1.0, -0.5, 0.0, 0.5, 1.0].map(|u| m.frequency_hz * (1.0 + u * h))
}

/// The notch's pole Q and depth for a group of covered width `w_hz` at
/// `f0_hz` needing the attenuation `a` (> 1): `B = 2 a W`, `Q_n = f0/B`,
/// `D = 20 log10(a) + 6` dB (module docs).
pub fn notch_parameters(f0_hz: f64, w_hz: f64, a: f64) -> (f64, f64) {
    (f0_hz / (2.0 * a * w_hz), 20.0 * a.log10() + 6.0)
}

/// The deepest notch designed, dB: deeper puts the zeros within rounding of
/// the imaginary axis.
pub const MAX_DEPTH_DB: f64 = 200.0;

/// Design one notch per group so that the open-loop gain at every mode of
/// every group is at most `-margin_db` (module docs for the formulas).
/// `open_loop` gives the un-notched open loop `L` at any frequencies (Hz).
/// Errors: a group without modes, a mode with a non-positive frequency or
/// Q, a margin outside (0, 100] dB, and a margin that cannot be met (the
/// notch would need a pole Q below 1, a bandwidth above its centre
/// frequency, or a depth beyond [`MAX_DEPTH_DB`]) name the group. Returns
/// one [`GroupNotch`] per group, in order, and the notches designed.
pub fn design_violin_notches(
    groups: &[ModeGroup],
    open_loop: &OpenLoopFn,
    margin_db: f64,
) -> Result<(Vec<GroupNotch>, Vec<Zpk>), ControlError> {
    if !(margin_db > 0.0 && margin_db <= 100.0) {
        return Err(ControlError::Parameter {
            name: "margin_db".into(),
            value: margin_db,
            expected: "a gain margin at the modes from above 0 to 100 dB".into(),
        });
    }
    let target = 10f64.powf(-margin_db / 20.0);
    // the probes of every group, and the un-notched loop there
    let mut bands = Vec::with_capacity(groups.len());
    for g in groups {
        if g.modes.is_empty() {
            return Err(ControlError::Data {
                what: format!("{} has no modes", g.label),
            });
        }
        for m in &g.modes {
            if !(m.frequency_hz > 0.0 && m.frequency_hz.is_finite() && m.q > 0.5 && m.q.is_finite())
            {
                return Err(ControlError::Data {
                    what: format!(
                        "{}: a mode at {} Hz with Q {} (needs a positive frequency and a Q above 1/2)",
                        g.label, m.frequency_hz, m.q
                    ),
                });
            }
        }
        let f: Vec<f64> = g.modes.iter().flat_map(probes).collect();
        let l = open_loop(&f)?;
        if l.len() != f.len() || l.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
            return Err(ControlError::Data {
                what: format!("{}: the open loop is not finite at its modes", g.label),
            });
        }
        let f_lo = g
            .modes
            .iter()
            .map(|m| m.frequency_hz)
            .fold(f64::MAX, f64::min);
        let f_hi = g.modes.iter().map(|m| m.frequency_hz).fold(0.0, f64::max);
        let w = g
            .modes
            .iter()
            .map(|m| m.frequency_hz / m.q)
            .fold(0.0, f64::max);
        let peak = l.iter().map(|v| v.norm()).fold(0.0, f64::max);
        bands.push((f, l, f_lo, f_hi, w, peak));
    }
    // attenuation asked of each group's notch (None: none needed)
    let mut need: Vec<Option<f64>> = bands
        .iter()
        .map(|b| (b.5 > target).then_some(b.5 / target))
        .collect();
    let build = |need: &[Option<f64>]| -> Result<Vec<Designed>, ControlError> {
        need.iter()
            .zip(&bands)
            .zip(groups)
            .map(|((a, b), g)| {
                let Some(a) = *a else { return Ok(None) };
                let (f_lo, f_hi, w) = (b.2, b.3, b.4);
                let f0 = (f_lo * f_hi).sqrt();
                let (qn, depth) = notch_parameters(f0, (f_hi - f_lo) + w, a);
                let why = if qn < 1.0 {
                    Some(format!("a notch of Q {qn:.3e} (below 1: wider than its centre frequency)"))
                } else if depth > MAX_DEPTH_DB {
                    Some(format!("a notch {depth:.1} dB deep (above {MAX_DEPTH_DB} dB)"))
                } else {
                    None
                };
                if let Some(why) = why {
                    return Err(ControlError::Data {
                        what: format!(
                            "margin_db = {margin_db} cannot be met at {} ({f0:.6} Hz, peak |L| {:.1} dB): it needs {why}; lower the loop gain there or ask a smaller margin",
                            g.label,
                            20.0 * b.5.log10()
                        ),
                    });
                }
                Ok(Some((qn, depth, filters::notch(f0, qn, depth)?)))
            })
            .collect()
    };
    for _ in 0..30 {
        let designed = build(&need)?;
        let all: Vec<&Zpk> = designed.iter().flatten().map(|d| &d.2).collect();
        let notched_peak = |b: &(Vec<f64>, Vec<C64>, f64, f64, f64, f64)| -> f64 {
            b.0.iter()
                .zip(&b.1)
                .map(|(&f, l)| {
                    let s = C64::new(0.0, TWO_PI * f);
                    all.iter().fold(*l, |acc, n| acc * n.eval(s)).norm()
                })
                .fold(0.0, f64::max)
        };
        let after: Vec<f64> = bands.iter().map(notched_peak).collect();
        let mut ok = true;
        for (k, &p) in after.iter().enumerate() {
            if p > target {
                ok = false;
                // raise the asked attenuation by the shortfall (and a little)
                need[k] = Some(need[k].unwrap_or(1.0) * 1.25 * p / target);
            }
        }
        if ok {
            let out = groups
                .iter()
                .zip(&bands)
                .zip(&designed)
                .zip(&after)
                .map(|(((g, b), d), &p)| GroupNotch {
                    label: g.label.clone(),
                    mode_count: g.modes.len(),
                    f_lo_hz: b.2,
                    f_hi_hz: b.3,
                    centre_hz: (b.2 * b.3).sqrt(),
                    spread_hz: b.3 - b.2,
                    mode_width_hz: b.4,
                    peak_db: 20.0 * b.5.max(f64::MIN_POSITIVE).log10(),
                    notched_peak_db: 20.0 * p.max(f64::MIN_POSITIVE).log10(),
                    notch_q: d.as_ref().map(|d| d.0),
                    depth_db: d.as_ref().map(|d| d.1),
                })
                .collect();
            let zpks = designed.into_iter().flatten().map(|d| d.2).collect();
            return Ok((out, zpks));
        }
    }
    Err(ControlError::Data {
        what: format!(
            "margin_db = {margin_db} not met after 30 redesigns; lower the loop gain at the modes or ask a smaller margin"
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::margins::analyse_rational;

    /// A pole (or zero) pair at `f` Hz with quality factor `q`.
    fn pair(f: f64, q: f64) -> Vec<C64> {
        filters::resonance_roots(f, q).unwrap().to_vec()
    }

    /// The synthetic plant: a pendulum (0.91 Hz, Q 100, 1/(m w0^2) = 7.28e-3
    /// m/N, the AIGO test mass) times a violin dipole per mode (pole pair at
    /// `f`, zero pair `eps` below it, unit DC gain: a peak ~ 2 Q eps above
    /// the background), and the modes: two groups of three at 211.25 Hz
    /// (spread 0.012 Hz, Q 1e6) and 422.5 Hz (spread 0.006 Hz, Q 5e5), plus
    /// a low-Q single mode at 300 Hz (Q 300).
    fn synthetic() -> (Zpk, Vec<ModeGroup>) {
        let mut g = filters::resonance(0.9099, 100.0).unwrap().scaled(0.007281);
        let spec: [(&str, f64, f64, f64, f64); 3] = [
            ("first", 211.25, 0.006, 1e6, 1e-5),
            ("second", 422.5, 0.003, 5e5, 4e-5),
            ("low-Q", 300.0, 0.0, 300.0, 1e-2),
        ];
        let mut groups = Vec::new();
        for (label, f, half, q, eps) in spec {
            let fs: Vec<f64> = if half > 0.0 {
                vec![f - half, f, f + half]
            } else {
                vec![f]
            };
            for &fk in &fs {
                let fz = fk * (1.0 - eps);
                let v = Zpk::new(pair(fz, q), pair(fk, q), (fk / fz).powi(2)).unwrap();
                g = g.series(&v);
            }
            groups.push(ModeGroup {
                label: label.into(),
                modes: fs
                    .iter()
                    .map(|&frequency_hz| ResonantMode { frequency_hz, q })
                    .collect(),
            });
        }
        (g, groups)
    }

    /// The eq. 5.6 hold filter (gain 1e12, 0.2 Hz 9th-order low-pass, 1.5
    /// Hz 10th-order zeros, 500 Hz 5th-order low-pass).
    fn eq_5_6() -> Zpk {
        filters::gain(1e12)
            .series(&filters::lowpass_poles(0.2, 9).unwrap())
            .series(&filters::zeros_term(1.5, 10).unwrap())
            .series(&filters::lowpass_poles(500.0, 5).unwrap())
    }

    /// Pendulum plus violin dipoles of known f, Q and spread: the designed
    /// notches sit at the geometric mean of each group, have the width and
    /// depth of the formulas, bring |L| at and around every mode below
    /// -margin (checked on a dense grid, not on the designer's probes), and
    /// the notched loop is stable by its closed-loop poles where the
    /// un-notched one is not; the phase lost at the UGF is the notches'
    /// own phase there.
    #[test]
    fn notches_bring_every_violin_peak_below_the_margin() {
        let (g, groups) = synthetic();
        let h = eq_5_6();
        let l = g.series(&h);
        let before = analyse_rational(&l).unwrap();
        assert_eq!(before.stability.is_stable(), Some(false), "{before:?}");
        let open_loop = |f: &[f64]| -> Result<Vec<C64>, ControlError> { Ok(l.response_hz(f)) };
        let margin = 12.0;
        let (designs, notches) = design_violin_notches(&groups, &open_loop, margin).unwrap();
        assert_eq!(designs.len(), 3);
        // every group needs a notch (the low-Q mode's width, not the spread,
        // sets its width); each notch's centre and width are the formulas'
        // (by hand: the group's extremes and Q)
        let hand: [(f64, f64, f64); 3] = [
            (211.244, 211.256, 211.256 / 1e6),
            (422.497, 422.503, 422.503 / 5e5),
            (300.0, 300.0, 1.0),
        ];
        let mut used = 0;
        for (d, (lo, hi, w)) in designs.iter().zip(hand) {
            let f0 = (lo * hi).sqrt();
            assert!((d.centre_hz / f0 - 1.0).abs() < 1e-12, "{d:?}");
            assert!((d.spread_hz - (hi - lo)).abs() < 1e-9, "{d:?}");
            assert!((d.mode_width_hz / w - 1.0).abs() < 1e-9, "{d:?}");
            // A = peak / target from the reported peak; B = 2 A W
            let a = 10f64.powf((d.peak_db + margin) / 20.0);
            let qn = d.notch_q.expect("a notch");
            assert!(
                (qn / (f0 / (2.0 * a * (hi - lo + w))) - 1.0).abs() < 1e-9,
                "{d:?}"
            );
            assert!((d.depth_db.unwrap() - (20.0 * a.log10() + 6.0)).abs() < 1e-9);
            // the zpk: poles at f0 with Q qn, zeros at f0 deeper by depth
            let n = &notches[used];
            used += 1;
            let p = n.poles[0];
            assert!((p.norm() / (TWO_PI * f0) - 1.0).abs() < 1e-12);
            assert!((p.norm() / (2.0 * p.re.abs()) / qn - 1.0).abs() < 1e-9);
            let at = n.eval(C64::new(0.0, TWO_PI * f0)).norm();
            assert!((20.0 * at.log10() + d.depth_db.unwrap()).abs() < 1e-6);
        }
        assert_eq!(used, notches.len());
        // every peak on a dense grid around each group, with all notches
        let ln = notches.iter().fold(l.clone(), |a, n| a.series(n));
        let target = -margin;
        for gr in &groups {
            let lo = gr.modes[0].frequency_hz;
            let hi = gr.modes[gr.modes.len() - 1].frequency_hz;
            let w = hi / gr.modes[0].q;
            let (a, b) = (lo - 5.0 * w, hi + 5.0 * w);
            let mut f: Vec<f64> = (0..=20000)
                .map(|k| a + (b - a) * k as f64 / 20000.0)
                .collect();
            f.extend(gr.modes.iter().map(|m| m.frequency_hz));
            let peak_before = l
                .response_hz(&f)
                .iter()
                .map(|v| 20.0 * v.norm().log10())
                .fold(f64::MIN, f64::max);
            let peak = ln
                .response_hz(&f)
                .iter()
                .map(|v| 20.0 * v.norm().log10())
                .fold(f64::MIN, f64::max);
            assert!(
                peak <= target,
                "{}: {peak} dB (before {peak_before})",
                gr.label
            );
        }
        let after = analyse_rational(&ln).unwrap();
        assert_eq!(after.stability.is_stable(), Some(true), "{after:?}");
        assert!(after.closed_loop_poles.iter().all(|p| p.re < 0.0));
        // one UGF, and its phase margin lower by the notches' phase there
        let (c0, c1) = (&before.crossings[0], &after.crossings[0]);
        assert_eq!(after.crossings.len(), 1, "{:?}", after.crossings);
        let s = C64::new(0.0, TWO_PI * c1.ugf_hz);
        let lag: f64 = notches.iter().map(|n| n.eval(s).arg().to_degrees()).sum();
        assert!(lag < 0.0);
        assert!(
            (c1.phase_margin_deg - c0.phase_margin_deg - lag).abs() < 0.02,
            "{c0:?} {c1:?} {lag}"
        );
    }

    #[test]
    fn bad_input_names_the_problem() {
        let (g, groups) = synthetic();
        let l = g.series(&eq_5_6());
        let ol = |f: &[f64]| -> Result<Vec<C64>, ControlError> { Ok(l.response_hz(f)) };
        let e = design_violin_notches(&groups, &ol, 0.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("margin_db"), "{e}");
        let e = design_violin_notches(&groups, &ol, 100.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("cannot be met") && e.contains("first"), "{e}");
        let empty = [ModeGroup {
            label: "empty".into(),
            modes: vec![],
        }];
        let e = design_violin_notches(&empty, &ol, 10.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("empty"), "{e}");
        let bad = [ModeGroup {
            label: "bad".into(),
            modes: vec![ResonantMode {
                frequency_hz: 100.0,
                q: f64::NAN,
            }],
        }];
        let e = design_violin_notches(&bad, &ol, 10.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad") && e.contains("Q"), "{e}");
    }
}
