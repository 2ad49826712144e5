//! Nonlinear Hertz wheel–rail contact (thesis section 2.3.1, eq. 2.27):
//! F = C_H max(delta, 0)^(3/2), delta the compression; no tension, so contact can be lost.

/// Contact force [N] for a compression `delta` [m] (negative: separation, no force).
pub fn force(hertz_constant: f64, delta: f64) -> f64 {
    if delta > 0.0 { hertz_constant * delta * delta.sqrt() } else { 0.0 }
}

/// Compression [m] under a static load `load` [N]: delta = (F / C_H)^(2/3).
pub fn static_compression(hertz_constant: f64, load: f64) -> f64 {
    (load.max(0.0) / hertz_constant).powf(2.0 / 3.0)
}

pub use crate::model::vehicle::hertz_linear_stiffness as linear_stiffness;

#[cfg(test)]
mod tests {
    use super::*;

    const C_H: f64 = 93e9;
    const Q: f64 = 17_000.0 * 9.81 / 2.0;

    /// Hertz static compression under the default wheel load (Johnson, Contact Mechanics,
    /// 1985, eq. 4.23 in the form F = C_H delta^1.5): 0.0930 mm; the force recovers the load,
    /// the stiffness matches a finite difference, and a separation gives no force.
    #[test]
    fn hertz_static_compression() {
        let d = static_compression(C_H, Q);
        assert!((d - 9.2983e-5).abs() < 1e-9, "{d}");
        assert!((force(C_H, d) - Q).abs() < 1e-6 * Q);
        let h = 1e-9;
        let fd = (force(C_H, d + h) - force(C_H, d - h)) / (2.0 * h);
        assert!((fd - linear_stiffness(C_H, Q)).abs() < 1e-6 * fd, "{fd}");
        assert!((linear_stiffness(C_H, Q) - 1.345e9).abs() < 0.005e9);
        assert_eq!(force(C_H, -1e-6), 0.0);
    }
}
