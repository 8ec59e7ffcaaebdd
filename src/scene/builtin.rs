//! The built-in scenes, embedded from `assets/scenes/`, and the one that runs by default.

/// The scenes shipped with warpscope, embedded so they work from any directory.
pub const BUILTIN_SCENES: &[(&str, &str)] = &[
    ("exponential", include_str!("../../assets/scenes/exponential.toml")),
    ("inversion", include_str!("../../assets/scenes/inversion.toml")),
    ("asin-2d", include_str!("../../assets/scenes/asin-2d.toml")),
    ("sqrt-2d", include_str!("../../assets/scenes/sqrt-2d.toml")),
    ("range-unnormalized", include_str!("../../assets/scenes/range-unnormalized.toml")),
    ("range-normalized", include_str!("../../assets/scenes/range-normalized.toml")),
    ("grid-linear", include_str!("../../assets/scenes/grid-linear.toml")),
    ("grid-linear-2d", include_str!("../../assets/scenes/grid-linear-2d.toml")),
    ("dice", include_str!("../../assets/scenes/dice.toml")),
    ("disk", include_str!("../../assets/scenes/disk.toml")),
    ("cosine-hemisphere", include_str!("../../assets/scenes/cosine-hemisphere.toml")),
    ("quarter-circle", include_str!("../../assets/scenes/quarter-circle.toml")),
    ("importance-sky", include_str!("../../assets/scenes/importance-sky.toml")),
    ("importance", include_str!("../../assets/scenes/importance.toml")),
    ("hard-shadow", include_str!("../../assets/scenes/hard-shadow.toml")),
    ("mistake", include_str!("../../assets/scenes/mistake.toml")),
    ("importance-1d", include_str!("../../assets/scenes/importance-1d.toml")),
    ("canonical-uniform", include_str!("../../assets/scenes/canonical-uniform.toml")),
    ("density-above-one", include_str!("../../assets/scenes/density-above-one.toml")),
    ("curse", include_str!("../../assets/scenes/curse.toml")),
    ("derive-inverse", include_str!("../../assets/scenes/derive-inverse.toml")),
    ("typed-integrand", include_str!("../../assets/scenes/typed-integrand.toml")),
    ("stability", include_str!("../../assets/scenes/stability.toml")),
    ("area", include_str!("../../assets/scenes/area.toml")),
    ("range-probability", include_str!("../../assets/scenes/range-probability.toml")),
    ("moments", include_str!("../../assets/scenes/moments.toml")),
    ("estimator", include_str!("../../assets/scenes/estimator.toml")),
    ("segments", include_str!("../../assets/scenes/segments.toml")),
    ("fair-die", include_str!("../../assets/scenes/fair-die.toml")),
    ("constant-weights", include_str!("../../assets/scenes/constant-weights.toml")),
    ("aliasing", include_str!("../../assets/scenes/aliasing.toml")),
    ("noisy-image", include_str!("../../assets/scenes/noisy-image.toml")),
    ("pseudo-code", include_str!("../../assets/scenes/pseudo-code.toml")),
    ("quarter-circle-area", include_str!("../../assets/scenes/quarter-circle-area.toml")),
    ("intervals", include_str!("../../assets/scenes/intervals.toml")),
    ("residuals", include_str!("../../assets/scenes/residuals.toml")),
];

/// The scene `cargo run --release` shows.
pub const DEFAULT_SCENE: &str = "exponential";
