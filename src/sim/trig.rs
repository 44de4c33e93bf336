//! `sin` and `cos` of one angle in one call — the attitude's Euler angles (SPEC eq. 2.4) and the
//! reference trajectory (SPEC eqs. 5.1–5.3) take both of the same angle in every RK4 stage.
//!
//! Natively this is `f64::sin_cos`, i.e. the platform's `sin` and `cos`. In wasm, where `std`'s
//! `sin` and `cos` are two separate calls into wasi-libc's musl code, it is the `libm` crate's
//! `sincos`: a port of musl's own `sincos`, which reduces the argument once and evaluates the same
//! kernels (`__sin`, `__cos`), so it returns the same two doubles as the two calls — checked by
//! running every shipped scenario under node's WASI before and after — in about half the time.

/// `(sin x, cos x)`.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(target_arch = "wasm32")]
    {
        libm::sincos(x)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        x.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    /// The same doubles as `sin` and `cos` called apart, across the reduction ranges (|x| < π/4,
    /// the multiples of π/2 up to large arguments). Natively trivially; compiled for
    /// wasm32-wasip1 (`cargo test --target wasm32-wasip1`) it checks libm against wasi-libc.
    #[test]
    fn equals_sin_and_cos_called_apart() {
        let mut x = -1.0e3_f64;
        while x < 1.0e3 {
            let (s, c) = sin_cos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (x.sin().to_bits(), x.cos().to_bits()),
                "x = {x}"
            );
            x += 0.012_345_678_9;
        }
        for x in [0.0, -0.0, 1e-300, 0.785, 0.786, 2.356, 1e6, 1e22] {
            let (s, c) = sin_cos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (x.sin().to_bits(), x.cos().to_bits()),
                "x = {x}"
            );
        }
    }
}
