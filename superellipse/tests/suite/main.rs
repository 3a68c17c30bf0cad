//! Property and reference tests for the superellipse crate, one module per
//! topic.

mod common;

mod asymmetric;
mod bounds;
mod continuity;
mod limits;
mod quick;
mod reference;
