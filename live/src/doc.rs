//! The document side of the live session: the table of keys the panels
//! are built from ([`table_keys`], the document crate's own table, which
//! the reader takes its ranges and defaults from) and the edit session
//! that applies, undoes and saves edits ([`EditSession`]: toml_edit spans,
//! validated by the same reader, written to the file a value came from).

pub use rig::edit::{Edit, EditSession};
pub use rig::keys::{DefaultValue, Group, KeyInfo, KeyKind};
pub use rig::table_keys;

/// The error of [`EditSession::save`].
pub type SaveError = rig::Error;
