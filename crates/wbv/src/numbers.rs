//! Numbers for people: one rule for printing a value of any magnitude.

/// `x` with `digits` significant digits: fixed notation from 10⁻³ to below 10⁶, scientific
/// outside (so a small FRF magnitude prints as 2.345e-5, not 0.0000), and 0 as "0".
pub fn sig(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-3..6).contains(&mag) {
        return format!("{:.*e}", digits - 1, x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::sig;

    #[test]
    fn fixed_in_the_middle_scientific_outside() {
        assert_eq!(sig(1.23456, 4), "1.235");
        assert_eq!(sig(3340.5, 4), "3340");
        assert_eq!(sig(0.033, 4), "0.03300");
        assert_eq!(sig(2.345e-5, 4), "2.345e-5");
        assert_eq!(sig(-1.5e7, 3), "-1.50e7");
        assert_eq!(sig(0.0, 4), "0");
    }
}
