//! Samples of the bench: the time one run takes, the median of runs.

use std::time::Instant;

/// The middle sample: robust to the first runs of a process, which also fault in memory.
pub(super) fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

pub(super) fn time_ms(f: impl FnOnce()) -> f64 {
    let start = Instant::now();
    f();
    start.elapsed().as_secs_f64() * 1e3
}
