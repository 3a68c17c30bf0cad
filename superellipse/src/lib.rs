//! superellipse
