//! Corners by name, and a per-corner array.

use std::ops::{Index, IndexMut};

/// One of the car's four corners.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Corner {
    /// Front left.
    FrontLeft,
    /// Front right.
    FrontRight,
    /// Rear left.
    RearLeft,
    /// Rear right.
    RearRight,
}

impl Corner {
    /// All four, in the order FL, FR, RL, RR (the order of every per-corner output).
    pub const ALL: [Corner; 4] = [
        Corner::FrontLeft,
        Corner::FrontRight,
        Corner::RearLeft,
        Corner::RearRight,
    ];

    /// The short key used in files and column names: `fl`, `fr`, `rl`, `rr`.
    pub fn key(self) -> &'static str {
        match self {
            Corner::FrontLeft => "fl",
            Corner::FrontRight => "fr",
            Corner::RearLeft => "rl",
            Corner::RearRight => "rr",
        }
    }

    /// Position in [`Corner::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// On the front axle.
    pub fn is_front(self) -> bool {
        matches!(self, Corner::FrontLeft | Corner::FrontRight)
    }

    /// On the left side.
    pub fn is_left(self) -> bool {
        matches!(self, Corner::FrontLeft | Corner::RearLeft)
    }
}

impl std::fmt::Display for Corner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// One value per corner, indexed by [`Corner`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PerCorner<T>(pub [T; 4]);

impl<T> PerCorner<T> {
    /// Builds each corner's value from the corner.
    pub fn from_fn(mut f: impl FnMut(Corner) -> T) -> Self {
        PerCorner(Corner::ALL.map(&mut f))
    }

    /// Maps every value.
    pub fn map<U>(&self, mut f: impl FnMut(Corner, &T) -> U) -> PerCorner<U> {
        PerCorner::from_fn(|c| f(c, &self[c]))
    }

    /// Corners with their values, FL, FR, RL, RR.
    pub fn iter(&self) -> impl Iterator<Item = (Corner, &T)> {
        Corner::ALL.into_iter().zip(self.0.iter())
    }
}

impl<T> Index<Corner> for PerCorner<T> {
    type Output = T;
    fn index(&self, corner: Corner) -> &T {
        &self.0[corner.index()]
    }
}

impl<T> IndexMut<Corner> for PerCorner<T> {
    fn index_mut(&mut self, corner: Corner) -> &mut T {
        &mut self.0[corner.index()]
    }
}
