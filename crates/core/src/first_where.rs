//! The first element of a large slice that satisfies a test, searched on all threads: the
//! checks of every vertex (too far, not finite) that run on each build, pose and export.
//!
//! `rayon`'s `position_first` over a slice's items keeps per-item bookkeeping: checking the
//! 557k vertices of bunny-sub2 with it made up 4.5 of the 4.6 ms of the Connectivity column of
//! `cagefree bench`, which with this search (chunks, each a plain loop, then the one chunk that
//! matched) reads 0.96 ms.

use rayon::prelude::*;

/// Elements per chunk: enough for a plain loop to pay for a task, few enough to split a mesh
/// over the threads.
const CHUNK: usize = 1 << 14;

/// The index of the first element of `items` for which `test` holds.
pub fn first_where<T: Sync>(items: &[T], test: impl Fn(&T) -> bool + Sync) -> Option<usize> {
    let chunk = items
        .par_chunks(CHUNK)
        .position_first(|chunk| chunk.iter().any(&test))?;
    let start = chunk * CHUNK;
    items[start..]
        .iter()
        .position(test)
        .map(|offset| start + offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_first_match_in_any_chunk_or_none() {
        let len = 3 * CHUNK + 5;
        let items: Vec<usize> = (0..len).collect();
        for first in [0, 1, CHUNK - 1, CHUNK, 2 * CHUNK + 7, len - 1] {
            assert_eq!(first_where(&items, |&i| i >= first), Some(first));
            assert_eq!(
                first_where(&items, |&i| i == first || i == len - 1),
                Some(first)
            );
        }
        assert_eq!(first_where(&items, |&i| i >= len), None);
        assert_eq!(first_where(&[] as &[usize], |_| true), None);
    }
}
