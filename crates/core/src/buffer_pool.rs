//! Large buffers that are cheap to write the first time: reused from a pool ([`BufferPool`]),
//! backed by transparent huge pages where the kernel offers them (Linux with
//! `transparent_hugepage` set to `madvise` or `always`), and first touched by the thread that
//! then works on them.
//!
//! The coordinates of a big mesh are ~100 MB written once, right after allocation: with 4 KiB
//! pages that is ~25,000 page faults, which can cost more than computing the weights
//! (`cagefree bench` reports the first build apart, `gbc_first_ms` against `gbc_ms`, and
//! `build` in benches/kernels.rs times builds that reuse their memory). With 2 MiB pages it is ~50, but the
//! kernel still clears each page when it is first touched, so the buffers are filled in parallel,
//! and the biggest one chunk by chunk by the thread that then computes into it.
//!
//! A rebuild skips those faults where it can reuse the buffers of coordinates dropped before
//! ([`BufferPool`]). On a VM whose host takes freed memory back, a fault also costs the host's work:
//! building bunny-sub2 again and again as the bench does, several builds of a process faulted
//! and took longer than the others; with a pool only the first one does.

use rayon::prelude::*;
use std::sync::Mutex;

/// The largest buffer of one type that its owner has dropped, kept for the next buffer of that
/// type and about that size: a rebuild of a mesh's coordinates then writes memory the process
/// has already touched. At most one buffer is kept, until one replaces it or the process ends.
#[derive(Debug)]
pub struct BufferPool<T>(Mutex<Vec<T>>);

impl<T> Default for BufferPool<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T> BufferPool<T> {
    /// An empty pool (`const`, so that a pool can also be a `static`).
    pub const fn new() -> Self {
        Self(Mutex::new(Vec::new()))
    }

    /// An empty buffer for `len` elements: the kept one if it holds `len` and at most a quarter
    /// more (so a small mesh never holds a big mesh's memory), a new one otherwise.
    fn take(&self, len: usize) -> Vec<T> {
        if let Ok(mut kept) = self.0.lock()
            && (len..=len + len / 4).contains(&kept.capacity())
        {
            return std::mem::take(&mut *kept);
        }
        Vec::with_capacity(len)
    }

    /// Keeps `v`'s memory, emptied, if it is larger than what is kept.
    pub fn keep(&self, mut v: Vec<T>) {
        if let Ok(mut kept) = self.0.lock()
            && v.capacity() > kept.capacity()
        {
            v.clear();
            *kept = v;
        }
    }
}

/// Huge page size on x86-64 and most aarch64 kernels; only used to round the advised range.
#[cfg(target_os = "linux")]
const HUGE_PAGE_BYTES: usize = 2 << 20;

/// `vec![value; len]`, asking the kernel for huge pages before the first write touches it.
pub fn filled_vec<T: Clone + Send + Sync>(len: usize, value: T) -> Vec<T> {
    filled_vec_from(&BufferPool::default(), len, value)
}

/// [`filled_vec`] in the memory `pool` keeps, where it fits.
pub fn filled_vec_from<T: Clone + Send + Sync>(
    pool: &BufferPool<T>,
    len: usize,
    value: T,
) -> Vec<T> {
    let mut v = pool.take(len);
    advise_huge_pages(&v);
    v.par_extend(rayon::iter::repeat_n(value, len));
    v
}

/// `vec![value; len]`, in the memory `pool` keeps where it fits, whose chunks of `chunk_len` are
/// filled and handed to `work` with one item of `items` each (and per-thread state from `init`),
/// in parallel. A chunk is written first by the thread that then works on it, right before, so
/// it is in that core's cache: with a separate fill, building the coordinates of bunny-sub2 took
/// about a tenth longer (measured: `build` in benches/kernels.rs).
pub fn filled_chunks<T, I, S>(
    pool: &BufferPool<T>,
    len: usize,
    chunk_len: usize,
    value: T,
    items: I,
    init: impl Fn() -> S + Sync + Send,
    work: impl Fn(&mut S, &mut [T], I::Item) + Sync + Send,
) -> Vec<T>
where
    T: Copy + Send + Sync,
    I: IndexedParallelIterator,
{
    let mut v = pool.take(len);
    advise_huge_pages(&v);
    let chunks = v.spare_capacity_mut()[..len].par_chunks_mut(chunk_len);
    // A shorter `items` would leave chunks uninitialised.
    assert_eq!(chunks.len(), items.len(), "one item per chunk");
    chunks
        .zip(items)
        .for_each_init(init, |state, (chunk, item)| {
            for slot in chunk.iter_mut() {
                slot.write(value);
            }
            // SAFETY: every element of `chunk` was just initialised, and `MaybeUninit<T>` has
            // the layout of `T`.
            let chunk = unsafe { &mut *(std::ptr::from_mut(chunk) as *mut [T]) };
            work(state, chunk, item);
        });
    // SAFETY: the chunks cover the first `len` elements and each one was initialised.
    unsafe { v.set_len(len) };
    v
}

/// Advises the whole huge pages inside `v`'s allocation; harmless where refused.
#[cfg(target_os = "linux")]
fn advise_huge_pages<T>(v: &Vec<T>) {
    let start = v.as_ptr() as usize;
    let end = start + v.capacity() * size_of::<T>();
    let first = start.next_multiple_of(HUGE_PAGE_BYTES);
    let last = end / HUGE_PAGE_BYTES * HUGE_PAGE_BYTES;
    if last > first {
        // SAFETY: the range lies inside an allocation this function borrows, and
        // MADV_HUGEPAGE changes how pages are backed, never their contents.
        unsafe {
            libc::madvise(
                first as *mut libc::c_void,
                last - first,
                libc::MADV_HUGEPAGE,
            );
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge_pages<T>(_: &Vec<T>) {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filled_chunks_are_filled_and_worked_on_in_order() {
        for len in [0usize, 1, 5, (1 << 20) + 3] {
            let chunk_len = 1000;
            let items = (0..len.div_ceil(chunk_len)).into_par_iter();
            let v = filled_chunks(
                &BufferPool::default(),
                len,
                chunk_len,
                7u32,
                items,
                || (),
                |(), chunk, i| {
                    assert!(chunk.iter().all(|&x| x == 7));
                    chunk[0] = i as u32;
                },
            );
            assert_eq!(v.len(), len);
            for (i, chunk) in v.chunks(chunk_len).enumerate() {
                assert_eq!(chunk[0], i as u32);
                assert!(chunk[1..].iter().all(|&x| x == 7));
            }
        }
    }

    #[test]
    #[should_panic(expected = "one item per chunk")]
    fn filled_chunks_need_an_item_per_chunk() {
        filled_chunks(
            &BufferPool::default(),
            10,
            3,
            0u8,
            (0..3).into_par_iter(),
            || (),
            |(), _, _| {},
        );
    }

    #[test]
    fn a_pooled_buffer_is_reused_refilled_and_never_for_a_much_smaller_buffer() {
        let pool = BufferPool::default();
        pool.keep(vec![9u32; 1000]);
        let reused = filled_vec_from(&pool, 900, 7u32);
        assert!(reused.capacity() == 1000 && reused.iter().all(|&x| x == 7));
        let address = reused.as_ptr();
        pool.keep(reused);
        pool.keep(vec![5; 10]);
        let too_small = filled_vec_from(&pool, 500, 7u32);
        assert_eq!(too_small.capacity(), 500);
        let items = (0..3).into_par_iter();
        let chunked = filled_chunks(&pool, 950, 400, 3u32, items, || (), |(), _, _| {});
        assert_eq!(chunked.as_ptr(), address);
        assert!(chunked.len() == 950 && chunked.iter().all(|&x| x == 3));
    }

    #[test]
    fn filled_vec_is_filled() {
        for len in [0, 1, 5, (4 << 20) + 3] {
            let v = filled_vec(len, 7u32);
            assert_eq!(v.len(), len);
            assert!(v.iter().all(|&x| x == 7));
        }
    }
}
