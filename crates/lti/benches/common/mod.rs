//! The peer-benchmark inputs (`shared/peer-bench/README.md`), regenerated
//! bit-for-bit: SplitMix64, `u01 = (next >> 11) * 2^-53`, `sym = 2 u01 - 1`, the
//! k-th draw filling element k in row-major order.
//!
//! Shared by the benches and the integration tests (`#[path]` include), so both
//! run on exactly the inputs the Python peers were timed on.
#![allow(dead_code)]

use faer::Mat;

/// One SplitMix64 step (state incremented before each output).
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `count` uniform doubles in [-1, 1) from `seed` (both operations exact).
pub fn sym(seed: u64, count: usize) -> Vec<f64> {
    let mut state = seed;
    (0..count)
        .map(|_| {
            let u = (splitmix64(&mut state) >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
            2.0 * u - 1.0
        })
        .collect()
}

/// A `rows x cols` matrix filled row-major from `sym(seed, rows * cols)`.
pub fn sym_mat(seed: u64, rows: usize, cols: usize) -> Mat<f64> {
    let v = sym(seed, rows * cols);
    Mat::from_fn(rows, cols, |i, j| v[i * cols + j])
}

/// `stable_dense(n, seed)`: `sym * sqrt(3/n)`, then 1.5 subtracted on the diagonal.
pub fn stable_dense(n: usize, seed: u64) -> Mat<f64> {
    let s = (3.0 / n as f64).sqrt();
    let v = sym(seed, n * n);
    Mat::from_fn(n, n, |i, j| {
        let x = v[i * n + j] * s;
        if i == j { x - 1.5 } else { x }
    })
}

/// `eig_A_n<n>` of workload eig_dense.
pub fn eig_input(n: usize) -> Mat<f64> {
    stable_dense(n, 1000 + n as u64)
}

/// `(fr_A_n<n>, fr_B_n<n>, fr_C_n<n>)` of workload freqresp (4 inputs, 4 outputs).
pub fn freqresp_input(n: usize) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    let a = stable_dense(n, 2000 + n as u64);
    let b = sym_mat(3000 + n as u64, n, 4);
    let c = sym_mat(4000 + n as u64, 4, n);
    (a, b, c)
}

/// `numpy.logspace(lo, hi, count)` as numpy computes it (`10 ** (lo + k * step)`,
/// last point exactly `hi`); `powf` may differ from numpy's `pow` by an ulp.
pub fn logspace(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let step = (hi - lo) / (count - 1) as f64;
    (0..count)
        .map(|k| {
            let e = if k + 1 == count {
                hi
            } else {
                k as f64 * step + lo
            };
            10f64.powf(e)
        })
        .collect()
}

/// The 2000 frequencies `logspace(-2, 2, 2000)` rad/s of workload freqresp.
pub fn freqresp_omega() -> Vec<f64> {
    logspace(-2.0, 2.0, 2000)
}

/// The matrix as little-endian f64 bytes in row-major order (the peer file format).
pub fn to_le_bytes(m: &Mat<f64>) -> Vec<u8> {
    let mut out = Vec::with_capacity(m.nrows() * m.ncols() * 8);
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            out.extend_from_slice(&m[(i, j)].to_le_bytes());
        }
    }
    out
}
