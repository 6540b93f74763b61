//! Corners by name, and a per-corner array: airride-control's, the one vocabulary of every
//! crate.

pub use airride_control::{Corner, PerCorner};
