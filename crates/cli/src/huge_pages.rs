//! The global allocator of the `pitsil` binary: the system allocator, and on Linux the advice
//! that large blocks (the point arrays, the sort buffers and the hull's faces, MB to GB) may be
//! backed by transparent huge pages. Touching such an array 4 KiB at a time costs one page fault per
//! page (about a tenth of a hull's time on a fresh process); with 2 MiB pages it costs almost
//! nothing. Without the kernel's THP support (`/sys/kernel/mm/transparent_hugepage/enabled`
//! set to `never`) the advice is ignored. The library crates allocate through whatever
//! allocator their user chose.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};

/// [`System`], with blocks of at least [`MIN_BLOCK`] bytes aligned to and rounded up to whole
/// huge pages and advised as such: every page of such a block then faults in 2 MiB at a time
/// (a 4 MiB sort buffer takes 2 faults instead of 1,024).
pub struct HugePageAlloc;

/// Huge page size on x86-64 and most aarch64 kernels.
const HUGE_PAGE: usize = 2 << 20;

/// Blocks smaller than this are left alone.
pub const MIN_BLOCK: usize = 2 << 20;

/// The layout a block of `layout` really gets: whole huge pages for large blocks (on Linux).
fn backing(layout: Layout) -> Layout {
    if cfg!(target_os = "linux") && layout.size() >= MIN_BLOCK {
        let size = layout.size().next_multiple_of(HUGE_PAGE);
        Layout::from_size_align(size, layout.align().max(HUGE_PAGE)).unwrap_or(layout)
    } else {
        layout
    }
}

#[cfg(target_os = "linux")]
fn advise(p: *mut u8, layout: Layout) {
    if p.is_null() || layout.size() < MIN_BLOCK || layout.align() < HUGE_PAGE {
        return;
    }
    // SAFETY: the block [p, p + size) was just allocated with this layout; MADV_HUGEPAGE changes
    // only how the kernel backs those pages, never their contents. Failure is harmless.
    unsafe {
        libc::madvise(p as *mut libc::c_void, layout.size(), libc::MADV_HUGEPAGE);
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_p: *mut u8, _layout: Layout) {}

// SAFETY: every block is allocated by `System` with `backing(layout)`, which is at least as
// large and as aligned as `layout`, and returned to it with the same `backing(layout)`.
unsafe impl GlobalAlloc for HugePageAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let real = backing(layout);
        // SAFETY: `real` has a nonzero size (at least `layout`'s, which the caller guarantees).
        let p = unsafe { System.alloc(real) };
        advise(p, real);
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let real = backing(layout);
        // SAFETY: as for `alloc`.
        let p = unsafe { System.alloc_zeroed(real) };
        advise(p, real);
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with `backing(layout)` (see `alloc` and `realloc`).
        unsafe { System.dealloc(ptr, backing(layout)) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let old = backing(layout);
        // SAFETY: the caller guarantees `new_size`, rounded up to `layout.align()`, fits isize.
        let new_layout = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        let new = backing(new_layout);
        if old == layout && new == new_layout {
            // SAFETY: both blocks are plain `System` blocks: the caller's contract passes on.
            return unsafe { System.realloc(ptr, layout, new_size) };
        }
        if new == old {
            // The same whole pages hold the new size.
            return ptr;
        }
        // SAFETY: `new` has a nonzero size; the copy stays inside both blocks; `ptr` is freed
        // with the layout it was allocated with.
        unsafe {
            let p = System.alloc(new);
            if !p.is_null() {
                advise(p, new);
                std::ptr::copy_nonoverlapping(ptr, p, layout.size().min(new_size));
                System.dealloc(ptr, old);
            }
            p
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn blocks_move_between_small_and_huge_pages() {
        use super::{HugePageAlloc, HUGE_PAGE, MIN_BLOCK};
        use std::alloc::{GlobalAlloc, Layout};
        let a = HugePageAlloc;
        let byte = |i: usize| (i % 251) as u8;
        // SAFETY: every layout is nonzero and 8-aligned; every block is written only inside its
        // current size and freed once with its current layout.
        unsafe {
            let mut size = 1000;
            let mut p = a.alloc(Layout::from_size_align(size, 8).unwrap());
            assert!(!p.is_null());
            for i in 0..size {
                *p.add(i) = byte(i);
            }
            for new_size in [
                3 * HUGE_PAGE + 5,
                3 * HUGE_PAGE + 100,
                5 * HUGE_PAGE,
                HUGE_PAGE + 1,
                64,
            ] {
                p = a.realloc(p, Layout::from_size_align(size, 8).unwrap(), new_size);
                assert!(!p.is_null());
                if new_size >= MIN_BLOCK && cfg!(target_os = "linux") {
                    assert_eq!(p as usize % HUGE_PAGE, 0);
                }
                // What was there is still there; the rest is written for the next step.
                for i in 0..size.min(new_size) {
                    assert_eq!(*p.add(i), byte(i), "byte {i} after growing to {new_size}");
                }
                for i in size.min(new_size)..new_size {
                    *p.add(i) = byte(i);
                }
                size = new_size;
            }
            a.dealloc(p, Layout::from_size_align(size, 8).unwrap());
        }
    }

    #[test]
    fn large_and_small_blocks_work() {
        let mut big = vec![0u64; (super::MIN_BLOCK / 8) * 2];
        big[12345] = 7;
        big.resize(big.len() * 2, 1);
        assert_eq!(big[12345], 7);
        assert_eq!(*big.last().unwrap(), 1);
        let small: Vec<u8> = (0..100).collect();
        assert_eq!(small[99], 99);
    }
}
