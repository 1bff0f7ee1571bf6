//! The filter library: the thesis's forms (Table 5.3, eqs. 5.6, 5.7) and the
//! usual ones. Frequencies are in Hz in the arguments (`_hz`), roots in
//! rad/s in the results.

use super::zpk::Zpk;
use super::{ControlError, C64, TWO_PI};

/// `v` if positive and finite, else a parameter error naming `name` (the
/// one check of the control, isolation and simulation inputs).
pub(crate) fn positive(name: &str, v: f64) -> Result<f64, ControlError> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(ControlError::Parameter {
            name: name.into(),
            value: v,
            expected: "a positive finite value".into(),
        })
    }
}

fn order(n: usize) -> Result<i32, ControlError> {
    if (1..=64).contains(&n) {
        Ok(n as i32)
    } else {
        Err(ControlError::Parameter {
            name: "order".into(),
            value: n as f64,
            expected: "an order from 1 to 64".into(),
        })
    }
}

/// The roots of `s^2 + s w0/Q + w0^2` (rad/s).
pub fn resonance_roots(f0_hz: f64, q: f64) -> Result<[C64; 2], ControlError> {
    let w0 = TWO_PI * positive("f0_hz", f0_hz)?;
    let q = positive("q", q)?;
    let sigma = -w0 / (2.0 * q);
    let disc = 1.0 - 1.0 / (4.0 * q * q);
    Ok(if disc >= 0.0 {
        let wd = w0 * disc.sqrt();
        [C64::new(sigma, wd), C64::new(sigma, -wd)]
    } else {
        let r = w0 * (-disc).sqrt();
        [C64::new(sigma + r, 0.0), C64::new(sigma - r, 0.0)]
    })
}

/// A constant gain.
pub fn gain(k: f64) -> Zpk {
    Zpk::gain(k)
}

/// An integrator `2 pi f_unity / s`, unity gain at `f_unity_hz`.
pub fn integrator(f_unity_hz: f64) -> Result<Zpk, ControlError> {
    let w = TWO_PI * positive("f_unity_hz", f_unity_hz)?;
    Zpk::new(vec![], vec![C64::new(0.0, 0.0)], w)
}

/// Lead/lag `(1 + a T s) / (1 + T s)` (thesis Table 5.3: a = 5, T = 0.71 s):
/// a lead for a > 1, a lag for a < 1.
pub fn lead_lag(a: f64, t_s: f64) -> Result<Zpk, ControlError> {
    let a = positive("a", a)?;
    // the zero sits at 1/(a T): a ratio beyond 1e9 either way puts it
    // out of any grid (and 1e-300 overflows it)
    if !(1e-9..=1e9).contains(&a) {
        return Err(ControlError::Parameter {
            name: "a".into(),
            value: a,
            expected: "a lead/lag ratio from 1e-9 to 1e9".into(),
        });
    }
    let t = positive("T", t_s)?;
    Zpk::new(
        vec![C64::new(-1.0 / (a * t), 0.0)],
        vec![C64::new(-1.0 / t, 0.0)],
        a,
    )
}

/// The thesis notch `(s^2 + s w0/Q + w0^2) / w0^2` (Table 5.3). It is
/// zero-only: unity at DC, a dip at `f0`, and rising as f^2 above it (see
/// docs/thesis-errata.md: two of them grow as f^4 up to the low-pass).
pub fn thesis_notch(f0_hz: f64, q: f64) -> Result<Zpk, ControlError> {
    let z = resonance_roots(f0_hz, q)?;
    let w0 = TWO_PI * f0_hz;
    Zpk::new(z.to_vec(), vec![], 1.0 / (w0 * w0))
}

/// A proper notch `(s^2 + s w0/Qz + w0^2) / (s^2 + s w0/Q + w0^2)` with
/// `Qz = Q * 10^(depth_db/20)`: unity far from `f0`, `-depth_db` at `f0`.
pub fn notch(f0_hz: f64, q: f64, depth_db: f64) -> Result<Zpk, ControlError> {
    let qz = q * 10f64.powf(positive("depth_db", depth_db)? / 20.0);
    let z = resonance_roots(f0_hz, qz)?;
    let p = resonance_roots(f0_hz, q)?;
    Zpk::new(z.to_vec(), p.to_vec(), 1.0)
}

/// A resonant gain: `+gain_db` at `f0` with width set by `q`, unity far
/// from it.
pub fn resonant_gain(f0_hz: f64, q: f64, gain_db: f64) -> Result<Zpk, ControlError> {
    let qz = q / 10f64.powf(positive("gain_db", gain_db)? / 20.0);
    let z = resonance_roots(f0_hz, qz)?;
    let p = resonance_roots(f0_hz, q)?;
    Zpk::new(z.to_vec(), p.to_vec(), 1.0)
}

/// A resonance `w0^2 / (s^2 + s w0/Q + w0^2)` (unity at DC).
pub fn resonance(f0_hz: f64, q: f64) -> Result<Zpk, ControlError> {
    let p = resonance_roots(f0_hz, q)?;
    let w0 = TWO_PI * f0_hz;
    Zpk::new(vec![], p.to_vec(), w0 * w0)
}

/// `(w / (s + w))^n`, the low-pass of thesis Table 5.3 and eq. 5.6.
pub fn lowpass_poles(f_hz: f64, n: usize) -> Result<Zpk, ControlError> {
    let w = TWO_PI * positive("f_hz", f_hz)?;
    let n = order(n)?;
    Zpk::new(vec![], vec![C64::new(-w, 0.0); n as usize], w.powi(n))
}

/// `((s + w) / w)^n`, the high-pass term of thesis eq. 5.6.
pub fn zeros_term(f_hz: f64, n: usize) -> Result<Zpk, ControlError> {
    let w = TWO_PI * positive("f_hz", f_hz)?;
    let n = order(n)?;
    Zpk::new(vec![C64::new(-w, 0.0); n as usize], vec![], w.powi(-n))
}

/// Butterworth low-pass of order `n` with its -3 dB point at `f_hz`.
pub fn butterworth_lowpass(n: usize, f_hz: f64) -> Result<Zpk, ControlError> {
    let w = TWO_PI * positive("f_hz", f_hz)?;
    let n = order(n)?;
    let poles = (0..n)
        .map(|k| {
            let th = std::f64::consts::PI * (2 * k + n + 1) as f64 / (2 * n) as f64;
            C64::new(w * th.cos(), w * th.sin())
        })
        .collect();
    Zpk::new(vec![], poles, w.powi(n))
}

/// Elliptic (Cauer) low-pass: order `n`, passband ripple `rp_db`, stopband
/// attenuation `rs_db`, passband edge `f_hz` (the same definition as
/// `scipy.signal.ellip(n, rp, rs, 2 pi f, analog=True)`).
pub fn elliptic_lowpass(n: usize, rp_db: f64, rs_db: f64, f_hz: f64) -> Result<Zpk, ControlError> {
    let w = TWO_PI * positive("f_hz", f_hz)?;
    let n = order(n)? as usize;
    let rp = positive("rp_db", rp_db)?;
    let rs = positive("rs_db", rs_db)?;
    if rs <= rp {
        return Err(ControlError::Parameter {
            name: "rs_db".into(),
            value: rs,
            expected: format!("a stopband attenuation above the passband ripple ({rp} dB)"),
        });
    }
    let (z, p, k) = super::elliptic::ellipap(n, rp, rs);
    let zs: Vec<C64> = z.iter().map(|r| r * w).collect();
    let ps: Vec<C64> = p.iter().map(|r| r * w).collect();
    let g = k * w.powi(ps.len() as i32 - zs.len() as i32);
    Zpk::new(zs, ps, g)
}

/// The de-emphasis filter of thesis eq. 5.7 generalised:
/// `(wc/(s + wc))^n ((s + wf)/wf)^n`, corner `corner_hz`, flattening at
/// `flat_hz`. Thesis values: wc = 5 rad/s (0.80 Hz), wf = 500 rad/s
/// (79.6 Hz, the text's "100 Hz" is an erratum), n = 2.
pub fn deemphasis(corner_hz: f64, flat_hz: f64, n: usize) -> Result<Zpk, ControlError> {
    Ok(lowpass_poles(corner_hz, n)?.series(&zeros_term(flat_hz, n)?))
}

/// Thesis eq. 5.7 exactly: `(5/(s+5))^2 ((500+s)/500)^2`.
pub fn thesis_deemphasis() -> Zpk {
    Zpk {
        zeros: vec![C64::new(-500.0, 0.0); 2],
        poles: vec![C64::new(-5.0, 0.0); 2],
        gain: 25.0 / 250000.0,
    }
}

/// The pre-emphasis filter, the inverse of [`thesis_deemphasis`].
pub fn thesis_preemphasis() -> Zpk {
    thesis_deemphasis().inverse().expect("nonzero gain")
}

/// Complementary split `LP + BP + HP = 1` from two low-passes `l1`, `l2`
/// (with unit DC gain): `LP = l1 l2`, `BP = (1 - l1) l2`, `HP = 1 - l2`.
/// The sum is exactly 1 for any choice; use `l1` with the lower corner.
pub fn complementary_split(l1: &Zpk, l2: &Zpk) -> Result<[Zpk; 3], ControlError> {
    let one = Zpk::gain(1.0);
    let h1 = one.parallel(&l1.scaled(-1.0))?;
    let h2 = one.parallel(&l2.scaled(-1.0))?;
    Ok([l1.series(l2), h1.series(l2), h2])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(z: &Zpk, f_hz: f64) -> C64 {
        z.eval(C64::new(0.0, TWO_PI * f_hz))
    }

    #[test]
    fn lead_has_max_phase_at_geometric_mean() {
        // Closed form: max phase asin((a-1)/(a+1)) at w = 1/(T sqrt(a)).
        let (a, t) = (5.0, 0.71);
        let l = lead_lag(a, t).unwrap();
        let w = 1.0 / (t * a.sqrt());
        let ph = l.eval(C64::new(0.0, w)).arg();
        assert!((ph - ((a - 1.0) / (a + 1.0)).asin()).abs() < 1e-13);
        assert!((l.dc_gain() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn thesis_notch_values() {
        let n = thesis_notch(0.095, 10.0).unwrap();
        assert!((n.dc_gain() - 1.0).abs() < 1e-14);
        // At f0: |i w0^2/Q| / w0^2 = 1/Q.
        assert!((at(&n, 0.095).norm() - 0.1).abs() < 1e-14);
        // The printed zeros of the thesis: -0.030 +- 0.60i.
        assert!((n.zeros[0].re + 0.030).abs() < 5e-4 && (n.zeros[0].im.abs() - 0.60).abs() < 5e-3);
        let n2 = thesis_notch(0.93, 30.0).unwrap();
        assert!(
            (n2.zeros[0].re + 0.097).abs() < 5e-4 && (n2.zeros[0].im.abs() - 5.84).abs() < 5e-3
        );
    }

    #[test]
    fn proper_notch_depth_and_resonant_gain() {
        let n = notch(10.0, 5.0, 40.0).unwrap();
        assert!((at(&n, 10.0).norm() - 0.01).abs() < 1e-14);
        assert!((at(&n, 1e5).norm() - 1.0).abs() < 1e-6);
        let r = resonant_gain(3.0, 20.0, 26.0).unwrap();
        assert!((at(&r, 3.0).norm() - 10f64.powf(26.0 / 20.0)).abs() < 1e-12);
    }

    #[test]
    fn butterworth_is_3db_at_corner_and_maximally_flat() {
        for n in 1..9 {
            let b = butterworth_lowpass(n, 7.0).unwrap();
            // |H|^2 = 1/(1 + (f/fc)^2n)
            for &f in &[0.5, 7.0, 30.0] {
                let want = 1.0 / (1.0 + (f / 7.0f64).powi(2 * n as i32)).sqrt();
                assert!((at(&b, f).norm() - want).abs() < 1e-13, "{n} {f}");
            }
        }
    }

    #[test]
    fn emphasis_pair_multiplies_to_one() {
        let de = thesis_deemphasis();
        let pe = thesis_preemphasis();
        for &f in &[0.01, 0.8, 80.0, 1e4] {
            assert!((at(&de, f) * at(&pe, f) - 1.0).norm() < 1e-14);
        }
        // 2nd-order corner at 5 rad/s: |H(i 5)| = 1/2 * |(500+5i)/500|^2.
        let v = de.eval(C64::new(0.0, 5.0)).norm();
        assert!((v - 0.5 * (1.0 + 1e-4)).abs() < 1e-12);
        // Flat level 1e-4 = (5/500)^2 at high frequency.
        assert!((at(&de, 1e6).norm() - 1e-4).abs() < 1e-9);
        let g = deemphasis(5.0 / TWO_PI, 500.0 / TWO_PI, 2).unwrap();
        assert!((at(&g, 3.0) - at(&de, 3.0)).norm() < 1e-14);
    }

    #[test]
    fn complementary_split_sums_to_one() {
        let l1 = butterworth_lowpass(2, 0.3).unwrap();
        let l2 = butterworth_lowpass(3, 5.0).unwrap();
        let [lp, bp, hp] = complementary_split(&l1, &l2).unwrap();
        for &f in &[1e-3, 0.3, 1.0, 5.0, 100.0] {
            let s = at(&lp, f) + at(&bp, f) + at(&hp, f);
            assert!((s - 1.0).norm() < 1e-10, "{f}: {s}");
        }
        // The pieces do their jobs.
        assert!(at(&lp, 1e-3).norm() > 0.99 && at(&hp, 100.0).norm() > 0.99);
    }

    #[test]
    fn bad_parameters_are_errors() {
        assert!(lead_lag(-1.0, 0.7).is_err());
        assert!(lowpass_poles(0.0, 3).is_err());
        assert!(butterworth_lowpass(0, 3.0).is_err());
        assert!(elliptic_lowpass(4, 3.0, 1.0, 10.0).is_err());
    }
}
