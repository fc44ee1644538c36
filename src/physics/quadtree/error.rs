//! The broad phase's error type.

use std::fmt;

use glam::{Vec2, Vec3};

use super::ObjectId;

/// Everything the broad phases reject. Nothing here is a panic: bad input comes back as a value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum QuadtreeError {
    /// An object's centre has a NaN or infinite coordinate.
    NonFiniteCentre {
        /// The rejected centre.
        centre: Vec3,
    },
    /// An object's radius is NaN, infinite or negative.
    InvalidRadius {
        /// The rejected radius.
        radius: f32,
    },
    /// The handle names no stored object (never issued, or already removed).
    UnknownObject {
        /// The rejected handle.
        id: ObjectId,
    },
    /// The world bounds are unusable.
    InvalidWorld {
        /// The requested centre (x, z).
        centre: Vec2,
        /// The requested half-width.
        half_width: f32,
    },
    /// The quadtree is deeper than [`MAX_DEPTH_LIMIT`](super::MAX_DEPTH_LIMIT) or so deep that its
    /// smallest cells are not normal `f32` numbers for this world size.
    MaxDepthTooLarge {
        /// The requested depth.
        max_depth: u8,
        /// The deepest tree allowed for this world.
        limit: u8,
    },
    /// A uniform grid needs between 1 and 4096 cells per side.
    InvalidCellCount {
        /// The requested cells per side.
        cells_per_side: u32,
    },
    /// More objects than a `u32` handle can name.
    TooManyObjects,
}

impl fmt::Display for QuadtreeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFiniteCentre { centre } => write!(
                f,
                "object centre {centre} is not finite; check the body's position for NaN"
            ),
            Self::InvalidRadius { radius } => {
                write!(f, "object radius {radius} must be finite and >= 0")
            }
            Self::UnknownObject { id } => {
                write!(
                    f,
                    "{id} is not in the broad phase (removed, or from another one)"
                )
            }
            Self::InvalidWorld { centre, half_width } => write!(
                f,
                "world bounds centre {centre}, half-width {half_width}: the centre must be \
                 finite and the half-width finite and > 0"
            ),
            Self::MaxDepthTooLarge { max_depth, limit } => write!(
                f,
                "max depth {max_depth} is too deep; use at most {limit} for this world"
            ),
            Self::InvalidCellCount { cells_per_side } => write!(
                f,
                "uniform grid with {cells_per_side} cells per side: use 1 to 4096"
            ),
            Self::TooManyObjects => write!(f, "broad phase is full (u32::MAX - 1 objects)"),
        }
    }
}

impl std::error::Error for QuadtreeError {}
