//! Two `f64` lanes operated on together: one SSE2 register on x86_64 (part of that
//! architecture's baseline, so always present), a plain pair elsewhere. The double pendulum's
//! equations of motion ((T7.1) of `docs/theory.md`) and the sines and cosines of its two links
//! are written once on this type, lane 0 the inner link and lane 1 the outer: every lane
//! operation is the IEEE operation of the scalar code, so the values are the same to the bit
//! on either backend, in half the arithmetic instructions of two scalar streams.

use std::ops::{Add, Mul, Sub};

/// Scalars and pairs of lanes for the polynomials of [`crate::trig`]: the same formula
/// evaluated on one value or on two side by side.
pub(crate) trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self>
{
    /// Every lane equal to `v`.
    fn splat(v: f64) -> Self;
}

impl Lanes for f64 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
}

#[cfg(target_arch = "x86_64")]
mod backend {
    use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_and_pd, _mm_castsi128_pd, _mm_cvtsd_f64, _mm_loadu_pd, _mm_max_sd,
        _mm_mul_pd, _mm_set1_epi64x, _mm_set1_pd, _mm_set_pd, _mm_shuffle_pd, _mm_storeu_pd,
        _mm_sub_pd, _mm_unpackhi_pd,
    };

    /// Two lanes in one SSE2 register.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct F64x2(__m128d);

    /// Lane-wise operations, each one packed instruction.
    macro_rules! binary {
        ($($name:ident $op:ident),*) => {$(
            #[inline(always)]
            pub(super) fn $name(self, o: Self) -> Self {
                Self(unsafe { $op(self.0, o.0) })
            }
        )*};
    }

    // SAFETY (every `unsafe` block below): the intrinsics need SSE2, which every x86_64
    // processor has (the architecture's baseline, enabled in every build for this target);
    // the loads and stores read and write exactly the two `f64` of the array they are given.
    impl F64x2 {
        /// `[a, b]`.
        #[inline(always)]
        pub(crate) fn new(a: f64, b: f64) -> Self {
            Self(unsafe { _mm_set_pd(b, a) })
        }
        /// `[v, v]`.
        #[inline(always)]
        pub(crate) fn splat(v: f64) -> Self {
            Self(unsafe { _mm_set1_pd(v) })
        }
        /// The lanes of an array.
        #[inline(always)]
        pub(crate) fn load(a: &[f64; 2]) -> Self {
            Self(unsafe { _mm_loadu_pd(a.as_ptr()) })
        }
        /// The lanes as an array.
        #[inline(always)]
        pub(crate) fn to_array(self) -> [f64; 2] {
            let mut out = [0.0; 2];
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        /// `[b, a]` of `[a, b]`.
        #[inline(always)]
        pub(crate) fn swap(self) -> Self {
            Self(unsafe { _mm_shuffle_pd::<1>(self.0, self.0) })
        }
        /// The larger of the two lanes' magnitudes.
        #[inline(always)]
        pub(crate) fn max_abs(self) -> f64 {
            unsafe {
                let mask = _mm_castsi128_pd(_mm_set1_epi64x(i64::MAX));
                let a = _mm_and_pd(self.0, mask);
                _mm_cvtsd_f64(_mm_max_sd(a, _mm_unpackhi_pd(a, a)))
            }
        }
        binary!(add _mm_add_pd, sub _mm_sub_pd, mul _mm_mul_pd);
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod backend {
    /// Two lanes as a pair.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct F64x2([f64; 2]);

    /// Lane-wise operations, each the scalar operation on both lanes.
    macro_rules! binary {
        ($($name:ident $op:tt),*) => {$(
            #[inline(always)]
            pub(super) fn $name(self, o: Self) -> Self {
                Self([self.0[0] $op o.0[0], self.0[1] $op o.0[1]])
            }
        )*};
    }

    impl F64x2 {
        /// `[a, b]`.
        #[inline(always)]
        pub(crate) fn new(a: f64, b: f64) -> Self {
            Self([a, b])
        }
        /// `[v, v]`.
        #[inline(always)]
        pub(crate) fn splat(v: f64) -> Self {
            Self([v, v])
        }
        /// The lanes of an array.
        #[inline(always)]
        pub(crate) fn load(a: &[f64; 2]) -> Self {
            Self(*a)
        }
        /// The lanes as an array.
        #[inline(always)]
        pub(crate) fn to_array(self) -> [f64; 2] {
            self.0
        }
        /// `[b, a]` of `[a, b]`.
        #[inline(always)]
        pub(crate) fn swap(self) -> Self {
            Self([self.0[1], self.0[0]])
        }
        /// The larger of the two lanes' magnitudes.
        #[inline(always)]
        pub(crate) fn max_abs(self) -> f64 {
            self.0[0].abs().max(self.0[1].abs())
        }
        binary!(add +, sub -, mul *);
    }
}

pub(crate) use backend::F64x2;

/// The arithmetic operators on lanes, each the backend's lane-wise operation.
macro_rules! lane_ops {
    ($($trait:ident $method:ident),*) => {$(
        impl $trait for F64x2 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                F64x2::$method(self, o)
            }
        }
    )*};
}

lane_ops!(Add add, Sub sub, Mul mul);

impl Lanes for F64x2 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F64x2::splat(v)
    }
}

#[cfg(test)]
mod tests {
    use super::F64x2;

    #[test]
    fn lanes_are_the_scalar_operations() {
        let (a, b) = (F64x2::new(0.1, -2.5), F64x2::new(3.0, 0.7));
        assert_eq!((a + b).to_array(), [0.1 + 3.0, -2.5 + 0.7]);
        assert_eq!((a - b).to_array(), [0.1 - 3.0, -2.5 - 0.7]);
        assert_eq!((a * b).to_array(), [0.1 * 3.0, -2.5 * 0.7]);
        assert_eq!(a.swap().to_array(), [-2.5, 0.1]);
        assert_eq!(a.max_abs(), 2.5);
        assert_eq!(F64x2::load(&[1.0, 2.0]).to_array(), [1.0, 2.0]);
        assert_eq!(F64x2::splat(4.0).to_array(), [4.0, 4.0]);
    }
}
