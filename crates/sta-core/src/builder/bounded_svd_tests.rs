//! Tests of the bounded SVD: non-finite and ill-scaled matrices end with an error, not a hang.

use super::*;

#[test]
fn non_finite_and_ill_scaled_matrices_end() {
    let bad = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
    assert!(matches!(
        bounded_svd(bad, "test"),
        Err(CoreError::Numerical(_))
    ));
    // entries over 600 orders of magnitude: converges or fails, never spins
    let wide = DMatrix::from_row_slice(3, 3, &[1e300, 1.0, 0.0, 1.0, 1e-300, 1.0, 0.0, 1.0, 1e-10]);
    let _ = bounded_svd(wide, "test");
    let id = bounded_svd(DMatrix::identity(4, 4), "test").unwrap();
    assert!(id.singular_values.iter().all(|&s| (s - 1.0).abs() < 1e-15));
}
