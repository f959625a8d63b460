//! Large buffers backed by transparent huge pages where the kernel offers them (Linux with
//! `transparent_hugepage` set to `madvise` or `always`).
//!
//! The coordinates of a big mesh are ~100 MB written once, right after allocation: with 4 KiB
//! pages that is ~25,000 page faults, which cost more than computing the weights (measured on
//! bunny-sub2: ~50 ms of faults against ~45 ms of kernel). With 2 MiB pages it is ~50.

/// Huge page size on x86-64 and most aarch64 kernels; only used to round the advised range.
#[cfg(target_os = "linux")]
const HUGE_PAGE_BYTES: usize = 2 << 20;

/// `vec![value; len]`, asking the kernel for huge pages before the first write touches it.
pub fn filled_vec<T: Clone>(len: usize, value: T) -> Vec<T> {
    let mut v = Vec::with_capacity(len);
    advise_huge_pages(&v);
    v.resize(len, value);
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
    fn filled_vec_is_filled() {
        for len in [0, 1, 5, (4 << 20) + 3] {
            let v = filled_vec(len, 7u32);
            assert_eq!(v.len(), len);
            assert!(v.iter().all(|&x| x == 7));
        }
    }
}
