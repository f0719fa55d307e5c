//! One feature's descriptor values and the two matching costs (paper §3.1, §3.2).

/// The descriptor values of one feature point (one row of the descriptors).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FeatureRow {
    /// `σ(P_i)`, the feature variation, signed by convexity, in `[-1, 1]`.
    pub feature_variation: f64,
    /// `σ(ROL(P_i))`, the variation of the element from the previous feature, in `[0, 1]`.
    pub left_variation: f64,
    /// `σ(ROR(P_i))`, the variation of the element to the next feature, in `[0, 1]`.
    pub right_variation: f64,
    /// `τ(P_i) = (σ(ROL) + σ(ROR)) / 2`, the feature side variation.
    pub side_variation: f64,
    /// `ρ_L`, the length of `ROL` as a fraction of the contour's.
    pub left_size: f64,
    /// `ρ_R`, the length of `ROR` as a fraction of the contour's.
    pub right_size: f64,
    /// `ρ(P_i) = (ρ_L + ρ_R) / 2`, the feature size.
    pub size: f64,
}

impl FeatureRow {
    /// The values in column order (see [`crate::COLUMNS`]).
    #[must_use]
    pub fn to_vec(&self) -> Vec<f64> {
        vec![
            self.feature_variation,
            self.left_variation,
            self.right_variation,
            self.side_variation,
            self.left_size,
            self.right_size,
            self.size,
        ]
    }

    /// The same feature seen on the contour traversed backwards: convexity flips, left and
    /// right swap.
    #[must_use]
    pub fn reversed(&self) -> FeatureRow {
        FeatureRow {
            // `0 - σ` rather than `-σ`: no `-0.0` for a flat point.
            feature_variation: 0.0 - self.feature_variation,
            left_variation: self.right_variation,
            right_variation: self.left_variation,
            side_variation: self.side_variation,
            left_size: self.right_size,
            right_size: self.left_size,
            size: self.size,
        }
    }
}

/// `SimCost(S_i, T_j) = Ψ (ω_σ Δσ + ω_τ Δτ + ω_ρ Δρ)` with `Ψ = max(ρ(S_i), ρ(T_j))`,
/// `Δσ = |σ_S - σ_T|`, `Δτ` and `Δρ` the means of the left and right element differences
/// (paper §3.1). `w` is `[ω_σ, ω_τ, ω_ρ]`. In `[0, 2]` for descriptors in their ranges.
#[must_use]
pub fn similarity_cost(s: &FeatureRow, t: &FeatureRow, w: [f64; 3]) -> f64 {
    let d_sigma = (s.feature_variation - t.feature_variation).abs();
    let d_tau = 0.5
        * ((s.left_variation - t.left_variation).abs()
            + (s.right_variation - t.right_variation).abs());
    let d_rho = 0.5 * ((s.left_size - t.left_size).abs() + (s.right_size - t.right_size).abs());
    s.size.max(t.size) * (w[0] * d_sigma + w[1] * d_tau + w[2] * d_rho)
}

/// `DisCost(P_i) = Φ (ω_σ |σ| + ω_τ |τ| + ω_ρ |ρ|)` with `Φ = ρ(P_i)` (paper §3.2): the price of
/// leaving a feature unmatched. `w` is `[ω_σ, ω_τ, ω_ρ]`.
#[must_use]
pub fn discard_cost(f: &FeatureRow, w: [f64; 3]) -> f64 {
    f.size
        * (w[0] * f.feature_variation.abs() + w[1] * f.side_variation.abs() + w[2] * f.size.abs())
}
