//! [`LightError`]: why a light could not be compiled.

/// Why a light could not be compiled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LightError {
    /// The placement is degenerate (from == to, up parallel to the axis,
    /// a singular matrix).
    #[error("light `{light}`: {what}")]
    Placement {
        /// The light's name.
        light: String,
        /// What is wrong.
        what: String,
    },
    /// A referenced blocker is not defined.
    #[error("light `{light}`: no blocker named `{blocker}`")]
    UnknownBlocker {
        /// The light's name.
        light: String,
        /// The missing blocker.
        blocker: String,
    },
    /// Anything else that makes the light unusable (a parameter out of
    /// range, an `intensity_at` point that receives no light).
    #[error("light `{light}`: {what}")]
    Invalid {
        /// The light's name.
        light: String,
        /// What is wrong.
        what: String,
    },
}
