//! The statistics the benchmarks print: medians and percentiles of timings, in milliseconds.

use std::time::Duration;

/// The value at quantile `q` (0: fastest, 0.5: median, 1: slowest) of timings sorted in place,
/// the nearest rank; zero for none.
pub fn percentile(times: &mut [Duration], q: f64) -> Duration {
    if times.is_empty() {
        return Duration::ZERO;
    }
    times.sort_unstable();
    times[((times.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize]
}

/// The median of timings (the upper one of an even count); zero for none.
pub fn median(times: impl IntoIterator<Item = Duration>) -> Duration {
    let mut times: Vec<Duration> = times.into_iter().collect();
    if times.is_empty() {
        return Duration::ZERO;
    }
    times.sort_unstable();
    times[times.len() / 2]
}

/// A duration in milliseconds.
pub fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_and_percentiles_of_timings() {
        let ms3 = |v: u64| Duration::from_millis(v);
        assert_eq!(median([ms3(5), ms3(1), ms3(3)]), ms3(3));
        assert_eq!(median([ms3(4), ms3(1), ms3(3), ms3(2)]), ms3(3));
        assert_eq!(median([]), Duration::ZERO);
        let mut times: Vec<Duration> = (1..=11).rev().map(ms3).collect();
        assert_eq!(
            (percentile(&mut times, 0.0), percentile(&mut times, 0.9), percentile(&mut times, 1.0)),
            (ms3(1), ms3(10), ms3(11))
        );
        assert_eq!(ms(ms3(1500)), 1500.0);
    }
}
