//! Every struct the CPU shares with WGSL, with its size and field offsets, checked against
//! naga's layout of the WGSL struct of the same name (the test below). A field added on
//! one side only, or a padding mistake, fails it.

/// A Rust struct written to or read from a GPU buffer as the WGSL struct `wgsl`.
pub struct SharedStruct {
    pub wgsl: &'static str,
    pub size: usize,
    /// (name, offset) of each field that is not padding, in declaration order.
    pub fields: Vec<(&'static str, usize)>,
}

macro_rules! shared {
    ($wgsl:literal, $ty:ty, [$($field:ident),* $(,)?]) => {
        SharedStruct {
            wgsl: $wgsl,
            size: std::mem::size_of::<$ty>(),
            fields: vec![$((stringify!($field), std::mem::offset_of!($ty, $field))),*],
        }
    };
}

/// The structs shared with the shader files.
pub fn shared_structs() -> Vec<SharedStruct> {
    use crate::figure::points::SplatUniforms;
    use crate::gpu::{
        evaluate::EvaluateParams, forms::FormParams, histogram::HistogramParams, sampling::SampleParams,
        sweep::SweepCounts, sweep::SweepParams,
    };
    use crate::integrate::{bare::BareParams, estimate::Partial, kernel::IntegrateParams};
    use crate::sampling::SamplerConfig;
    use crate::warp::gpu_params::WarpParams;
    use crate::warp::kinds::{
        discrete::DiscreteParams, exponential::ExponentialParams, linear::LinearParams,
        tabulated::TabulatedParams, uniform::UniformParams,
    };
    vec![
        shared!("WarpParams", WarpParams, [x, y]),
        shared!("UniformParams", UniformParams, [a, b]),
        shared!("ExponentialParams", ExponentialParams, [lambda]),
        shared!("LinearParams", LinearParams, [a, b, normalized]),
        shared!("DiscreteParams", DiscreteParams, [first]),
        shared!("TabulatedParams", TabulatedParams, [a, b]),
        shared!(
            "SamplerConfig",
            SamplerConfig,
            [seed, count, cells_per_axis, strata, keys, rotations, divisors]
        ),
        shared!("SampleParams", SampleParams, [sampler, first_index, count, table_len, warp]),
        shared!(
            "IntegrateParams",
            IntegrateParams,
            [
                sampler,
                first_index,
                count,
                table_len,
                warp,
                shift,
                nodes_per_axis,
                rule,
                replicates,
                remainder,
                compensate,
                nodes,
                dims
            ]
        ),
        shared!(
            "Partial",
            Partial,
            [sum, compensation, sum_sq, weight, inv_pdf, max_value, nonfinite, zero_pdf, count]
        ),
        shared!("BareParams", BareParams, [count]),
        shared!("HistogramParams", HistogramParams, [lo, hi, bins, first, count, row, stride]),
        shared!("EvaluateParams", EvaluateParams, [count, row]),
        shared!("FormParams", FormParams, [count, table_len, warp]),
        shared!("SweepParams", SweepParams, [domain_lo, domain_hi, table_len, warp]),
        shared!(
            "SweepCounts",
            SweepCounts,
            [nan, inf, outside, bad_pdf, zero_pdf, first_failure, min_key, max_key]
        ),
        shared!(
            "SplatUniforms",
            SplatUniforms,
            [clip_from_data, color, size, first, count, row, dims, footprint, stride]
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every `struct NAME { ... }` of the shader files, as one module naga can lay out.
    fn wgsl_structs() -> naga::Module {
        let mut source = String::new();
        for file in crate::shaders::FILES {
            let mut rest = file.text;
            while let Some(start) = rest.find("\nstruct ") {
                let end = rest[start..].find("\n}").map(|e| start + e + 2).expect("a struct ends");
                source.push_str(&rest[start..end]);
                source.push('\n');
                rest = &rest[end..];
            }
        }
        naga::front::wgsl::parse_str(&source).expect("the shaders' structs parse together")
    }

    #[test]
    fn every_shared_struct_has_the_wgsl_layout() {
        let module = wgsl_structs();
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let mut problems = Vec::new();
        for rust in shared_structs() {
            let Some((handle, ty)) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(rust.wgsl))
            else {
                problems.push(format!("{}: no such WGSL struct", rust.wgsl));
                continue;
            };
            let naga::TypeInner::Struct { members, span } = &ty.inner else { unreachable!("a struct") };
            let wgsl: Vec<(String, usize)> = members
                .iter()
                .filter_map(|m| m.name.clone().map(|n| (n, m.offset as usize)))
                .filter(|(n, _)| !n.starts_with('_'))
                .collect();
            let rust_fields: Vec<(String, usize)> =
                rust.fields.iter().map(|(n, o)| (n.to_string(), *o)).collect();
            if wgsl != rust_fields {
                problems.push(format!("{}: WGSL fields {wgsl:?}, Rust {rust_fields:?}", rust.wgsl));
            }
            let size = (*span as usize).max(layouter[handle].size as usize);
            if size != rust.size {
                problems.push(format!("{}: WGSL {size} bytes, Rust {}", rust.wgsl, rust.size));
            }
        }
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }
}
