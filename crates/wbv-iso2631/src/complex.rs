//! The one complex type of the crate, so every module evaluates transfer functions alike.
pub(crate) use num_complex::Complex64 as C64;

/// e^{jω} for a normalised angular frequency ω (rad/sample).
pub(crate) fn unit(omega: f64) -> C64 {
    C64::new(omega.cos(), omega.sin())
}
