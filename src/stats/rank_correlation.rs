//! Spearman's rank correlation, the measure of how well learned values order states.

/// Ranks from 1, ties sharing the mean of the ranks they span.
fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut ranks = vec![0.0; values.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && values[order[end]] == values[order[start]] {
            end += 1;
        }
        let shared = (start + end + 1) as f64 / 2.0; // mean of ranks start+1 ..= end
        for &i in &order[start..end] {
            ranks[i] = shared;
        }
        start = end;
    }
    ranks
}

/// Spearman's rho of paired samples: the Pearson correlation of their ranks. `None` when there
/// are fewer than two pairs, the lengths differ, or one side is constant.
pub fn spearman(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() != b.len() || a.len() < 2 {
        return None;
    }
    let (ra, rb) = (ranks(a), ranks(b));
    let mean = (a.len() + 1) as f64 / 2.0;
    let (mut covariance, mut var_a, mut var_b) = (0.0, 0.0, 0.0);
    for (x, y) in ra.iter().zip(&rb) {
        covariance += (x - mean) * (y - mean);
        var_a += (x - mean).powi(2);
        var_b += (y - mean).powi(2);
    }
    (var_a > 0.0 && var_b > 0.0).then(|| covariance / (var_a * var_b).sqrt())
}

/// The mean of several correlations, an undefined one counted as 0: a value that cannot order
/// the states of one maze or video orders none of them.
pub fn mean_rho(rhos: impl IntoIterator<Item = Option<f64>>) -> f64 {
    let rhos: Vec<f64> = rhos.into_iter().map(|r| r.unwrap_or(0.0)).collect();
    crate::stats::statistics::mean(&rhos)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monotone_pairs_correlate_fully_and_ties_share_ranks() {
        assert_eq!(
            spearman(&[1.0, 2.0, 3.0, 4.0], &[2.0, 4.0, 6.0, 80.0]),
            Some(1.0)
        );
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]), Some(-1.0));
        assert_eq!(ranks(&[5.0, 1.0, 5.0]), vec![2.5, 1.0, 2.5]);
        // ranks [1.5, 1.5, 3] against [1, 2, 3]: 1.5 / sqrt(1.5 * 2)
        let rho = spearman(&[1.0, 1.0, 2.0], &[1.0, 2.0, 3.0]).unwrap();
        assert!((rho - 1.5 / 3.0f64.sqrt()).abs() < 1e-12, "{rho}");
    }

    #[test]
    fn an_undefined_correlation_counts_as_zero_in_the_mean() {
        assert_eq!(mean_rho([Some(1.0), None, Some(0.5), None]), 0.375);
    }

    #[test]
    fn undefined_cases_are_none() {
        assert_eq!(spearman(&[1.0], &[2.0]), None);
        assert_eq!(spearman(&[1.0, 2.0], &[1.0]), None);
        assert_eq!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
    }
}
