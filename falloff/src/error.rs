//! The one error of this crate (and of `superellipse` and `fog`, which share it): a
//! constructor was given a parameter outside its documented range.

use std::fmt;

/// A parameter handed to a constructor ([`crate::CutOnOff::new`],
/// [`crate::DistanceFalloff::new`], `superellipse::Superellipse::new`) is
/// outside its documented range: which parameter ([`Error::parameter`]),
/// and how ([`Error::kind`]).
///
/// The parameter is named in the paper's vocabulary (for example
/// `"cuton_edge"` or `"canonical distance L"`); `Display` writes one
/// lowercase sentence without a trailing period, for the caller to wrap in
/// its own context (a `.rig` file's key and line, say).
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
    /// The parameter is a number, but outside its range.
    OutOfRange {
        /// The value given.
        value: f32,
        /// The range it must be in, as a phrase: `"finite and >= 0"`.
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

    /// Checks parameter `parameter`: `Ok` when `value` is not NaN and `ok`
    /// holds (the caller's range test), else the error naming it, with
    /// `expected` the range as a phrase. For the constructors of this crate
    /// and of those that share its error (`superellipse`, `fog`).
    ///
    /// # Errors
    /// [`ErrorKind::NotANumber`] for a NaN `value`, else
    /// [`ErrorKind::OutOfRange`] when `ok` is false.
    pub fn check(
        parameter: &'static str,
        value: f32,
        ok: bool,
        expected: &'static str,
    ) -> Result<(), Error> {
        let kind = if value.is_nan() {
            ErrorKind::NotANumber
        } else if ok {
            return Ok(());
        } else {
            ErrorKind::OutOfRange { value, expected }
        };
        Err(Error { parameter, kind })
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parameter = self.parameter;
        match self.kind {
            ErrorKind::NotANumber => write!(f, "{parameter} is NaN"),
            ErrorKind::OutOfRange { value, expected } => {
                write!(f, "{parameter} is {value}, expected {expected}")
            }
        }
    }
}

impl std::error::Error for Error {}

#[cfg(test)]
mod tests {
    use super::{Error, ErrorKind};

    #[test]
    fn display_names_the_parameter_and_the_range() {
        let e = Error::check("cuton_edge", -1.0, false, "finite and >= 0").unwrap_err();
        assert_eq!(e.to_string(), "cuton_edge is -1, expected finite and >= 0");
        assert_eq!(e.parameter(), "cuton_edge");
        assert_eq!(
            *e.kind(),
            ErrorKind::OutOfRange {
                value: -1.0,
                expected: "finite and >= 0"
            }
        );
        let e = Error::check("cuton_edge", f32::NAN, true, "finite and >= 0").unwrap_err();
        assert_eq!(*e.kind(), ErrorKind::NotANumber);
        assert_eq!(e.to_string(), "cuton_edge is NaN");
        assert_eq!(Error::check("x", 1.0, true, "anything"), Ok(()));
    }
}
