//! Test support shared by kinetik's test binaries, so that test crates carry no copies:
//!
//! - [`alloc`]: a counting global allocator ([`CountingAllocator`], [`allocations_in`]);
//! - [`strategies`]: proptest strategies for random rigs and configurations;
//! - [`suite`]: seeded configurations within the limits, the invariants every report must
//!   satisfy, and the reachable-pose suite the solver tests share.
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition; it only counts and forwards.

pub mod alloc;
pub mod strategies;
pub mod suite;

pub use alloc::{CountingAllocator, allocations_in};
