//! Data parallelism for stages and the engine: two computations side by side on rayon's
//! pool when core's `rayon` feature is on (the default), one after the other when it is
//! off. Plugins that call [`join`] follow the engine's setting, and results must not
//! depend on which way it runs.

/// Runs `a` and `b` and returns both results: in parallel on rayon's pool when core's
/// `rayon` feature is on (the default), else `a` then `b`.
///
/// ```
/// use shapemorph_core::parallel::join;
///
/// let (evens, odds) = join(
///     || (0..10).filter(|k| k % 2 == 0).sum::<u32>(),
///     || (0..10).filter(|k| k % 2 == 1).sum::<u32>(),
/// );
/// assert_eq!((evens, odds), (20, 25));
/// ```
pub fn join<A: Send, B: Send>(
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    #[cfg(feature = "rayon")]
    return rayon::join(a, b);
    #[cfg(not(feature = "rayon"))]
    return (a(), b());
}
