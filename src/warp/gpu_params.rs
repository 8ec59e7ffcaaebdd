//! The warps' parameters as their kernels read them: each warp with parameters lays them
//! out in its file in kinds/ as a `#[repr(C)]` struct, the WGSL struct of the same name in
//! its shader (both checked by src/layout.rs), filling one 16-byte slot of [`WarpParams`].
//! The kernels compose the calls that read them by field name (`Warp::wgsl_warp_fn`): no
//! index is shared.

use bytemuck::{Pod, Zeroable};

/// A kernel's warp parameters: a 1D warp's slot in `x`; a product's second warp in `y`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct WarpParams {
    pub x: [f32; 4],
    pub y: [f32; 4],
}
