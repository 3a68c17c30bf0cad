//! Per-object light selection (section 2.1).
