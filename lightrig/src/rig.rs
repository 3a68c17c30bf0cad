//! The `.rig` file format (being written).
