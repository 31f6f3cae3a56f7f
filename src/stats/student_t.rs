//! Student's t distribution: the quantile that makes an interval over a handful of seeds 95%.
//!
//! A normal quantile (1.96) or a percentile bootstrap treats the seeds' sample variance as the
//! true one; at 5 seeds that misses the true mean about one time in six. The t quantile with the
//! right degrees of freedom (2.776 at 4) widens the interval by exactly the uncertainty of the
//! variance estimate when the values are normal.

/// The natural log of the gamma function (Lanczos' approximation, g = 7, 9 terms: about 15
/// significant digits for positive arguments).
fn ln_gamma(x: f64) -> f64 {
    const COEFFICIENTS: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 - x) = π / sin(πx).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let series = COEFFICIENTS[1..]
        .iter()
        .enumerate()
        .fold(COEFFICIENTS[0], |sum, (i, c)| {
            sum + c / (x + i as f64 + 1.0)
        });
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + series.ln()
}

/// The continued fraction of the incomplete beta function (modified Lentz), which converges
/// fast for `x < (a + 1) / (a + b + 2)`.
fn beta_continued_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - (a + b) * x / (a + 1.0);
    d = 1.0 / if d.abs() < TINY { TINY } else { d };
    let mut fraction = d;
    for m in 1..300 {
        let m = m as f64;
        for numerator in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + numerator * d;
            d = 1.0 / if d.abs() < TINY { TINY } else { d };
            c = 1.0 + numerator / c;
            c = if c.abs() < TINY { TINY } else { c };
            fraction *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    fraction
}

/// The regularized incomplete beta function I_x(a, b).
fn regularized_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_continued_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b
    }
}

/// P(T <= t) for Student's t with `df` degrees of freedom (any positive real, as Welch's
/// approximation gives).
pub fn t_cdf(t: f64, df: f64) -> f64 {
    let tail = 0.5 * regularized_beta(df / 2.0, 0.5, df / (df + t * t));
    if t >= 0.0 { 1.0 - tail } else { tail }
}

/// The t value below which a share `p` (in 0.5..1) of Student's t with `df` degrees of freedom
/// lies: 2.776 for p = 0.975 at df = 4. Bisection on the CDF, to 1e-12.
pub fn t_quantile(p: f64, df: f64) -> f64 {
    assert!(
        (0.5..1.0).contains(&p) && df > 0.0,
        "t_quantile needs p in [0.5, 1) and df > 0, got p = {p}, df = {df}"
    );
    let (mut low, mut high) = (0.0, 1.0);
    while t_cdf(high, df) < p {
        high *= 2.0;
    }
    while high - low > 1e-12 * high.max(1.0) {
        let mid = 0.5 * (low + high);
        if t_cdf(mid, df) < p {
            low = mid;
        } else {
            high = mid;
        }
    }
    0.5 * (low + high)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_the_published_table() {
        // Two-sided 95% critical values of Student's t.
        for (df, table) in [
            (1.0, 12.706_204_736),
            (2.0, 4.302_652_730),
            (4.0, 2.776_445_105),
            (9.0, 2.262_157_163),
            (30.0, 2.042_272_456),
            (1e6, 1.959_966),
        ] {
            let q = t_quantile(0.975, df);
            assert!((q - table).abs() < 1e-6 * table, "df {df}: {q} vs {table}");
        }
        // A fractional df, as Welch's approximation gives, lies between its neighbours.
        let q = t_quantile(0.975, 4.5);
        assert!(t_quantile(0.975, 5.0) < q && q < t_quantile(0.975, 4.0));
    }

    #[test]
    fn the_cdf_is_symmetric_and_centred() {
        assert!((t_cdf(0.0, 3.0) - 0.5).abs() < 1e-15);
        for t in [0.3, 1.0, 2.5, 7.0] {
            assert!((t_cdf(t, 6.0) + t_cdf(-t, 6.0) - 1.0).abs() < 1e-12);
        }
        // df = 1 is the Cauchy distribution: P(T <= 1) = 3/4.
        assert!((t_cdf(1.0, 1.0) - 0.75).abs() < 1e-12);
    }
}
