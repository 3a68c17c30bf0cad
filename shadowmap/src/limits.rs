//! The crate's size limits, checked before any allocation.

/// The largest side of a depth map, in pixels (16384; a map of that size
/// holds 1 GiB of depths). Larger sizes, and 0, are errors.
pub const MAX_SIZE: u32 = 16384;
