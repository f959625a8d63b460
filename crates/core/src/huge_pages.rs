//! Large buffers backed by transparent huge pages where the kernel offers them (Linux with
//! `transparent_hugepage` set to `madvise` or `always`).
//!
//! The coordinates of a big mesh are ~100 MB written once, right after allocation: with 4 KiB
//! pages that is ~25,000 page faults, which cost more than computing the weights (measured on
//! bunny-sub2: ~50 ms of faults against ~45 ms of kernel). With 2 MiB pages it is ~50, but the
//! kernel still clears each page when it is first touched, so the buffers are filled in parallel,
//! and the biggest one chunk by chunk by the thread that then computes into it.

use rayon::prelude::*;

/// Huge page size on x86-64 and most aarch64 kernels; only used to round the advised range.
#[cfg(target_os = "linux")]
const HUGE_PAGE_BYTES: usize = 2 << 20;

/// `vec![value; len]`, asking the kernel for huge pages before the first write touches it.
pub fn filled_vec<T: Clone + Send + Sync>(len: usize, value: T) -> Vec<T> {
    let mut v = Vec::with_capacity(len);
    advise_huge_pages(&v);
    v.par_extend(rayon::iter::repeat_n(value, len));
    v
}

/// `vec![value; len]` whose chunks of `chunk_len` are filled and handed to `work` with one item
/// of `items` each (and per-thread state from `init`), in parallel. A chunk is written first by
/// the thread that then works on it, right before, so it is in that core's cache: with a separate
/// fill, building the coordinates of bunny-sub2 took about a tenth longer (measured).
pub fn filled_chunks<T, I, S>(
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
    let mut v = Vec::with_capacity(len);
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
        filled_chunks(10, 3, 0u8, (0..3).into_par_iter(), || (), |(), _, _| {});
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
