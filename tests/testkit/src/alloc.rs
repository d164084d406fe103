//! A counting global allocator, to prove that a hot path allocates nothing after set-up.
//!
//! [`CountingAllocator`] forwards to the system allocator and counts allocations per thread, so
//! a test can prove that a hot path allocates nothing after set-up. Install it in a test binary
//! with
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOC: kinetik_testkit::CountingAllocator = kinetik_testkit::CountingAllocator;
//! ```
//!
//! and measure with [`allocations_in`]. The count is per thread, so tests running in parallel do
//! not see each other's allocations.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

/// A global allocator that counts `alloc` and `realloc` calls on the current thread.
#[derive(Debug, Clone, Copy, Default)]
pub struct CountingAllocator;

// SAFETY: every method forwards to the system allocator with the same arguments; the only extra
// work is bumping a thread-local counter, which does not allocate (const-initialised Cell).
unsafe impl GlobalAlloc for CountingAllocator {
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

/// Allocations made on this thread while running `f` (0 unless [`CountingAllocator`] is the
/// binary's global allocator — check that with a deliberate allocation first).
pub fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCS.with(Cell::get);
    f();
    ALLOCS.with(Cell::get) - before
}
