//! Warps: the distributions warpscope samples by inversion. Each is one file in kinds/
//! (its parameters, domain, WGSL composition and CPU twin) beside its shader in
//! shaders/warps/ of the same name, behind [`WarpKind`]; the `warps!` registry below names
//! them all. `warps` holds what their CPU twins share and the entry points tests use.

pub mod functions;
pub mod gpu_params;
pub mod kind;
mod params;
pub mod trig;
pub mod warps;

pub use functions::Function;
pub use kind::{Registration, WarpKind};
pub use params::{
    DEFAULT_TYPED_BINS, DEFAULT_TYPED_F, ParamSpec, Params, WGSL_PARAMS, WarpError, distribution_specs,
    gpu_representable,
};

use crate::snippet::Snippet;

/// The registry: each warp's variant of [`Warp`] and its file in kinds/. Adding a warp is
/// its file there, its shader in shaders/warps/, and one line here.
macro_rules! warps {
    ($($variant:ident: $module:ident),* $(,)?) => {
        /// One file per warp, each the CPU twin of its shader in shaders/warps/ (the same
        /// name), implementing [`WarpKind`].
        pub mod kinds {
            $(pub mod $module;)*
        }
        $(pub use kinds::$module::$variant;)*

        /// A validated warp with its parameters.
        #[derive(Clone, Debug, PartialEq)]
        pub enum Warp {
            $($variant($variant),)*
        }

        impl Warp {
            /// What this warp is and does.
            pub fn kind(&self) -> &dyn WarpKind {
                match self {
                    $(Warp::$variant(w) => w,)*
                }
            }
        }

        /// Every warp's registration, in the order `warpscope list` shows them.
        pub fn registrations() -> impl Iterator<Item = &'static Registration> {
            [$(kinds::$module::REGISTRATIONS),*].into_iter().flatten()
        }
    };
}

warps! {
    Uniform: uniform,
    Exponential: exponential,
    Linear: linear,
    Cosine: cosine,
    Discrete: discrete,
    Tabulated: tabulated,
    Product: product,
    DiskPolar: disk_polar,
    DiskConcentric: disk_concentric,
    Sphere: sphere,
    Hemisphere: hemisphere,
    CosineHemisphere: cosine_hemisphere,
}

pub use kinds::tabulated::{Density, Tabulation, TypedDensity, tabulate};

/// Where a warp's samples live, and how the statistical tests chart it into cells.
#[derive(Clone, Debug, PartialEq)]
pub enum Domain {
    Interval {
        lo: f64,
        hi: f64,
    },
    /// [lo, inf): charted by u = t / (1 + t), t = (x - lo) / scale.
    HalfLine {
        lo: f64,
        scale: f64,
    },
    /// Outcomes first, first + 1, ..., first + count - 1.
    Discrete {
        first: f64,
        count: usize,
    },
    Rect(Box<Domain>, Box<Domain>),
    Disk,
    Sphere,
    Hemisphere,
}

impl Domain {
    /// The 1D range drawn in figures (half-lines cut where the tail is negligible).
    pub fn display_range(&self) -> (f64, f64) {
        match self {
            Domain::Interval { lo, hi } => (*lo, *hi),
            Domain::HalfLine { lo, scale } => (*lo, lo + 5.0 * scale),
            Domain::Discrete { first, count } => (first - 0.5, first + *count as f64 - 0.5),
            Domain::Rect(x, _) => x.display_range(),
            Domain::Disk | Domain::Sphere | Domain::Hemisphere => (-1.0, 1.0),
        }
    }

    /// Closed bounds of a 1D domain.
    pub fn bounds(&self) -> (f64, f64) {
        match self {
            Domain::Interval { lo, hi } => (*lo, *hi),
            Domain::HalfLine { lo, .. } => (*lo, f64::INFINITY),
            Domain::Discrete { first, count } => (*first, first + *count as f64 - 1.0),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }
}

impl Warp {
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// Parameters as a user would type them back, e.g. `lambda=2`.
    pub fn describe(&self) -> String {
        self.kind().describe()
    }

    /// A short form for chart legends: [`Warp::describe`], with a typed f cut short.
    pub fn label(&self) -> String {
        self.kind().label()
    }

    /// Dimension of the samples (1, 2 or 3).
    pub fn dims(&self) -> u32 {
        self.kind().dims()
    }

    /// Dimension of the canonical points it consumes.
    pub fn canonical_dims(&self) -> u32 {
        if self.dims() == 1 { 1 } else { 2 }
    }

    pub fn is_1d(&self) -> bool {
        self.dims() == 1
    }

    pub fn domain(&self) -> Domain {
        self.kind().domain()
    }

    /// Independent X and Y.
    pub fn product(x: Warp, y: Warp) -> Warp {
        Warp::Product(Product { x: Box::new(x), y: Box::new(y) })
    }

    /// A typed density of this warp (or of a component) that is not tabulated yet: its
    /// source, for the message that says so.
    pub fn untabulated(&self) -> Option<&Snippet> {
        self.kind().untabulated()
    }

    /// The CDF table a discrete or tabulated warp searches (f32, last entry exactly 1); None
    /// for other warps and for a typed density not tabulated yet.
    pub fn table(&self) -> Option<Vec<f32>> {
        let masses = self.kind().masses()?;
        let total: f64 = masses.iter().sum();
        let mut running = 0.0;
        let mut cdf: Vec<f32> = masses
            .iter()
            .map(|m| {
                running += m;
                (running / total) as f32
            })
            .collect();
        // Entries after the last non-zero mass, and the last one, are exactly 1.
        let last_nonzero = masses.iter().rposition(|m| *m > 0.0).unwrap_or(0);
        for c in &mut cdf[last_nonzero..] {
            *c = 1.0;
        }
        Some(cdf)
    }

    /// The files of shaders/warps/ a kernel drawing this warp imports.
    pub fn wgsl_imports(&self) -> Vec<&'static str> {
        self.kind().wgsl_imports()
    }

    /// The generated `fn warp(u: vec3<f32>) -> vec4<f32>` returning (x, y, z, pdf).
    pub fn wgsl_warp_fn(&self) -> String {
        format!("fn warp(u: vec3<f32>) -> vec4<f32> {{\n{}}}\n", self.kind().wgsl_body())
    }

    /// The parameters its kernel reads.
    pub fn gpu_params(&self) -> gpu_params::WarpParams {
        self.kind().gpu_params()
    }
}
