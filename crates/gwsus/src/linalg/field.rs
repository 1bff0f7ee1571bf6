//! The scalar field of the exact dynamic stiffness: real (loss-free, for
//! mode counting) or complex (loss and thermal noise), with a square root
//! and modulus tuned for the beam basis ([`crate::element::beam`]).

use num_complex::Complex64;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// Real or complex scalars for the dynamic stiffness.
pub trait Field:
    Copy
    + std::fmt::Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + Send
    + Sync
{
    /// A real value.
    fn re(x: f64) -> Self;
    /// Zero.
    fn zero() -> Self {
        Self::re(0.0)
    }
    /// One.
    fn one() -> Self {
        Self::re(1.0)
    }
    /// Principal square root.
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine and sine together (complex: one `sin_cos` of the real part
    /// and one `exp_m1` of the imaginary part instead of two of each).
    fn cos_sin(self) -> (Self, Self) {
        (self.cos(), self.sin())
    }
    /// Modulus.
    fn modulus(self) -> f64;
    /// Real part.
    fn real(self) -> f64;
    /// Imaginary part (zero for reals).
    fn imag(self) -> f64;
    /// Product with a real.
    fn scale(self, s: f64) -> Self;
    /// `re + i im`; real fields drop `im` (they are only used loss-free).
    fn complex(re: f64, im: f64) -> Self;
    /// Whether finite.
    fn finite(self) -> bool;
}

impl Field for f64 {
    #[inline]
    fn re(x: f64) -> Self {
        x
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos_sin(self) -> (Self, Self) {
        let (s, c) = self.sin_cos();
        (c, s)
    }
    #[inline]
    fn modulus(self) -> f64 {
        self.abs()
    }
    #[inline]
    fn real(self) -> f64 {
        self
    }
    #[inline]
    fn imag(self) -> f64 {
        0.0
    }
    #[inline]
    fn scale(self, s: f64) -> Self {
        self * s
    }
    #[inline]
    fn complex(re: f64, _im: f64) -> Self {
        re
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl Field for Complex64 {
    #[inline]
    fn re(x: f64) -> Self {
        Complex64::new(x, 0.0)
    }
    #[inline]
    fn sqrt(self) -> Self {
        complex_sqrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        Complex64::exp(self)
    }
    #[inline]
    fn cos(self) -> Self {
        Complex64::cos(self)
    }
    #[inline]
    fn sin(self) -> Self {
        Complex64::sin(self)
    }
    #[inline]
    fn cos_sin(self) -> (Self, Self) {
        // cos(a + ib) = cos a cosh b - i sin a sinh b,
        // sin(a + ib) = sin a cosh b + i cos a sinh b, with cosh and sinh
        // from one e^b - 1 (no cancellation in sinh for small b)
        let (sa, ca) = self.re.sin_cos();
        let b = self.im;
        let (ch, sh) = if b == 0.0 {
            (1.0, b)
        } else {
            let em = b.exp_m1();
            let inv = 1.0 / (1.0 + em);
            (0.5 * (1.0 + em + inv), 0.5 * em * (1.0 + inv))
        };
        (
            Complex64::new(ca * ch, -(sa * sh)),
            Complex64::new(sa * ch, ca * sh),
        )
    }
    #[inline]
    fn modulus(self) -> f64 {
        complex_abs(self)
    }
    #[inline]
    fn real(self) -> f64 {
        self.re
    }
    #[inline]
    fn imag(self) -> f64 {
        self.im
    }
    #[inline]
    fn scale(self, s: f64) -> Self {
        self * s
    }
    #[inline]
    fn complex(re: f64, im: f64) -> Self {
        Complex64::new(re, im)
    }
    #[inline]
    fn finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

/// |z| as sqrt(re^2 + im^2) where the square of the larger component can
/// neither overflow nor become subnormal (1e-150 < max < 1e150; a smaller
/// component that underflows does not change the sum), else by `hypot`.
/// Cheaper than `hypot` and within an ulp or two of it; NaN propagates.
#[inline]
pub(crate) fn complex_abs(z: Complex64) -> f64 {
    let (a, b) = (z.re.abs(), z.im.abs());
    let m = a.max(b);
    if m > 1e-150 && m < 1e150 {
        (a * a + b * b).sqrt()
    } else {
        z.re.hypot(z.im)
    }
}

/// Principal square root by the algebraic formula
/// sqrt(z) = sqrt((|z| + a) / 2) + i b / (2 sqrt((|z| + a) / 2)) (a >= 0;
/// the mirrored form for a < 0, so that nothing cancels), instead of the
/// polar form (atan2, hypot, sin, cos). Same branch cut as
/// [`Complex64::sqrt`] (the negative real axis, sign of the imaginary part
/// from the sign of `im`); non-finite input goes to [`Complex64::sqrt`].
#[inline]
pub(crate) fn complex_sqrt(z: Complex64) -> Complex64 {
    let (a, b) = (z.re, z.im);
    if !(a.is_finite() && b.is_finite()) {
        return z.sqrt();
    }
    if b == 0.0 {
        return if a >= 0.0 {
            Complex64::new(a.sqrt(), b)
        } else {
            Complex64::new(0.0, (-a).sqrt().copysign(b))
        };
    }
    let r = complex_abs(z);
    if a >= 0.0 {
        let t = (0.5 * (r + a)).sqrt();
        Complex64::new(t, b / (2.0 * t))
    } else {
        let t = (0.5 * (r - a)).sqrt();
        Complex64::new(b.abs() / (2.0 * t), t.copysign(b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn algebraic_complex_sqrt_and_abs_match_num_complex() {
        let vals = [
            0.0, 1e-300, 1e-160, 1e-20, 0.3, 1.0, 7.5, 1e20, 1e160, 1e300,
        ];
        for &x in &vals {
            for &y in &vals {
                for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                    let z = Complex64::new(sx * x, sy * y);
                    let (got, want) = (complex_sqrt(z), z.sqrt());
                    let scale = want.norm().max(f64::MIN_POSITIVE);
                    assert!(
                        (got - want).norm() <= 4.0 * f64::EPSILON * scale,
                        "{z}: {got} {want}"
                    );
                    let (ga, wa) = (complex_abs(z), z.norm());
                    assert!((ga - wa).abs() <= 2.0 * f64::EPSILON * wa, "{z}: {ga} {wa}");
                }
            }
        }
        // branch cut: the sign of a zero imaginary part picks the side
        let s = complex_sqrt(Complex64::new(-4.0, -0.0));
        assert_eq!((s.re, s.im), (0.0, -2.0));
        assert!(complex_sqrt(Complex64::new(f64::NAN, 1.0)).re.is_nan());
    }
}
