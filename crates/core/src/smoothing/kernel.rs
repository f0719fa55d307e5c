//! The Gaussian kernel of the exact integral and the error function its integrals need.

/// The Gaussian `g(u) = exp(-u² / 2σ²)` of [`smooth_at`], for its integrals over segments.
pub(super) struct Kernel {
    sigma: f64,
    /// `1 / (σ √2)`.
    k: f64,
}

/// What an integral over a segment needs of `g` at one end `u`: `erf(u / σ√2)` and
/// `exp(-u² / 2σ²)`.
#[derive(Clone, Copy)]
pub(super) struct KernelAt {
    erf: f64,
    exp: f64,
}

impl Kernel {
    pub(super) fn new(sigma: f64) -> Kernel {
        Kernel {
            sigma,
            k: 1.0 / (sigma * std::f64::consts::SQRT_2),
        }
    }

    /// `g`'s integrals at `u` (one `exp` serves both).
    pub(super) fn at(&self, u: f64) -> KernelAt {
        let x = u * self.k;
        let exp = (-(x * x)).exp();
        KernelAt {
            erf: erf_with(x, exp),
            exp,
        }
    }

    /// `(∫ g, ∫ u g)` over `u` between the two ends.
    pub(super) fn between(&self, u0: KernelAt, u1: KernelAt) -> (f64, f64) {
        let s = self.sigma;
        let w = s * (0.5 * std::f64::consts::PI).sqrt() * (u1.erf - u0.erf);
        let m = s * s * (u0.exp - u1.exp);
        (w, m)
    }
}

/// The error function, to about 1e-7 (Abramowitz & Stegun 1964, 7.1.26), given
/// `exp(-x²)`.
fn erf_with(x: f64, exp_minus_x2: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - t * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))))
            * exp_minus_x2;
    if x < 0.0 {
        -y
    } else {
        y
    }
}
