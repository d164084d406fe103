//! Issue 12, item 10: a `Frames:` header claiming 10¹² frames, with no data after it, must not
//! allocate anything in proportion to the claim (`Vec::with_capacity` from the header reserved
//! 32 MB for any such file before). One test in its own binary, so the allocator below sees
//! only this parse. (kinetik-testkit's CountingAllocator counts calls, not sizes.)
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition; it only records and forwards.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use kinetik_bvh::{BvhError, parse_str};

/// The system allocator, recording the largest single request.
struct Largest;

static LARGEST: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged.
unsafe impl GlobalAlloc for Largest {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        // SAFETY: the caller's contract is passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract is passed on.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
        // SAFETY: the caller's contract is passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Largest = Largest;

#[test]
fn a_huge_frame_count_allocates_nothing_in_proportion() {
    let header = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n}\nMOTION\n";
    for frames in ["Frames: 999999999999\nFrame Time: 0.04\n", "Frames: 999999999999\nFrame Time: 0.04\n0 0 0 0 0 0\n"]
    {
        let text = format!("{header}{frames}");
        LARGEST.store(0, Ordering::Relaxed);
        let e = parse_str(&text).unwrap_err();
        let largest = LARGEST.load(Ordering::Relaxed);
        assert!(matches!(e, BvhError::FrameCount { declared: 999_999_999_999, .. }), "{e:?}");
        // The parse needs a few small buffers; 64 kB is far below the 32 MB reserved before.
        assert!(largest < 1 << 16, "largest allocation {largest} bytes");
    }
}
