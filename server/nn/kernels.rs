//! The matrix kernels of the forward and backward passes.

use nalgebra::{DMatrix, DVector};

/// op(a) · op(b), where op transposes when asked, by one `sgemm` on strided views. nalgebra's `*`
/// runs a scalar loop when a side is ≤ 5 (the 4-action output layer, both ways) and copies every
/// `.transpose()`; those were a quarter of a training update.
pub(super) fn matmul(a: &DMatrix<f32>, ta: bool, b: &DMatrix<f32>, tb: bool) -> DMatrix<f32> {
    // column-major: (r, c) at r + c·nrows
    let view = |m: &DMatrix<f32>, t: bool| {
        let (rs, cs) = (1isize, m.nrows() as isize);
        if t {
            (m.ncols(), m.nrows(), cs, rs)
        } else {
            (m.nrows(), m.ncols(), rs, cs)
        }
    };
    let (m, k, rsa, csa) = view(a, ta);
    let (k2, n, rsb, csb) = view(b, tb);
    assert_eq!(k, k2, "matmul: inner dimensions differ");
    let mut c = DMatrix::<f32>::zeros(m, n);
    if m == 0 || n == 0 {
        return c;
    }
    // SAFETY: the pointers and strides describe the three matrices' own buffers, which hold
    // m×k, k×n and m×n elements, and `c` is not aliased
    unsafe {
        matrixmultiply::sgemm(
            m,
            k,
            n,
            1.0,
            a.as_ptr(),
            rsa,
            csa,
            b.as_ptr(),
            rsb,
            csb,
            0.0,
            c.as_mut_ptr(),
            1,
            m as isize,
        );
    }
    c
}

pub(super) fn add_bias(y: &mut DMatrix<f32>, b: &DVector<f32>) {
    for mut col in y.column_iter_mut() {
        col += b;
    }
}
