//! [`LightError`]: why a light could not be compiled.

/// Why a light could not be compiled: which light ([`LightError::light`])
/// and what is wrong with it ([`LightError::kind`]). `Display` writes
/// ``light `key`: `` and the kind's message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("light `{light}`: {kind}")]
pub struct LightError {
    light: String,
    kind: LightErrorKind,
}

/// What is wrong with a light (see [`LightError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LightErrorKind {
    /// The placement is degenerate (from == to, up parallel to the axis,
    /// a singular matrix).
    #[error("{what}")]
    Placement {
        /// What is wrong.
        what: String,
    },
    /// A referenced blocker is not defined.
    #[error("no blocker named `{blocker}`")]
    UnknownBlocker {
        /// The missing blocker.
        blocker: String,
    },
    /// Anything else that makes the light unusable (a parameter out of
    /// range, a missing texture or shadow, an image that cannot be loaded,
    /// an `intensity_at` point that receives no light).
    #[error("{what}")]
    Invalid {
        /// What is wrong.
        what: String,
    },
}

impl LightError {
    /// Light `light`'s error of `kind`.
    pub(super) fn new(light: &str, kind: LightErrorKind) -> Self {
        Self {
            light: light.to_string(),
            kind,
        }
    }

    /// A [`LightErrorKind::Invalid`] error of light `light`.
    pub(super) fn invalid(light: &str, what: impl Into<String>) -> Self {
        Self::new(light, LightErrorKind::Invalid { what: what.into() })
    }

    /// The light's name.
    #[must_use]
    pub fn light(&self) -> &str {
        &self.light
    }

    /// What is wrong.
    #[must_use]
    pub fn kind(&self) -> &LightErrorKind {
        &self.kind
    }
}
