//! Turning library errors into miette reports that point at the file,
//! line and key.

use miette::{LabeledSpan, MietteDiagnostic, NamedSource, Report};
use rig::Document;

/// A `.rig` reader error as a miette report: the file (and the included
/// file, when the problem is there), a label at the offending key or value,
/// and the "did you mean" help.
pub fn rig_report(e: rig::Error) -> Report {
    let file = e
        .file()
        .map_or_else(|| "<input>".to_string(), |p| p.display().to_string());
    let location = match (e.line(), e.column()) {
        (Some(l), Some(c)) => format!("{file}:{l}:{c}"),
        _ => file.clone(),
    };
    let key = e.key();
    let headline = if key.is_empty() {
        format!("{location}: {}", e.message())
    } else {
        format!("{location}: {key}: {}", e.message())
    };
    let mut diag = MietteDiagnostic::new(headline);
    if let Some(help) = e.help() {
        diag = diag.with_help(help.to_string());
    }
    match e.span() {
        Some(span) => {
            let label = LabeledSpan::at(span, e.message().to_string());
            let diag = diag.with_label(label);
            Report::new(diag).with_source_code(
                NamedSource::new(file, e.source_text().to_string()).with_language("toml"),
            )
        }
        None => Report::new(diag),
    }
}

/// A short name for the scene a document came from, for error messages.
pub fn scene_context(doc: &Document) -> String {
    doc.path
        .as_ref()
        .map_or_else(|| "<input>".to_string(), |p| p.display().to_string())
}
