//! A counting global allocator: the heap a run holds at its peak, exactly and without the
//! noise of the resident set size (which also counts the binary, the libraries and freed
//! memory the allocator keeps).
//!
//! The `mixdem` binary installs it (`#[global_allocator]`); in a process that does not,
//! [`installed`] is false and the figures are None. The cost is two relaxed atomic
//! operations per allocation, and the hot loop does not allocate.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
static INSTALLED: AtomicBool = AtomicBool::new(false);

/// The system allocator, counting the bytes in use and their peak.
pub struct CountingAlloc;

// SAFETY: every call is forwarded unchanged to the system allocator; the counters are
// plain atomics and never affect the memory handed out.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grow(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grow(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) };
        CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
            grow(new_size);
        }
        p
    }
}

#[inline]
fn grow(size: usize) {
    INSTALLED.store(true, Ordering::Relaxed);
    let now = CURRENT.fetch_add(size, Ordering::Relaxed) + size;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

/// Whether the counting allocator is this process's global allocator.
pub fn installed() -> bool {
    INSTALLED.load(Ordering::Relaxed)
}

/// Heap bytes in use now (None when the allocator is not installed).
pub fn current() -> Option<usize> {
    installed().then(|| CURRENT.load(Ordering::Relaxed))
}

/// Start a new peak at the current use; returns the current use.
pub fn reset_peak() -> Option<usize> {
    let now = CURRENT.load(Ordering::Relaxed);
    PEAK.store(now, Ordering::Relaxed);
    installed().then_some(now)
}

/// Peak heap bytes since the last [`reset_peak`] (None when not installed).
pub fn peak() -> Option<usize> {
    installed().then(|| PEAK.load(Ordering::Relaxed))
}
