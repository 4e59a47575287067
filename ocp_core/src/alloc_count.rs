//! A counting global allocator, to prove in tests that hot paths (a model's `calc`, a solver's
//! `solve`) allocate nothing. Counts are per thread, so concurrent tests do not disturb each other.
//!
//! ```
//! use ocp_core::alloc_count::{allocations_in, CountingAllocator};
//!
//! #[global_allocator]
//! static ALLOC: CountingAllocator = CountingAllocator;
//!
//! let mut buffer = Vec::with_capacity(16);
//! assert_eq!(allocations_in(|| buffer.push(1.0)), 0);
//! assert!(allocations_in(|| drop(std::hint::black_box(vec![0u8; 32]))) > 0);
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting allocations and reallocations of the calling thread. Install it
/// in a test binary with `#[global_allocator]`.
pub struct CountingAllocator;

// SAFETY: every call is forwarded to the system allocator unchanged; only a counter is updated.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations made by the calling thread so far (0 unless [`CountingAllocator`] is installed).
pub fn allocation_count() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// Number of allocations the calling thread makes while running `f`.
pub fn allocations_in(f: impl FnOnce()) -> usize {
    let before = allocation_count();
    f();
    allocation_count() - before
}
