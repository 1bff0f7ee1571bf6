//! Small one-dimensional numerics shared by the views and the studies.

/// Golden-section search for the maximum of `f` on `[lo, hi]` (unimodal
/// there), until the bracket is at most `tol` wide: `(argmax, max)`, the
/// better of the two last interior points (no extra evaluation). For a
/// minimum, search `-f`.
pub fn golden_section_max<E>(
    f: &mut dyn FnMut(f64) -> Result<f64, E>,
    lo: f64,
    hi: f64,
    tol: f64,
) -> Result<(f64, f64), E> {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while b - a > tol {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d)?;
        }
    }
    Ok(if fc > fd { (c, fc) } else { (d, fd) })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The maximum of a parabola and of sin on [0, pi] (closed forms).
    #[test]
    fn golden_section_finds_known_maxima() {
        let (x, fx) =
            golden_section_max::<()>(&mut |x| Ok(-(x - 0.3f64).powi(2) + 2.0), -1.0, 4.0, 1e-12)
                .unwrap();
        // f is flat to rounding within about sqrt(eps) of the maximum
        assert!(
            (x - 0.3).abs() < 1e-7 && (fx - 2.0).abs() < 1e-15,
            "{x} {fx}"
        );
        let (x, fx) =
            golden_section_max::<()>(&mut |x: f64| Ok(x.sin()), 0.0, std::f64::consts::PI, 1e-12)
                .unwrap();
        assert!((x - std::f64::consts::FRAC_PI_2).abs() < 1e-7 && (fx - 1.0).abs() < 1e-14);
        let e = golden_section_max(&mut |_| Err("bad"), 0.0, 1.0, 1e-9);
        assert_eq!(e, Err("bad"));
    }
}
