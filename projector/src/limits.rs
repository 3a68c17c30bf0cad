//! The crate's size limits, checked before any allocation.

/// The most samples (width × height × channels) an image may hold:
/// 2<sup>27</sup>, 512 MiB of `f32` at mip level 0 (the pyramid adds a
/// third). Larger files are refused with [`TextureErrorKind::TooLarge`](crate::TextureErrorKind::TooLarge)
/// rather than exhausting memory.
pub const MAX_SAMPLES: usize = 1 << 27;
