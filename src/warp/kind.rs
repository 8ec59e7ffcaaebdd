//! What every warp is: the [`WarpKind`] trait that each file in kinds/ implements (its
//! name and parameters, its domain, its WGSL, its CPU twin, its densities in f64), and the
//! [`Registration`] by which the command line and scene files find it by name.

use super::gpu_params::WarpParams;
use super::params::{ParamSpec, Params, WarpError};
use super::{Domain, Warp};
use crate::snippet::Snippet;
use toml::Table;

/// A warp's name, its parameters and how to read them: what `warpscope list` shows and
/// `Warp::from_params` looks up.
pub struct Registration {
    /// The name a scene file and the command line use (`exponential`).
    pub name: &'static str,
    /// One line: its pdf and its inverse.
    pub summary: &'static str,
    pub params: &'static [ParamSpec],
    /// Builds the warp from parameters already checked to be among `params`.
    pub parse: fn(&Params) -> Result<Warp, WarpError>,
}

/// One warp: its formulas in WGSL (shaders/warps/NAME.wgsl) and, operation for operation in
/// f32, on the CPU (its file in src/warp/kinds/), with its f64 densities for the tests.
///
/// A 1D warp implements the `_1d` methods and is composed through them (alone or as a
/// product's axis); a 2D or 3D warp overrides [`WarpKind::wgsl_body`], [`WarpKind::sample`],
/// [`WarpKind::pdf`] and [`WarpKind::canonical_of`].
pub trait WarpKind {
    /// Its registered name (a typed density answers `typed`, a built-in one `tabulated`).
    fn name(&self) -> &'static str;

    /// Parameters as a user would type them back, e.g. `exponential(lambda=2)`.
    fn describe(&self) -> String {
        self.name().into()
    }

    /// A short form for chart legends.
    fn label(&self) -> String {
        self.describe()
    }

    /// Its parameters as a scene file's [warp] table holds them (`distribution` aside).
    fn write_params(&self, _table: &mut Table) {}

    /// A parameter's value as the panel's field shows it; None for one it does not have.
    fn param_text(&self, _name: &str) -> Option<String> {
        None
    }

    /// Dimension of its samples (1, 2 or 3).
    fn dims(&self) -> u32 {
        1
    }

    fn domain(&self) -> Domain;

    /// Whether it draws by searching a CDF table (binding 2).
    fn searches_table(&self) -> bool {
        false
    }

    /// The unnormalised masses of its table's entries; None without a table, or for a
    /// typed density not tabulated yet.
    fn masses(&self) -> Option<Vec<f64>> {
        None
    }

    /// A typed density not tabulated yet: its source, for the message that says so.
    fn untabulated(&self) -> Option<&Snippet> {
        None
    }

    /// The files of shaders/warps/ its kernel imports.
    fn wgsl_imports(&self) -> Vec<&'static str>;

    /// A 1D warp's parameters, in its 16-byte slot of [`WarpParams`].
    fn gpu_slot(&self) -> [f32; 4] {
        [0.0; 4]
    }

    /// The parameters its kernel reads.
    fn gpu_params(&self) -> WarpParams {
        WarpParams { x: self.gpu_slot(), y: [0.0; 4] }
    }

    /// WGSL for a 1D warp of canonical `u` with its parameters in `slot` (a vec4 of
    /// `warp_params`): (statements, the name of a vec2 of x and the pdf at x). None for a
    /// warp that is not 1D.
    fn wgsl_1d(&self, _u: &str, _slot: &str, _var: &str) -> Option<(String, String)> {
        None
    }

    /// The body of the generated `fn warp(u: vec3<f32>) -> vec4<f32>`, returning
    /// (x, y, z, pdf). A 1D warp stores xi as y, for the figures that draw it.
    fn wgsl_body(&self) -> String {
        let (s, v) = self.wgsl_1d("u.x", "warp_params.x", "wx").expect("a warp without its own body is 1D");
        format!("{s}    return vec4<f32>({v}.x, u.x, 0.0, {v}.y);\n")
    }

    /// CPU twin of a 1D warp: (x, pdf) for canonical u, as the shader computes them.
    fn sample_1d(&self, _table: &[f32], _u: f32) -> (f32, f32) {
        (f32::NAN, f32::NAN)
    }

    /// CPU twin: (x, y, z, pdf) for canonical `u`, exactly as the sampling kernel computes
    /// it.
    fn sample(&self, table: &[f32], u: [f32; 3]) -> [f32; 4] {
        let (x, p) = self.sample_1d(table, u[0]);
        [x, u[0], 0.0, p]
    }

    /// Density (f64) of a 1D warp at x, as the sampler realises it.
    fn pdf_1d(&self, _table: &[f32], _x: f64) -> f64 {
        f64::NAN
    }

    /// Density (f64) at a point of its domain (unused coordinates ignored).
    fn pdf(&self, table: &[f32], p: [f64; 3]) -> f64 {
        self.pdf_1d(table, p[0])
    }

    /// Exact CDF (f64) of a 1D continuous warp; None where there is none in closed form.
    fn cdf(&self, _table: &[f32], _x: f64) -> Option<f64> {
        None
    }

    /// The exact inverse CDF of a 1D warp at u, in f64, with its parameters as the GPU
    /// holds them (f32): the reference its f32 sample is measured against.
    fn inverse_cdf_f64(&self, _table: &[f32], _u: f32) -> Option<f64> {
        None
    }

    /// The canonical point that produced the sample at p, through the inverse of the warp;
    /// None where it has no closed-form inverse.
    fn canonical_of(&self, table: &[f32], p: [f64; 3]) -> Option<[f64; 2]> {
        Some([self.cdf(table, p[0])?, 0.0])
    }

    /// E[X] and Var[X] where they are short closed forms.
    fn moments(&self) -> Option<(f64, f64)> {
        None
    }

    /// The name of its stability ladder (src/stability.rs), for the warps that have one.
    fn ladder(&self) -> Option<&'static str> {
        None
    }
}
