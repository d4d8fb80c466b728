//! The parameters of the kinds built from two curves (GaussianProduct, PiShape and the two
//! sigmoid combinations), one struct per kind with its fields named as fuzzylite names them,
//! so that code reads the one it needs instead of spelling out all four at every use.

/// GaussianProduct's parameters, in FLL order: the left half of a Gaussian up to `mean_a`,
/// 1 between the means, the right half of another from `mean_b` (MATLAB's gauss2mf).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoGaussians {
    /// Mean of the left Gaussian.
    pub mean_a: f64,
    /// Width of the left Gaussian.
    pub sigma_a: f64,
    /// Mean of the right Gaussian.
    pub mean_b: f64,
    /// Width of the right Gaussian.
    pub sigma_b: f64,
}

/// PiShape's parameters, in FLL order: an S-shape from `bottom_left` up to `top_left`, a
/// plateau, a Z-shape from `top_right` down to `bottom_right` (MATLAB's pimf).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiCorners {
    /// Where the rise starts (membership 0).
    pub bottom_left: f64,
    /// Where the rise ends (membership 1).
    pub top_left: f64,
    /// Where the fall starts (membership 1).
    pub top_right: f64,
    /// Where the fall ends (membership 0).
    pub bottom_right: f64,
}

/// The parameters of SigmoidDifference and SigmoidProduct, in FLL order: a logistic with
/// inflection `left` and slope `rising`, and another with inflection `right` and slope
/// `falling` (MATLAB's dsigmf and psigmf, in another order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLogistics {
    /// Inflection of the first logistic.
    pub left: f64,
    /// Slope of the first logistic.
    pub rising: f64,
    /// Slope of the second logistic.
    pub falling: f64,
    /// Inflection of the second logistic.
    pub right: f64,
}
