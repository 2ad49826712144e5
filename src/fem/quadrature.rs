//! Gauss–Legendre rules on [0, 1].

/// Four-point rule (exact for polynomials of degree 7): (points, weights) on [0, 1].
pub const GAUSS4: ([f64; 4], [f64; 4]) = {
    const A: f64 = 0.861_136_311_594_052_6;
    const B: f64 = 0.339_981_043_584_856_3;
    const WA: f64 = 0.347_854_845_137_453_8;
    const WB: f64 = 0.652_145_154_862_546_1;
    ([0.5 * (1.0 - A), 0.5 * (1.0 - B), 0.5 * (1.0 + B), 0.5 * (1.0 + A)], [0.5 * WA, 0.5 * WB, 0.5 * WB, 0.5 * WA])
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss4_integrates_degree_seven_exactly() {
        let (p, w) = GAUSS4;
        for k in 0..=7 {
            let q: f64 = p.iter().zip(w).map(|(x, w)| w * x.powi(k)).sum();
            assert!((q - 1.0 / (k + 1) as f64).abs() < 1e-15, "degree {k}");
        }
    }
}
