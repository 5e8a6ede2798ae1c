//! A global allocator that counts the allocations (and reallocations) each thread makes, for
//! the tests that a hot path allocates nothing. A test binary installs it with
//!
//! ```text
//! #[global_allocator]
//! static GLOBAL: huntmap_testkit::Counting = huntmap_testkit::Counting;
//! ```
//!
//! and compares [`allocations`] before and after the calls.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The counting allocator (the system allocator underneath).
pub struct Counting;

thread_local! {
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
}

/// Allocations and reallocations made by this thread so far (while [`Counting`] is the
/// global allocator).
pub fn allocations() -> u64 {
    ALLOCS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
