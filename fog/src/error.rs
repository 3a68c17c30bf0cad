//! The one error of this crate: a constructor was given a parameter outside
//! its documented range.

use std::fmt;

/// A parameter handed to a constructor ([`crate::Fog::new`],
/// [`crate::Fog::with_phase`], [`crate::Fog::with_sampling`],
/// [`crate::Phase::henyey_greenstein`], [`crate::HeightFalloff::new`]) is
/// outside its documented range.
///
/// `parameter` names the parameter (for example `"density"` or
/// `"henyey-greenstein g"`); `Display` writes one lowercase sentence without
/// a trailing period, for the caller to wrap in its own context (a `.rig`
/// file's key and line, say).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The parameter is NaN.
    NotANumber {
        /// Which parameter.
        parameter: &'static str,
    },
    /// The parameter is a number, but outside its range.
    OutOfRange {
        /// Which parameter.
        parameter: &'static str,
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
        match *self {
            Error::NotANumber { parameter } | Error::OutOfRange { parameter, .. } => parameter,
        }
    }

    /// Checks that `value` is not NaN and satisfies `ok`, else returns the
    /// matching error.
    pub(crate) fn check(
        parameter: &'static str,
        value: f32,
        ok: bool,
        expected: &'static str,
    ) -> Result<(), Error> {
        if value.is_nan() {
            Err(Error::NotANumber { parameter })
        } else if ok {
            Ok(())
        } else {
            Err(Error::OutOfRange {
                parameter,
                value,
                expected,
            })
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::NotANumber { parameter } => write!(f, "{parameter} is NaN"),
            Error::OutOfRange {
                parameter,
                value,
                expected,
            } => write!(f, "{parameter} is {value}, expected {expected}"),
        }
    }
}

impl std::error::Error for Error {}

#[cfg(test)]
mod tests {
    use super::Error;

    #[test]
    fn display_names_the_parameter_and_the_range() {
        let e = Error::check("density", -1.0, false, "finite and >= 0").unwrap_err();
        assert_eq!(e.to_string(), "density is -1, expected finite and >= 0");
        assert_eq!(e.parameter(), "density");
        let e = Error::check("density", f32::NAN, true, "finite and >= 0").unwrap_err();
        assert_eq!(
            e,
            Error::NotANumber {
                parameter: "density"
            }
        );
        assert_eq!(e.to_string(), "density is NaN");
        assert_eq!(Error::check("x", 1.0, true, "anything"), Ok(()));
    }
}
