//! The elementary functions of the derivative's hot path, from the `libm` crate (musl's
//! algorithms in Rust) rather than the platform's C library: glibc's `atan2` and `sincos`
//! save and restore the floating-point rounding mode at every call, and cost 25–40 % more
//! here (11.9 against 9.0 ns, 10.8 against 6.7 ns on this project's 2-core machine). Both
//! are within one unit in the last place of the true value, and give the same bits on every
//! platform. The frames module's output angles (a trajectory row's latitude, longitude,
//! flight-path angles, heading and Euler angles) use them too; elsewhere (start-up, the
//! orbit and guidance set-up) `std`'s functions serve.

/// The four-quadrant arc tangent of `y / x`, rad in [−π, π] (as [`f64::atan2`]).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// The sine and cosine of `angle_rad` (as [`f64::sin_cos`]).
#[inline]
pub fn sin_cos(angle_rad: f64) -> (f64, f64) {
    libm::sincos(angle_rad)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against `std` (the platform's C library): within one unit in the last place over
    /// every quadrant, the axes and signed zeros included.
    #[test]
    fn atan2_and_sin_cos_agree_with_std_to_an_ulp() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        let mut values = vec![0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 1e300, 3.0e-8, 7.5];
        for i in -400..=400 {
            values.push(f64::from(i) * 0.0173);
        }
        for &y in &values {
            for &x in &values {
                let (a, b) = (atan2(y, x), y.atan2(x));
                assert!(a == b || ulps(a, b) <= 1, "atan2({y}, {x}): {a} vs {b}");
            }
            let ((s, c), (s_std, c_std)) = (sin_cos(y), y.sin_cos());
            assert!(s == s_std || ulps(s, s_std) <= 1, "sin({y})");
            assert!(c == c_std || ulps(c, c_std) <= 1, "cos({y})");
        }
    }
}
