//! # fosmc-kernels — the inner loops of the fractional operators
//!
//! The inner loops of `fosmc`'s fractional operators — direct sums, the far sums of a block, exponential
//! modes — compiled three times, for AVX-512, AVX2 and the x86-64 baseline (SSE2), and chosen once per call
//! by run-time CPU detection. Every variant performs the same IEEE operations in the same order (sixteen
//! accumulators for the direct sums, one chain of fused multiply-adds per output for the far sums, eight
//! accumulators for the exponential modes; no other fused multiply-add, which Rust never forms on its
//! own), so the results are bit-identical whatever the CPU; only the vector width changes.
//!
//! They live in a crate of their own because of one `unsafe`: calling a `#[target_feature]` function, each
//! call guarded by `is_x86_feature_detected!` for exactly those features (AVX-512F or AVX2, each with
//! FMA). The control library itself forbids `unsafe` (`#![forbid(unsafe_code)]`); the project's `unsafe`
//! lives in the FFI layers and here, where it can be audited in one page. It is worth it for the paired
//! direct sums: a controller sample of FISMSC took 1.75 µs with AVX-512 against 3.5 µs with SSE2
//! (fastest of three criterion rounds side by side); the exponential modes gain nothing measurable. A CPU
//! without FMA (x86-64 before 2013) runs the far sums through libm's software `fma`: the same bits, several
//! times slower.

/// Independent accumulators of one direct sum: lag j goes to accumulator j mod `LANES`. Sixteen (two
/// AVX-512 registers, four AVX2 ones) rather than eight, because a sum over a history that fits in L1 is
/// bound by the latency of its addition chains, not by the loads: the paired sum over 1000 lags took
/// 0.55× the time of the eight-chain loop, and 0.75× over 5000 lags, where the L2 bandwidth starts to
/// bound it (`reproduce`'s histories grow to 5000; a micro-benchmark side by side on this machine).
const LANES: usize = 16;

/// The fixed tree that combines the accumulators: lanes i and i + 8, then the eight-lane tree.
#[inline(always)]
fn combine(acc: &[f64; LANES]) -> f64 {
    let a = |i: usize| acc[i] + acc[i + 8];
    ((a(0) + a(4)) + (a(1) + a(5))) + ((a(2) + a(6)) + (a(3) + a(7)))
}

/// `Σ_j w[j] · newest_last[len-1-j]`: the convolution of the weights with the history read newest-first
/// (`w.len() ≥ newest_last.len()`). [`LANES`] independent accumulators over the full chunks, combined in
/// a fixed tree, then the lags of the last partial chunk in order.
#[inline(always)]
fn dot_reversed_body(w: &[f64], newest_last: &[f64]) -> f64 {
    let mut acc = [0.0f64; LANES];
    let tail = accumulate(&mut acc, w, newest_last);
    combine(&acc) + tail
}

/// The loop of [`dot_reversed_body`] into `acc` (lag j of `newest_last` into accumulator j mod [`LANES`],
/// the weights from `w[0]`), returning the sum of the last partial chunk's lags in order.
#[inline(always)]
fn accumulate(acc: &mut [f64; LANES], w: &[f64], newest_last: &[f64]) -> f64 {
    let n = newest_last.len();
    let w = &w[..n];
    let wc = w.chunks_exact(LANES);
    let hc = newest_last.rchunks_exact(LANES);
    let (wr, hr) = (wc.remainder(), hc.remainder());
    for (a, b) in wc.zip(hc) {
        for i in 0..LANES {
            acc[i] += a[i] * b[LANES - 1 - i];
        }
    }
    // hr holds the oldest samples (the front of the history); wr the largest lags.
    let mut tail = 0.0;
    for (i, a) in wr.iter().enumerate() {
        tail += a * hr[hr.len() - 1 - i];
    }
    tail
}

/// `dot_reversed_body(w, older ++ [x])` without the concatenation: the newest chunk (x and the 15
/// newest of `older`) from a copy on the stack, then the rest of `older` in place, so that a window of
/// any length is summed as if `x` had been pushed onto it — the same operations in the same order.
#[inline(always)]
fn dot_reversed_pushed_body(w: &[f64], older: &[f64], x: f64) -> f64 {
    let mut head = [0.0f64; LANES];
    let Some(split) = older.len().checked_sub(LANES - 1) else {
        head[..older.len()].copy_from_slice(older);
        head[older.len()] = x;
        return dot_reversed_body(w, &head[..older.len() + 1]);
    };
    head[..LANES - 1].copy_from_slice(&older[split..]);
    head[LANES - 1] = x;
    let mut acc = [0.0f64; LANES];
    for i in 0..LANES {
        acc[i] += w[i] * head[LANES - 1 - i];
    }
    let tail = accumulate(&mut acc, &w[LANES..=older.len()], &older[..split]);
    combine(&acc) + tail
}

/// [`dot_reversed_pushed_body`] of two histories of one length (each sum exactly as alone; see
/// [`dot_reversed_pair_body`]).
#[inline(always)]
fn dot_reversed_pair_pushed_body(w: &[f64], first: &[f64], second: &[f64], x: [f64; 2]) -> [f64; 2] {
    let n = first.len();
    let second = &second[..n];
    let mut head = [[0.0f64; LANES]; 2];
    let Some(split) = n.checked_sub(LANES - 1) else {
        head[0][..n].copy_from_slice(first);
        head[1][..n].copy_from_slice(second);
        (head[0][n], head[1][n]) = (x[0], x[1]);
        return dot_reversed_pair_body(w, &head[0][..n + 1], &head[1][..n + 1]);
    };
    head[0][..LANES - 1].copy_from_slice(&first[split..]);
    head[1][..LANES - 1].copy_from_slice(&second[split..]);
    (head[0][LANES - 1], head[1][LANES - 1]) = (x[0], x[1]);
    let mut acc = [[0.0f64; LANES]; 2];
    for i in 0..LANES {
        acc[0][i] += w[i] * head[0][LANES - 1 - i];
        acc[1][i] += w[i] * head[1][LANES - 1 - i];
    }
    let tail = accumulate_pair(&mut acc, &w[LANES..=n], &first[..split], &second[..split]);
    [0, 1].map(|k| combine(&acc[k]) + tail[k])
}

/// Two [`dot_reversed_body`] sums with the same weights over two histories of one length, interleaved so
/// that twice as many independent accumulator chains run at once and the weights are loaded once. Each
/// sum performs exactly the operations of [`dot_reversed_body`], in its order.
#[inline(always)]
fn dot_reversed_pair_body(w: &[f64], first: &[f64], second: &[f64]) -> [f64; 2] {
    let mut acc = [[0.0f64; LANES]; 2];
    let tail = accumulate_pair(&mut acc, w, first, second);
    // (Written as a map: with a two-element array literal here, LLVM vectorized the loop above with
    // 128-bit registers only, at half the speed; checked in the disassembly.)
    [0, 1].map(|k| combine(&acc[k]) + tail[k])
}

/// The loop of [`dot_reversed_pair_body`] into `acc` (see [`accumulate`]).
#[inline(always)]
fn accumulate_pair(acc: &mut [[f64; LANES]; 2], w: &[f64], first: &[f64], second: &[f64]) -> [f64; 2] {
    let n = first.len();
    let (w, second) = (&w[..n], &second[..n]);
    let wc = w.chunks_exact(LANES);
    let (hc, gc) = (first.rchunks_exact(LANES), second.rchunks_exact(LANES));
    let (wr, hr, gr) = (wc.remainder(), hc.remainder(), gc.remainder());
    for ((a, b), c) in wc.zip(hc).zip(gc) {
        for i in 0..LANES {
            acc[0][i] += a[i] * b[LANES - 1 - i];
            acc[1][i] += a[i] * c[LANES - 1 - i];
        }
    }
    let mut tail = [0.0f64; 2];
    for (i, a) in wr.iter().enumerate() {
        tail[0] += a * hr[hr.len() - 1 - i];
        tail[1] += a * gr[gr.len() - 1 - i];
    }
    tail
}

/// Samples per block of far sums: at the first sample of each block, one pass over the history gives every
/// sample of the block the contribution of the lags that reach back before the block (see [`far_sums`]).
pub const BLOCK: usize = 64;

/// `out[b] = Σ_{i<m} w[m + b - i] · history[i]` for `b` in `0..BLOCK` (`m = history.len()`,
/// `w.len() ≥ m + BLOCK`): what the whole history contributes to the sums of the next [`BLOCK`] samples.
/// Each output is one chain of fused multiply-adds over `i` ascending (the oldest sample, with the smallest
/// weight, first); `G` outputs are accumulated per pass over the history, so that they stay in registers.
/// The order of every output's chain does not depend on `G`, and a fused multiply-add is exact whatever
/// the CPU (the AVX variants' instruction, the baseline's libm `fma`), so every variant gives the same
/// bits. Fusing halves the arithmetic of this compute-bound loop (0.76× the time of a whole paired
/// 5000-sample run, side by side).
#[inline(always)]
fn far_sums_body<const G: usize>(w: &[f64], history: &[f64], out: &mut [f64; BLOCK]) {
    let m = history.len();
    for g in (0..BLOCK).step_by(G) {
        let mut acc = [0.0f64; G];
        // Sample i (oldest first) meets the weights w[m - i + g ..][..G]: windows newest-start first.
        let windows = w[1 + g..m + g + G].windows(G).rev();
        for (x, win) in history.iter().zip(windows) {
            let win: &[f64; G] = win.try_into().expect("windows of G");
            for b in 0..G {
                acc[b] = win[b].mul_add(*x, acc[b]);
            }
        }
        out[g..g + G].copy_from_slice(&acc);
    }
}

/// Two [`far_sums_body`] blocks with the same weights over two histories of one length, the weights loaded
/// once; each output performs exactly the operations of [`far_sums_body`], in its order.
#[inline(always)]
fn far_sums_pair_body<const G: usize>(w: &[f64], first: &[f64], second: &[f64], out: [&mut [f64; BLOCK]; 2]) {
    let m = first.len();
    let second = &second[..m];
    let [out_first, out_second] = out;
    for g in (0..BLOCK).step_by(G) {
        let mut acc = [[0.0f64; G]; 2];
        let windows = w[1 + g..m + g + G].windows(G).rev();
        for ((x, y), win) in first.iter().zip(second).zip(windows) {
            let win: &[f64; G] = win.try_into().expect("windows of G");
            for b in 0..G {
                acc[0][b] = win[b].mul_add(*x, acc[0][b]);
                acc[1][b] = win[b].mul_add(*y, acc[1][b]);
            }
        }
        out_first[g..g + G].copy_from_slice(&acc[0]);
        out_second[g..g + G].copy_from_slice(&acc[1]);
    }
}

/// The exponential modes of `fast.rs`: `y_k ← (y_k - d_k y_k) + x` for every k, then `Σ_k c_k y_k`
/// (eight accumulators over k mod 8 for the full chunks, then the rest in order).
#[inline(always)]
fn modes_body(d: &[f64], c: &[f64], y: &mut [f64], x: f64) -> f64 {
    let n = y.len();
    let (d, c) = (&d[..n], &c[..n]);
    let mut acc = [0.0f64; 8];
    let mut yc = y.chunks_exact_mut(8);
    let (mut dc, mut cc) = (d.chunks_exact(8), c.chunks_exact(8));
    for ((yv, dv), cv) in (&mut yc).zip(&mut dc).zip(&mut cc) {
        for i in 0..8 {
            let v = (yv[i] - dv[i] * yv[i]) + x;
            yv[i] = v;
            acc[i] += cv[i] * v;
        }
    }
    let mut tail = 0.0;
    for ((yv, dv), cv) in yc.into_remainder().iter_mut().zip(dc.remainder()).zip(cc.remainder()) {
        let v = (*yv - dv * *yv) + x;
        *yv = v;
        tail += cv * v;
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// Which instruction set the machine has (detected once, cached by std).
#[derive(Clone, Copy)]
enum Isa {
    #[cfg(target_arch = "x86_64")]
    Avx512,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    Baseline,
}

#[inline]
fn isa() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        // Both with FMA (every AVX-512 CPU has it; the far sums fuse).
        if std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("fma") {
            return Isa::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            return Isa::Avx2;
        }
    }
    Isa::Baseline
}

macro_rules! dispatch {
    ($body:ident, $avx512:ident, $avx2:ident, ($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        dispatch!($body, $body, $avx512, $avx2, ($($arg: $ty),*) -> $ret);
    };
    // A body per instruction set (the far sums keep as many outputs in registers as the set has room for).
    ($body512:path, $body2:path, $avx512:ident, $avx2:ident, ($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,fma")]
        fn $avx512($($arg: $ty),*) -> $ret {
            $body512($($arg),*)
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        fn $avx2($($arg: $ty),*) -> $ret {
            $body2($($arg),*)
        }
    };
}

dispatch!(dot_reversed_body, dot_reversed_avx512, dot_reversed_avx2, (w: &[f64], newest_last: &[f64]) -> f64);
dispatch!(dot_reversed_pair_body, dot_reversed_pair_avx512, dot_reversed_pair_avx2, (w: &[f64], first: &[f64], second: &[f64]) -> [f64; 2]);
dispatch!(dot_reversed_pushed_body, dot_reversed_pushed_avx512, dot_reversed_pushed_avx2, (w: &[f64], older: &[f64], x: f64) -> f64);
dispatch!(dot_reversed_pair_pushed_body, dot_reversed_pair_pushed_avx512, dot_reversed_pair_pushed_avx2, (w: &[f64], first: &[f64], second: &[f64], x: [f64; 2]) -> [f64; 2]);
dispatch!(modes_body, modes_avx512, modes_avx2, (d: &[f64], c: &[f64], y: &mut [f64], x: f64) -> f64);
// Outputs per pass: all 64 (eight AVX-512 registers per history) or 16 (four AVX2 ones), 8 with SSE2.
dispatch!(far_sums_body::<64>, far_sums_body::<16>, far_sums_avx512, far_sums_avx2, (w: &[f64], history: &[f64], out: &mut [f64; BLOCK]) -> ());
dispatch!(far_sums_pair_body::<64>, far_sums_pair_body::<16>, far_sums_pair_avx512, far_sums_pair_avx2, (w: &[f64], first: &[f64], second: &[f64], out: [&mut [f64; BLOCK]; 2]) -> ());

/// `Σ_j w[j] · newest_last[len-1-j]` (see `dot_reversed_body`); the same bits on every CPU.
#[inline]
pub fn dot_reversed(w: &[f64], newest_last: &[f64]) -> f64 {
    match isa() {
        // SAFETY: the CPU has the instruction set the function was compiled for (detected above).
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { dot_reversed_avx512(w, newest_last) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { dot_reversed_avx2(w, newest_last) },
        Isa::Baseline => dot_reversed_body(w, newest_last),
    }
}

/// `[dot_reversed(w, first), dot_reversed(w, second)]`, bit for bit, in one interleaved pass
/// (`first.len() == second.len()`).
#[inline]
pub fn dot_reversed_pair(w: &[f64], first: &[f64], second: &[f64]) -> [f64; 2] {
    match isa() {
        // SAFETY: as in `dot_reversed`.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { dot_reversed_pair_avx512(w, first, second) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { dot_reversed_pair_avx2(w, first, second) },
        Isa::Baseline => dot_reversed_pair_body(w, first, second),
    }
}

/// `dot_reversed(w, older ++ [x])`, bit for bit, without building the concatenation: the value a sum
/// would have if `x` were pushed onto the history, read without changing it (`w.len() > older.len()`).
#[inline]
pub fn dot_reversed_pushed(w: &[f64], older: &[f64], x: f64) -> f64 {
    match isa() {
        // SAFETY: as in `dot_reversed`.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { dot_reversed_pushed_avx512(w, older, x) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { dot_reversed_pushed_avx2(w, older, x) },
        Isa::Baseline => dot_reversed_pushed_body(w, older, x),
    }
}

/// `[dot_reversed_pushed(w, first, x[0]), dot_reversed_pushed(w, second, x[1])]`, bit for bit, in one
/// interleaved pass (`first.len() == second.len()`).
#[inline]
pub fn dot_reversed_pair_pushed(w: &[f64], first: &[f64], second: &[f64], x: [f64; 2]) -> [f64; 2] {
    match isa() {
        // SAFETY: as in `dot_reversed`.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { dot_reversed_pair_pushed_avx512(w, first, second, x) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { dot_reversed_pair_pushed_avx2(w, first, second, x) },
        Isa::Baseline => dot_reversed_pair_pushed_body(w, first, second, x),
    }
}

/// `out[b] = Σ_{i<m} w[m + b - i] · history[i]` for every `b < BLOCK` (`m = history.len()`): the part of
/// the sums of samples `m .. m + BLOCK` that reaches back before sample `m` (see `far_sums_body`); the same
/// bits on every CPU. Panics if `w.len() < m + BLOCK`.
#[inline]
pub fn far_sums(w: &[f64], history: &[f64], out: &mut [f64; BLOCK]) {
    assert!(w.len() >= history.len() + BLOCK, "far_sums: {} weights for a history of {}", w.len(), history.len());
    match isa() {
        // SAFETY: as in `dot_reversed`.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { far_sums_avx512(w, history, out) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { far_sums_avx2(w, history, out) },
        Isa::Baseline => far_sums_body::<8>(w, history, out),
    }
}

/// `far_sums(w, first, out[0])` and `far_sums(w, second, out[1])`, bit for bit, in one pass
/// (`first.len() == second.len()`).
#[inline]
pub fn far_sums_pair(w: &[f64], first: &[f64], second: &[f64], out: [&mut [f64; BLOCK]; 2]) {
    assert!(w.len() >= first.len() + BLOCK, "far_sums_pair: {} weights for a history of {}", w.len(), first.len());
    assert_eq!(first.len(), second.len(), "far_sums_pair: histories of different lengths");
    match isa() {
        // SAFETY: as in `dot_reversed`.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { far_sums_pair_avx512(w, first, second, out) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { far_sums_pair_avx2(w, first, second, out) },
        Isa::Baseline => far_sums_pair_body::<8>(w, first, second, out),
    }
}

/// Update the exponential modes with `x` and return `Σ_k c_k y_k` (see `modes_body`).
#[inline]
pub fn update_modes(d: &[f64], c: &[f64], y: &mut [f64], x: f64) -> f64 {
    match isa() {
        // SAFETY: as in `dot_reversed`.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { modes_avx512(d, c, y, x) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { modes_avx2(d, c, y, x) },
        Isa::Baseline => modes_body(d, c, y, x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The order of summation the doc comments state, written out plainly: lag j into accumulator
    /// j mod 16 over the full chunks, the tree, then the lags of the partial chunk in order.
    fn documented_order(w: &[f64], newest_last: &[f64]) -> f64 {
        let n = newest_last.len();
        let full = n / LANES * LANES;
        let mut acc = [0.0f64; LANES];
        for j in 0..full {
            acc[j % LANES] += w[j] * newest_last[n - 1 - j];
        }
        let a: Vec<f64> = (0..8).map(|i| acc[i] + acc[i + 8]).collect();
        let mut sum = ((a[0] + a[4]) + (a[1] + a[5])) + ((a[2] + a[6]) + (a[3] + a[7]));
        let mut tail = 0.0;
        for j in full..n {
            tail += w[j] * newest_last[n - 1 - j];
        }
        sum += tail;
        sum
    }

    #[test]
    fn the_sum_runs_in_the_documented_order() {
        let data: Vec<f64> = (0..600).map(|j| ((j as f64) * 0.7312).sin() * (1.0 + (j % 7) as f64)).collect();
        for n in 0..300 {
            let (w, h) = (&data[..n], &data[300..300 + n]);
            assert_eq!(dot_reversed(w, h).to_bits(), documented_order(w, h).to_bits(), "n = {n}");
        }
    }

    /// The far sums in the order their doc comment states: each output one chain of fused multiply-adds
    /// over the history, oldest sample first.
    fn far_documented_order(w: &[f64], history: &[f64]) -> [f64; BLOCK] {
        let m = history.len();
        let mut out = [0.0; BLOCK];
        for (b, o) in out.iter_mut().enumerate() {
            for (i, x) in history.iter().enumerate() {
                *o = w[m + b - i].mul_add(*x, *o);
            }
        }
        out
    }

    /// Every variant of the far sums (64, 16 and 8 outputs per pass, single and paired) gives the bits of
    /// the documented order, for histories of every length 0..200 (every partial pass).
    #[test]
    fn far_sums_run_in_the_documented_order_on_every_variant() {
        let data: Vec<f64> = (0..800).map(|j| ((j as f64) * 0.7312).sin() * (1.0 + (j % 7) as f64)).collect();
        let bits = |v: &[f64; BLOCK]| v.map(f64::to_bits);
        for m in 0..200 {
            let (w, h, g) = (&data[..m + BLOCK], &data[300..300 + m], &data[550..550 + m]);
            let expected = bits(&far_documented_order(w, h));
            let mut out = [0.0; BLOCK];
            far_sums(w, h, &mut out);
            assert_eq!(bits(&out), expected, "m = {m}");
            let mut out8 = [0.0; BLOCK];
            far_sums_body::<8>(w, h, &mut out8);
            assert_eq!(bits(&out8), expected, "8 per pass, m = {m}");
            let (mut p, mut q) = ([0.0; BLOCK], [0.0; BLOCK]);
            far_sums_pair(w, h, g, [&mut p, &mut q]);
            assert_eq!([bits(&p), bits(&q)], [expected, bits(&far_documented_order(w, g))], "pair, m = {m}");
            #[cfg(target_arch = "x86_64")]
            {
                if std::arch::is_x86_feature_detected!("avx2") {
                    let mut out16 = [0.0; BLOCK];
                    // SAFETY: detected.
                    unsafe { far_sums_avx2(w, h, &mut out16) };
                    assert_eq!(bits(&out16), expected, "AVX2, m = {m}");
                    let (mut p2, mut q2) = ([0.0; BLOCK], [0.0; BLOCK]);
                    unsafe { far_sums_pair_avx2(w, h, g, [&mut p2, &mut q2]) };
                    assert_eq!([bits(&p2), bits(&q2)], [bits(&p), bits(&q)], "AVX2 pair, m = {m}");
                }
            }
        }
    }

    /// Too few weights for the block is refused with a message, not read out of bounds.
    #[test]
    #[should_panic(expected = "far_sums: 70 weights for a history of 10")]
    fn far_sums_need_the_blocks_weights() {
        far_sums(&[0.5; 70], &[1.0; 10], &mut [0.0; BLOCK]);
    }

    /// Every compiled variant gives the same bits as the baseline on the same inputs, and the paired sum
    /// the bits of two single sums (rough data, every length 0..300 so that every remainder path runs).
    #[test]
    fn every_variant_gives_the_same_bits() {
        let data: Vec<f64> = (0..600).map(|j| ((j as f64) * 0.7312).sin() * (1.0 + (j % 7) as f64)).collect();
        for n in 0..300 {
            let (w, h) = (&data[..n], &data[300..300 + n]);
            let base = dot_reversed_body(w, h).to_bits();
            assert_eq!(dot_reversed(w, h).to_bits(), base, "n = {n}");
            let g = &data[200..200 + n];
            let pair = dot_reversed_pair(w, h, g).map(f64::to_bits);
            assert_eq!(pair, [base, dot_reversed_body(w, g).to_bits()], "pair, n = {n}");
            assert_eq!(dot_reversed_pair_body(w, h, g).map(f64::to_bits), pair);
            let d: Vec<f64> = data[..n].iter().map(|v| v.abs() / 8.0).collect();
            let (mut y1, mut y2) = (data[100..100 + n].to_vec(), data[100..100 + n].to_vec());
            let a = modes_body(&d, &data[200..200 + n], &mut y1, 0.37);
            let b = update_modes(&d, &data[200..200 + n], &mut y2, 0.37);
            assert_eq!(a.to_bits(), b.to_bits(), "n = {n}");
            assert!(y1.iter().zip(&y2).all(|(p, q)| p.to_bits() == q.to_bits()));
            #[cfg(target_arch = "x86_64")]
            {
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: detected.
                    assert_eq!(unsafe { dot_reversed_avx2(w, h) }.to_bits(), base);
                    let mut y3 = data[100..100 + n].to_vec();
                    assert_eq!(unsafe { modes_avx2(&d, &data[200..200 + n], &mut y3, 0.37) }.to_bits(), a.to_bits());
                }
            }
        }
    }

    /// The pushed sums are the sums over the history with the sample appended, bit for bit, on every
    /// variant, whatever the length (below, at and above one chunk of lanes, with a partial last chunk),
    /// paired or not; -0.0 as the new sample included.
    #[test]
    fn pushed_sums_are_the_sums_of_the_extended_history() {
        let data: Vec<f64> = (0..600).map(|j| ((j as f64) * 0.4177).cos() * (1.0 + (j % 5) as f64)).collect();
        for n in 0..200 {
            for x in [0.73, -0.0] {
                let (w, h, g) = (&data[..n + 1], &data[300..300 + n], &data[100..100 + n]);
                let extended = |older: &[f64], x: f64| -> Vec<f64> { older.iter().copied().chain([x]).collect() };
                let want =
                    [dot_reversed_body(w, &extended(h, x)).to_bits(), dot_reversed_body(w, &extended(g, -x)).to_bits()];
                assert_eq!(dot_reversed_pushed(w, h, x).to_bits(), want[0], "n = {n}");
                assert_eq!(dot_reversed_pushed_body(w, h, x).to_bits(), want[0], "baseline, n = {n}");
                assert_eq!(dot_reversed_pair_pushed(w, h, g, [x, -x]).map(f64::to_bits), want, "pair, n = {n}");
                assert_eq!(
                    dot_reversed_pair_pushed_body(w, h, g, [x, -x]).map(f64::to_bits),
                    want,
                    "baseline pair, n = {n}"
                );
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                    // SAFETY: detected.
                    assert_eq!(unsafe { dot_reversed_pushed_avx2(w, h, x) }.to_bits(), want[0]);
                    assert_eq!(unsafe { dot_reversed_pair_pushed_avx2(w, h, g, [x, -x]) }.map(f64::to_bits), want);
                }
            }
        }
    }
}
