//! Numerical constants shared by the tabulated densities, the quadrature of the check
//! suite and the typed functions.

/// 8-point Gauss-Legendre nodes and weights on [-1, 1].
pub const GAUSS_LEGENDRE_8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_65, 0.362_683_783_378_362),
    (0.183_434_642_495_65, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// `x` as the shorter of its plain and scientific forms, both exact: `1e10` rather than
/// `10000000000`, `-3` and `0.5` as they are. A message then shows a number as a user
/// would have typed it.
pub fn shortest(x: f64) -> String {
    let (plain, scientific) = (format!("{x}"), format!("{x:e}"));
    if scientific.len() < plain.len() { scientific } else { plain }
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_are_shown_in_their_shorter_form() {
        let shown: Vec<String> = [1e10, -3.0, 0.5, 1.25e-7, 4096.0].map(super::shortest).to_vec();
        assert_eq!(shown, ["1e10", "-3", "0.5", "1.25e-7", "4096"]);
    }
}
