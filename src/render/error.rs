//! Renderer errors.

use std::fmt;

/// Why rendering could not start or continue.
#[derive(Debug)]
pub enum RenderError {
    /// No adapter at all: no GPU, no software rasteriser.
    NoAdapter {
        /// What was asked for and what to install.
        hint: String,
    },
    /// The adapter refused the device.
    Device(wgpu::RequestDeviceError),
    /// The canvas or window surface could not be used.
    Surface(String),
    /// Reading a frame back failed.
    Readback(String),
    /// The scene to capture could not be built.
    Scene(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoAdapter { hint } => write!(f, "no GPU adapter found: {hint}"),
            Self::Device(e) => write!(f, "the GPU adapter refused a device: {e}"),
            Self::Surface(e) => write!(f, "cannot draw to the surface: {e}"),
            Self::Readback(e) => write!(f, "cannot read the frame back: {e}"),
            Self::Scene(e) => write!(f, "cannot build the scene: {e}"),
        }
    }
}

impl std::error::Error for RenderError {}
