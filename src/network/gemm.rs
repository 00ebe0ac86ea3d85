//! `C += A · B` for the training pass ([`super::Backprop`]): `B`'s rows and `C`'s rows are SIMD
//! vectors, `A` is read element by element through two strides (so `Aᵀ` costs nothing), tiled
//! as the forward kernel is, a few rows of `C` × a few vectors of accumulators in registers.

use pulp::Simd;

/// Rows of `C` per tile and vectors per tile: 32 vector registers (AVX-512) hold 4 × 4
/// accumulators with their operands, 16 (AVX2, simd128) 4 × 2.
const MR: usize = 4;

/// `C += A · B` over `rows × depth` of `A` (`A[r][i] = a[r·ars + i·acs]`), `B` `depth` rows of
/// stride `ldb` and `C` `rows` rows of stride `ldc`, each `ldc` wide (multiples of the lanes).
/// Every element of `C` sums its `depth` products in order, from its value on entry.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn gemm<S: Simd>(
    simd: S,
    rows: usize,
    depth: usize,
    a: &[f32],
    ars: usize,
    acs: usize,
    b: &[f32],
    ldb: usize,
    c: &mut [f32],
    ldc: usize,
) {
    let lanes = S::F32_LANES;
    let (b, _) = S::as_simd_f32s(b);
    let (c, _) = S::as_mut_simd_f32s(c);
    let (ldb, ldc) = (ldb / lanes, ldc / lanes);
    let max = if lanes >= 16 { 4 } else { 2 };
    let full = rows / MR * MR;
    let mut v0 = 0;
    while v0 < ldc {
        let nv = (ldc - v0).min(max);
        for r in (0..full).step_by(MR) {
            arms::<S, MR>(simd, nv, depth, a, ars, acs, r, b, ldb, v0, c, ldc);
        }
        for r in full..rows {
            arms::<S, 1>(simd, nv, depth, a, ars, acs, r, b, ldb, v0, c, ldc);
        }
        v0 += nv;
    }
}

/// [`tile`] with `nv` made a constant.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn arms<S: Simd, const R: usize>(
    simd: S,
    nv: usize,
    depth: usize,
    a: &[f32],
    ars: usize,
    acs: usize,
    r0: usize,
    b: &[S::f32s],
    ldb: usize,
    v0: usize,
    c: &mut [S::f32s],
    ldc: usize,
) {
    match nv {
        1 => tile::<S, R, 1>(simd, depth, a, ars, acs, r0, b, ldb, v0, c, ldc),
        2 => tile::<S, R, 2>(simd, depth, a, ars, acs, r0, b, ldb, v0, c, ldc),
        3 => tile::<S, R, 3>(simd, depth, a, ars, acs, r0, b, ldb, v0, c, ldc),
        4 => tile::<S, R, 4>(simd, depth, a, ars, acs, r0, b, ldb, v0, c, ldc),
        _ => unreachable!("invariant: at most 4 vectors per tile"),
    }
}

/// `R` rows × `NV` vectors of `C` from column vector `v0`, accumulated in registers.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn tile<S: Simd, const R: usize, const NV: usize>(
    simd: S,
    depth: usize,
    a: &[f32],
    ars: usize,
    acs: usize,
    r0: usize,
    b: &[S::f32s],
    ldb: usize,
    v0: usize,
    c: &mut [S::f32s],
    ldc: usize,
) {
    // Plain loops, no `array::from_fn`: its closures are not inlined in wasm (a call per
    // depth step, the tile's vectors through memory; the profile in docs/book/src/lab-speed.md),
    // and natively a closure that is not inlined into `with_simd` loses pulp's target features.
    let zero = simd.splat_f32s(0.0);
    let mut acc = [[zero; NV]; R];
    for (r, acc) in acc.iter_mut().enumerate() {
        acc.copy_from_slice(&c[(r0 + r) * ldc + v0..][..NV]);
    }
    for i in 0..depth {
        let mut bv = [zero; NV];
        bv.copy_from_slice(&b[i * ldb + v0..][..NV]);
        for (r, acc) in acc.iter_mut().enumerate() {
            let av = simd.splat_f32s(a[(r0 + r) * ars + i * acs]);
            for j in 0..NV {
                acc[j] = simd.mul_add_e_f32s(av, bv[j], acc[j]);
            }
        }
    }
    for (r, acc) in acc.iter().enumerate() {
        c[(r0 + r) * ldc + v0..][..NV].copy_from_slice(acc);
    }
}
