//! The sealed-trait pattern: [`Sealed`] is public but lives in a private
//! module, so only this crate can implement the traits that require it
//! ([`crate::ImageUse`]).

/// Implemented by this crate's image uses (`Matte`, `ColorFilter`) only.
pub trait Sealed {}
