//! The document side of the live session: the table of keys the panels
//! are built from ([`table_keys`]) and the edit session that applies,
//! undoes and saves edits ([`EditSession`]).
//!
//! TEMPORARY: both come from `rig` (`rig::keys`, `rig::edit`) once they
//! land there; until then this module holds minimal versions with the
//! same names (`doc/keys.rs`, `doc/edit.rs`). The swap is this file:
//! `pub use rig::keys::*; pub use rig::edit::*;` and the two
//! submodules deleted.

mod edit;
mod keys;

pub use edit::{Edit, EditSession};
pub use keys::{table_keys, DefaultValue, Group, KeyInfo, KeyKind};

/// The error of [`EditSession::save`].
pub type SaveError = std::io::Error;
