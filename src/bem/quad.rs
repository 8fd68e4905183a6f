//! Quadrature rules on [0, 1] for the panel integrals: Gauss–Legendre (4 and 8 points) and the
//! 8-point Gauss rule for the weight −ln x (∫₀¹ −ln x f(x) dx), exact for polynomials of degree 15.
//!
//! Nodes and weights were generated here by the Chebyshev (moment) algorithm and Golub–Welsch in
//! 60-digit arithmetic (mpmath) from the moments ∫₀¹ xᵏ dx = 1/(k+1) and ∫₀¹ −ln x · xᵏ dx = 1/(k+1)²;
//! they agree with the tables of Stroud & Secrest (1966) for the log weight.

/// 2-point Gauss–Legendre rule on [0, 1]: (node, weight) (nodes ½ ∓ 1/(2√3)).
pub const GL2: [(f64, f64); 2] = [(0.211_324_865_405_187_13, 0.5), (0.788_675_134_594_812_9, 0.5)];

/// 3-point Gauss–Legendre rule on [0, 1]: (node, weight) (nodes ½ ∓ √0.15, ½; weights 5/18, 8/18).
pub const GL3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_31, 0.277_777_777_777_777_8),
    (0.5, 0.444_444_444_444_444_4),
    (0.887_298_334_620_741_7, 0.277_777_777_777_777_8),
];

/// 4-point Gauss–Legendre rule on [0, 1]: (node, weight).
pub const GL4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
    (0.330_009_478_207_571_87, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
];

/// 8-point Gauss–Legendre rule on [0, 1]: (node, weight).
pub const GL8: [(f64, f64); 8] = [
    (0.019_855_071_751_231_884, 0.050_614_268_145_188_13),
    (0.101_666_761_293_186_63, 0.111_190_517_226_687_24),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_64),
    (0.408_282_678_752_175_1, 0.181_341_891_689_181),
    (0.591_717_321_247_825, 0.181_341_891_689_181),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
];

/// 8-point Gauss rule for ∫₀¹ −ln(x) f(x) dx: (node, weight).
pub const GLOG8: [(f64, f64); 8] = [
    (0.013_320_244_160_892_465, 0.164_416_604_728_002_9),
    (0.079_750_429_013_894_94, 0.237_525_610_023_306),
    (0.197_871_029_326_188_05, 0.226_841_984_431_919_13),
    (0.354_153_994_351_909_4, 0.175_754_079_006_070_24),
    (0.529_458_575_234_917_3, 0.112_924_030_246_759_05),
    (0.701_814_529_939_1, 0.057_872_210_717_782_07),
    (0.849_379_320_441_106_7, 0.020_979_073_742_132_978),
    (0.953_326_450_056_359_8, 0.003_686_407_104_027_619),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_integrate_polynomials_exactly() {
        for k in 0..16 {
            let gl: f64 = GL8.iter().map(|&(x, w)| w * libm::pow(x, k as f64)).sum();
            assert!((gl - 1.0 / (k as f64 + 1.0)).abs() < 1e-14, "GL8 k={k}");
            let lg: f64 = GLOG8.iter().map(|&(x, w)| w * libm::pow(x, k as f64)).sum();
            assert!(
                (lg - 1.0 / ((k as f64 + 1.0) * (k as f64 + 1.0))).abs() < 1e-14,
                "log k={k}"
            );
        }
        for k in 0..4 {
            let gl: f64 = GL2.iter().map(|&(x, w)| w * libm::pow(x, k as f64)).sum();
            assert!((gl - 1.0 / (k as f64 + 1.0)).abs() < 1e-14, "GL2 k={k}");
        }
        for k in 0..6 {
            let gl: f64 = GL3.iter().map(|&(x, w)| w * libm::pow(x, k as f64)).sum();
            assert!((gl - 1.0 / (k as f64 + 1.0)).abs() < 1e-14, "GL3 k={k}");
        }
        for k in 0..8 {
            let gl: f64 = GL4.iter().map(|&(x, w)| w * libm::pow(x, k as f64)).sum();
            assert!((gl - 1.0 / (k as f64 + 1.0)).abs() < 1e-14, "GL4 k={k}");
        }
    }
}
