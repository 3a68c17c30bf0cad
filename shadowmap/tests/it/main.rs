//! The `shadowmap` crate's tests, one module per topic.

mod bias;
mod continuity;
mod factor;
mod files;
mod lanes;
mod support;
mod visibility;
