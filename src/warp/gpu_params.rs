//! The warps' parameters as their kernels read them: a struct for each warp that has any,
//! laid out as the WGSL struct of the same name in shaders/lib/warps.wgsl (checked by
//! src/layout.rs), each filling one 16-byte slot of [`WarpParams`]. The kernels compose
//! the calls that read them by field name (`Warp::wgsl_warp_fn`): no index is shared.

use super::Warp;
use bytemuck::{Pod, Zeroable};

/// A kernel's warp parameters: a 1D warp's slot in `x`; a product's second warp in `y`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct WarpParams {
    pub x: [f32; 4],
    pub y: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct UniformParams {
    pub a: f32,
    pub b: f32,
    pub _pad: [f32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ExponentialParams {
    pub lambda: f32,
    pub _pad: [f32; 3],
}

/// `normalized` is 1 or 0 (WGSL uniforms hold no bool).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct LinearParams {
    pub a: f32,
    pub b: f32,
    pub normalized: f32,
    pub _pad: f32,
}

/// The value of the first outcome; the outcomes' CDF is the table.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct DiscreteParams {
    pub first: f32,
    pub _pad: [f32; 3],
}

/// The range the table's bins cover.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct TabulatedParams {
    pub a: f32,
    pub b: f32,
    pub _pad: [f32; 2],
}

impl Warp {
    /// The parameters its kernel reads.
    pub fn gpu_params(&self) -> WarpParams {
        match self {
            Warp::Product(x, y) => WarpParams { x: x.slot(), y: y.slot() },
            w => WarpParams { x: w.slot(), y: [0.0; 4] },
        }
    }

    /// A 1D warp's parameters in its slot (zero for warps without parameters).
    fn slot(&self) -> [f32; 4] {
        match self {
            Warp::Uniform { a, b } => {
                bytemuck::cast(UniformParams { a: *a as f32, b: *b as f32, _pad: [0.0; 2] })
            }
            Warp::Exponential { lambda } => {
                bytemuck::cast(ExponentialParams { lambda: *lambda as f32, _pad: [0.0; 3] })
            }
            Warp::Linear { a, b, normalized } => bytemuck::cast(LinearParams {
                a: *a as f32,
                b: *b as f32,
                normalized: if *normalized { 1.0 } else { 0.0 },
                _pad: 0.0,
            }),
            Warp::Discrete { first, .. } => {
                bytemuck::cast(DiscreteParams { first: *first as f32, _pad: [0.0; 3] })
            }
            Warp::Tabulated { a, b, .. } => {
                bytemuck::cast(TabulatedParams { a: *a as f32, b: *b as f32, _pad: [0.0; 2] })
            }
            _ => [0.0; 4],
        }
    }

    /// WGSL for a 1D warp of canonical `u` with its parameters in `slot` (a vec4 of
    /// `warp_params`): (statements, the name of a vec2 of x and the pdf at x).
    pub(super) fn wgsl_1d(&self, u: &str, slot: &str, var: &str) -> (String, String) {
        let typed = |name: &str| format!("    let {var}_p = {name}_params({slot});\n");
        let p = format!("{var}_p");
        let (params, sample, pdf) = match self {
            Warp::Uniform { .. } => (
                typed("uniform"),
                format!("uniform_sample({u}, {p}.a, {p}.b)"),
                format!("uniform_pdf({var}, {p}.a, {p}.b)"),
            ),
            Warp::Exponential { .. } => (
                typed("exponential"),
                format!("exponential_sample({u}, {p}.lambda)"),
                format!("exponential_pdf({var}, {p}.lambda)"),
            ),
            Warp::Linear { .. } => (
                typed("linear"),
                format!("linear_sample({u}, {p}.a, {p}.b, {p}.normalized)"),
                format!("linear_pdf({var}, {p}.a, {p}.b, {p}.normalized)"),
            ),
            Warp::Cosine => (String::new(), format!("cosine_sample({u})"), format!("cosine_pdf({var})")),
            Warp::Discrete { .. } => {
                let s = format!("    let {var}_s = discrete_sample({u}, params.table_len, {p}.first);\n");
                return (typed("discrete") + &s, format!("{var}_s"));
            }
            Warp::Tabulated { .. } => {
                let s = format!("    let {var}_s = tabulated_sample({u}, {p}.a, {p}.b, params.table_len);\n");
                return (typed("tabulated") + &s, format!("{var}_s"));
            }
            _ => unreachable!("wgsl_1d is only called for 1D warps"),
        };
        (
            format!("{params}    let {var} = {sample};\n    let {var}_s = vec2<f32>({var}, {pdf});\n"),
            format!("{var}_s"),
        )
    }
}
