//! The memory budget of a load and a render: what parsing, the framebuffer and each triangle
//! cost, and the check of a render's size against the budget ([`check_budget`]).

use mesh::Budget;

/// The default memory budget for one render: 2 GiB.
pub const DEFAULT_MEMORY_BUDGET: u64 = mesh::DEFAULT_MEMORY_BUDGET;

/// The largest width or height accepted, whatever the budget.
pub const MAX_DIMENSION: u32 = 32_768;

/// The memory parsing a scene file takes, per byte of its text (serde's TOML tree and the
/// tables it is read into: a 50 MB file of lights peaks at 37 times its size).
pub const TOML_BYTES_PER_BYTE: u64 = 40;

/// The memory a render of `width × height` at `samples` per pixel needs, in bytes: the
/// float color buffer, depth and triangle ids at the sample resolution, and the output.
#[must_use]
pub fn framebuffer_bytes(width: u32, height: u32, samples: u32) -> u64 {
    // Saturating: a caller's u32::MAX × u32::MAX at 4 samples is past u64, and past any budget.
    let pixels = width as u64 * height as u64;
    pixels.saturating_mul(samples as u64).saturating_mul(12 + 4 + 4).saturating_add(pixels.saturating_mul(12))
}

/// The most memory one triangle takes to render, in bytes: the CPU renderer's set-up
/// triangle (208 bytes) twice (its slot in the frame's list, and room for the extra pieces of
/// a clipped triangle, kept in its chunk's list and then the frame's), its vertices'
/// transformed positions and normals, and its bins.
pub const TRIANGLE_BYTES: u64 = 790;

/// The memory triangles need while rendering, in bytes ([`TRIANGLE_BYTES`] each).
#[must_use]
pub fn triangle_bytes(triangles: u64) -> u64 {
    triangles.saturating_mul(TRIANGLE_BYTES)
}

/// Why a render of some size cannot be made within the memory budget.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SizeError {
    /// A side of 0 pixels.
    NoPixels {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
    },
    /// A side larger than [`MAX_DIMENSION`].
    TooLarge {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
        /// The bytes it would need.
        needed: u64,
        /// The budget.
        budget: u64,
    },
    /// More memory than the budget.
    OverBudget {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
        /// Samples per pixel.
        samples: u32,
        /// Triangles in the scene.
        triangles: u64,
        /// The bytes it would need.
        needed: u64,
        /// The budget.
        budget: u64,
    },
}

impl std::fmt::Display for SizeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            SizeError::NoPixels { width, height } => write!(f, "size {width}x{height} has no pixels"),
            SizeError::TooLarge { width, height, needed, budget } => write!(
                f,
                "size {width}x{height} exceeds the largest side of {MAX_DIMENSION} pixels (it would need about {} MiB of memory; the budget is {} MiB)",
                needed >> 20,
                budget >> 20
            ),
            SizeError::OverBudget { width, height, samples, triangles, needed, budget } => write!(
                f,
                "a {width}x{height} render at {samples} sample(s) with {triangles} triangles needs about {} MiB, over the memory budget of {} MiB",
                needed >> 20,
                budget >> 20
            ),
        }
    }
}

impl std::error::Error for SizeError {}

/// Checks a render of this size, with `triangles` and `other` bytes (textures) besides,
/// against a memory budget.
pub fn check_budget(
    width: u32,
    height: u32,
    samples: u32,
    triangles: u64,
    budget: u64,
) -> Result<(), SizeError> {
    if width == 0 || height == 0 {
        return Err(SizeError::NoPixels { width, height });
    }
    let needed = framebuffer_bytes(width, height, samples).saturating_add(triangle_bytes(triangles));
    if width > MAX_DIMENSION || height > MAX_DIMENSION {
        return Err(SizeError::TooLarge { width, height, needed, budget });
    }
    if needed > budget {
        return Err(SizeError::OverBudget { width, height, samples, triangles, needed, budget });
    }
    Ok(())
}

/// The budget a load draws from: the options' limit, with each triangle's rendering counted
/// as the loaders read it.
pub(crate) fn budget_of(options: &crate::LoadOptions) -> Budget {
    Budget::new(options.memory_budget).with_triangle_cost(TRIANGLE_BYTES)
}
