//! The global allocator of the `pitsil` binary: the system allocator, and on Linux the advice
//! that large blocks (the point arrays and the hull's faces, tens of MB) may be backed by
//! transparent huge pages. Touching such an array 4 KiB at a time costs one page fault per
//! page (about a tenth of a hull's time on a fresh process); with 2 MiB pages it costs almost
//! nothing. Without the kernel's THP support (`/sys/kernel/mm/transparent_hugepage/enabled`
//! set to `never`) the advice is ignored. The library crates allocate through whatever
//! allocator their user chose.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};

/// [`System`], advising huge pages for blocks of at least [`MIN_BLOCK`] bytes.
pub struct HugePageAlloc;

/// Huge page size on x86-64 and most aarch64 kernels.
#[cfg(target_os = "linux")]
const HUGE_PAGE: usize = 2 << 20;

/// Blocks smaller than this are left alone.
pub const MIN_BLOCK: usize = 8 << 20;

#[cfg(target_os = "linux")]
fn advise(p: *mut u8, size: usize) {
    if p.is_null() || size < MIN_BLOCK {
        return;
    }
    let start = (p as usize).next_multiple_of(HUGE_PAGE);
    let end = (p as usize + size) & !(HUGE_PAGE - 1);
    if end > start {
        // SAFETY: [start, end) lies inside the block just allocated; MADV_HUGEPAGE changes only
        // how the kernel backs those pages, never their contents. Failure is harmless.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_p: *mut u8, _size: usize) {}

// SAFETY: every method forwards to `System` with the same arguments and returns its result.
unsafe impl GlobalAlloc for HugePageAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract for `alloc` is passed on unchanged.
        let p = unsafe { System.alloc(layout) };
        advise(p, layout.size());
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        let p = unsafe { System.alloc_zeroed(layout) };
        advise(p, layout.size());
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` (through this allocator) with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: as for `dealloc`; the caller guarantees `new_size` is valid for `layout`.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        advise(p, new_size);
        p
    }
}

#[cfg(test)]
mod tests {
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
