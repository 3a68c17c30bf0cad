//! Why the server did not start.

/// Why the server did not start.
#[derive(Debug)]
#[non_exhaustive]
pub enum StartError {
    /// The scene does not read (file, line, column and key in the error).
    Document(rig::Error),
    /// The scene does not render.
    Render(render::RenderError),
    /// The address could not be bound, or the server's threads not
    /// started.
    Io(std::io::Error),
}

impl std::fmt::Display for StartError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartError::Document(e) => e.fmt(f),
            StartError::Render(e) => e.fmt(f),
            StartError::Io(e) => write!(f, "cannot serve: {e}"),
        }
    }
}

impl std::error::Error for StartError {}
