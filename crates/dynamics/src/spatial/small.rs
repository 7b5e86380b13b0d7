//! 3-vector and 3x3 products written out.
//!
//! nalgebra's generic products go through column updates (`axcpy`) that,
//! for dual numbers, cost several times their arithmetic: over the
//! planner's nine-direction duals, 43 % of a pass of the RNEA derivatives
//! was spent there (perf, `rnea_derivatives_over_dual9`). Each sum here
//! runs in nalgebra's order (`k = 0, 1, 2`), so on `f64` the results are
//! the same to the last bit.

use super::Scalar;
use nalgebra::{Matrix3, Vector3};

/// `m v`.
#[inline]
pub fn mat3_vec<T: Scalar>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        m[(0, 0)] * v[0] + m[(0, 1)] * v[1] + m[(0, 2)] * v[2],
        m[(1, 0)] * v[0] + m[(1, 1)] * v[1] + m[(1, 2)] * v[2],
        m[(2, 0)] * v[0] + m[(2, 1)] * v[1] + m[(2, 2)] * v[2],
    )
}

/// `m^T v`.
#[inline]
pub fn mat3t_vec<T: Scalar>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        m[(0, 0)] * v[0] + m[(1, 0)] * v[1] + m[(2, 0)] * v[2],
        m[(0, 1)] * v[0] + m[(1, 1)] * v[1] + m[(2, 1)] * v[2],
        m[(0, 2)] * v[0] + m[(1, 2)] * v[1] + m[(2, 2)] * v[2],
    )
}

/// `a b`.
#[inline]
pub fn mat3_mat3<T: Scalar>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::from_fn(|r, c| a[(r, 0)] * b[(0, c)] + a[(r, 1)] * b[(1, c)] + a[(r, 2)] * b[(2, c)])
}

/// `a b^T`.
#[inline]
pub fn mat3_mat3t<T: Scalar>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::from_fn(|r, c| a[(r, 0)] * b[(c, 0)] + a[(r, 1)] * b[(c, 1)] + a[(r, 2)] * b[(c, 2)])
}

/// `a^T b`.
#[inline]
pub fn mat3t_mat3<T: Scalar>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::from_fn(|r, c| a[(0, r)] * b[(0, c)] + a[(1, r)] * b[(1, c)] + a[(2, r)] * b[(2, c)])
}

/// `a x b`.
#[inline]
pub fn cross3<T: Scalar>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_written_out_products_equal_nalgebras_to_the_bit() {
        let a = Matrix3::from_fn(|r, c| ((3 * r + c) as f64 * 0.37).sin() * 1.7);
        let b = Matrix3::from_fn(|r, c| ((r + 5 * c) as f64 * 0.91).cos() / 3.0);
        let v = Vector3::new(0.3, -1.7, 2.9);
        let w = Vector3::new(-0.11, 0.5, 1.0 / 3.0);
        assert_eq!(mat3_vec(&a, &v), a * v);
        assert_eq!(mat3t_vec(&a, &v), a.transpose() * v);
        assert_eq!(mat3_mat3(&a, &b), a * b);
        assert_eq!(mat3_mat3t(&a, &b), a * b.transpose());
        assert_eq!(mat3t_mat3(&a, &b), a.transpose() * b);
        assert_eq!(cross3(&v, &w), v.cross(&w));
    }
}
