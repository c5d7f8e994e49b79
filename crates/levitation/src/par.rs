//! Parallel evaluation over points.

use rayon::prelude::*;

use crate::error::LevitationError;

/// Point count from which the batch field functions go parallel (rayon).
pub const PARALLEL_MIN_POINTS: usize = 4096;
const CHUNK: usize = 1024;

/// `out[n] = f(points[n])`, in parallel chunks for large inputs; the first
/// error (in point order) is returned. `points.len() == out.len()`.
pub(crate) fn for_each_point<F>(
    points: &[[f64; 3]],
    out: &mut [[f64; 3]],
    f: F,
) -> Result<(), LevitationError>
where
    F: Fn([f64; 3]) -> Result<[f64; 3], LevitationError> + Sync,
{
    for_each_chunk(points, out, |ps, os| {
        for (p, o) in ps.iter().zip(os.iter_mut()) {
            *o = f(*p)?;
        }
        Ok(())
    })
}

/// `f(points chunk, matching out chunk)` over consecutive chunks of up to
/// [`CHUNK`] points, in parallel for inputs of [`PARALLEL_MIN_POINTS`] or
/// more; `f` must return the first error of its chunk (in point order), and
/// the first error over all chunks is returned. `points.len() == out.len()`.
pub(crate) fn for_each_chunk<F>(
    points: &[[f64; 3]],
    out: &mut [[f64; 3]],
    f: F,
) -> Result<(), LevitationError>
where
    F: Fn(&[[f64; 3]], &mut [[f64; 3]]) -> Result<(), LevitationError> + Sync,
{
    if points.len() < PARALLEL_MIN_POINTS {
        return f(points, out);
    }
    let results: Vec<Result<(), LevitationError>> = points
        .par_chunks(CHUNK)
        .zip(out.par_chunks_mut(CHUNK))
        .map(|(ps, os)| f(ps, os))
        .collect();
    results.into_iter().collect()
}
