//! The first element of a large slice that satisfies a test: the checks of every vertex (too
//! far, not finite) that run on each build, pose and export.
//!
//! `rayon`'s `position_first` over a slice's items keeps per-item bookkeeping: checking the
//! 557k vertices of bunny-sub2 with it made up most of the Connectivity column of `cagefree
//! bench`. A plain loop costs next to nothing per vertex and waking the thread pool costs as
//! much as a few hundred thousand of them, so shorter slices are searched on one thread and
//! longer ones in chunks (each a plain loop), then in the one chunk that matched.

use rayon::prelude::*;

/// Slices up to this long are searched on one thread.
const SEQUENTIAL_LEN: usize = 1 << 17;

/// Elements per chunk of a longer slice: enough for a plain loop to pay for a task, few enough
/// to share the slice out evenly over the threads.
const CHUNK: usize = 1 << 14;

/// The index of the first element of `items` for which `test` holds.
pub fn first_where<T: Sync>(items: &[T], test: impl Fn(&T) -> bool + Sync) -> Option<usize> {
    if items.len() <= SEQUENTIAL_LEN {
        return items.iter().position(test);
    }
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
        let len = SEQUENTIAL_LEN + 3 * CHUNK + 5;
        let items: Vec<usize> = (0..len).collect();
        for first in [0, 1, CHUNK - 1, CHUNK, SEQUENTIAL_LEN + 7, len - 1] {
            assert_eq!(first_where(&items, |&i| i >= first), Some(first));
            assert_eq!(
                first_where(&items, |&i| i == first || i == len - 1),
                Some(first)
            );
        }
        assert_eq!(first_where(&items, |&i| i >= len), None);
        let short = &items[..10];
        assert_eq!(first_where(short, |&i| i >= 3), Some(3));
        assert_eq!(first_where(short, |&i| i >= 10), None);
        assert_eq!(first_where(&[] as &[usize], |_| true), None);
    }
}
