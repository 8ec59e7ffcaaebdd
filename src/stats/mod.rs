//! Statistics for validating warps: cell charts and quadrature, chi-square and
//! Kolmogorov-Smirnov tests, and the suite that `warpscope check` runs.

pub mod chi2;
pub mod ks;
pub mod quadrature;
pub mod reference;
pub mod strata;
pub mod suite;
