//! The one error of this crate: a constructor was given a parameter outside
//! its documented range.

use std::fmt;

/// A parameter handed to a constructor ([`crate::Fog::new`],
/// [`crate::Fog::with_phase`], [`crate::Fog::with_sampling`],
/// [`crate::Phase::henyey_greenstein`], [`crate::HeightFalloff::new`]) is
/// outside its documented range: which parameter ([`Error::parameter`],
/// for example `"density"` or `"henyey-greenstein g"`) and how
/// ([`Error::kind`]).
///
/// `Display` writes one lowercase sentence without a trailing period, for
/// the caller to wrap in its own context (a `.rig` file's key and line,
/// say). (The same shape as `falloff`'s error, which this crate does not
/// depend on: fog knows nothing of lights.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Error {
    parameter: &'static str,
    kind: ErrorKind,
}

/// How a parameter is out of range (see [`Error`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The parameter is NaN.
    NotANumber,
    /// The parameter is a number, but outside its range, which `expected`
    /// says as a phrase (`"finite and >= 0"`).
    OutOfRange {
        /// The value given.
        value: f32,
        /// The range it must be in.
        expected: &'static str,
    },
}

impl Error {
    /// The name of the offending parameter.
    #[must_use]
    pub fn parameter(&self) -> &'static str {
        self.parameter
    }

    /// How it is out of range.
    #[must_use]
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    /// `Ok` when `value` is not NaN and passes the caller's range test
    /// `ok`, else the error naming `parameter` (range `expected`).
    pub(crate) fn check(
        parameter: &'static str,
        value: f32,
        ok: bool,
        expected: &'static str,
    ) -> Result<(), Error> {
        match (value.is_nan(), ok) {
            (false, true) => Ok(()),
            (true, _) => Err(Error {
                parameter,
                kind: ErrorKind::NotANumber,
            }),
            (false, false) => Err(Error {
                parameter,
                kind: ErrorKind::OutOfRange { value, expected },
            }),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} is ", self.parameter)?;
        match self.kind {
            ErrorKind::NotANumber => f.write_str("NaN"),
            ErrorKind::OutOfRange { value, expected } => write!(f, "{value}, expected {expected}"),
        }
    }
}

impl std::error::Error for Error {}

#[cfg(test)]
mod tests {
    use super::{Error, ErrorKind};

    #[test]
    fn display_names_the_parameter_and_the_range() {
        let e = Error::check("density", -1.0, false, "finite and >= 0").unwrap_err();
        assert_eq!(e.to_string(), "density is -1, expected finite and >= 0");
        assert_eq!(e.parameter(), "density");
        let e = Error::check("density", f32::NAN, true, "finite and >= 0").unwrap_err();
        assert_eq!(*e.kind(), ErrorKind::NotANumber);
        assert_eq!(e.to_string(), "density is NaN");
        assert_eq!(Error::check("x", 1.0, true, "anything"), Ok(()));
    }
}
