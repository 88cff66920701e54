//! Four `f64` lanes for the Froude–Krylov evaluator and the hull clip, in two implementations
//! that give the same bits: `wide::f64x4` (any target; on x86-64 built for the baseline, two
//! SSE2 halves) and [`Avx`] (one 256-bit register, taken on x86-64 CPUs that have AVX,
//! detected at run time).
//!
//! Both take the same IEEE operations in the same order (sums of lanes as (l₀ + l₁) + (l₂ + l₃),
//! `min` choosing `self` when the other is not a number, sines, cosines and exponentials by
//! `wide`'s own functions), so within a build a wrench does not depend on which one ran
//! (tested). This module adds no fused multiply–add, for that reason (`wide`'s sine, cosine and
//! exponential use them in a build with the `fma` target feature, in both paths alike).
//!
//! Values are kept in memory as `wide::f64x4`; [`Quad::load`] and [`Quad::store`] move them in
//! and out of the working type.

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Sub};

use wide::f64x4;

/// Four lanes of `f64` and the arithmetic the evaluator and the clip need on them.
pub(crate) trait Quad:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + AddAssign
    + MulAssign
{
    /// All four lanes `x`.
    fn splat(x: f64) -> Self;
    /// The lanes of a stored vector.
    fn load(v: &f64x4) -> Self;
    /// The vector to store.
    fn store(self) -> f64x4;
    /// The lanes as an array.
    fn to_array(self) -> [f64; 4];
    /// |lane|.
    fn abs(self) -> Self;
    /// The smaller lane of each pair (`self` where `o` is not a number).
    fn min(self, o: Self) -> Self;
    /// √lane.
    fn sqrt(self) -> Self;
    /// Whether every lane of `self` is greater than that of `o` (false where one is not a
    /// number).
    fn all_gt(self, o: Self) -> bool;
    /// Bit i set where lane i of `self` is greater than that of `o` (clear where one is not a
    /// number).
    fn gt_bits(self, o: Self) -> u32;
    /// Bit i set where lane i of `self` is at most that of `o` (clear where one is not a
    /// number).
    fn le_bits(self, o: Self) -> u32;
    /// (l₀ + l₁) + (l₂ + l₃).
    fn reduce_add(self) -> f64;
    /// Rows to columns.
    fn transpose(m: [Self; 4]) -> [Self; 4];
    /// (sin, cos) of each lane, by `wide`.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.store().sin_cos();
        (Self::load(&s), Self::load(&c))
    }
    /// e^lane, by `wide`.
    #[inline(always)]
    fn exp(self) -> Self {
        Self::load(&self.store().exp())
    }
}

impl Quad for f64x4 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        f64x4::splat(x)
    }
    #[inline(always)]
    fn load(v: &f64x4) -> Self {
        *v
    }
    #[inline(always)]
    fn store(self) -> f64x4 {
        self
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        f64x4::to_array(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64x4::abs(self)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        f64x4::min(self, o)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64x4::sqrt(self)
    }
    #[inline(always)]
    fn all_gt(self, o: Self) -> bool {
        self.simd_gt(o).all()
    }
    #[inline(always)]
    fn gt_bits(self, o: Self) -> u32 {
        self.simd_gt(o).to_bitmask()
    }
    #[inline(always)]
    fn le_bits(self, o: Self) -> u32 {
        self.simd_le(o).to_bitmask()
    }
    #[inline(always)]
    fn reduce_add(self) -> f64 {
        let a = f64x4::to_array(self);
        (a[0] + a[1]) + (a[2] + a[3])
    }
    #[inline(always)]
    fn transpose(m: [Self; 4]) -> [Self; 4] {
        f64x4::transpose(m)
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx::Avx;

#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::*;
    use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Sub};

    use wide::f64x4;

    use super::Quad;

    /// Four lanes in one AVX register.
    ///
    /// Only ever made on a CPU that has AVX: its users (the Froude–Krylov evaluator and the
    /// hull clip) take this type only through their `unsafe` generic entries, called after
    /// `is_x86_feature_detected!("avx")` (and the tests check it), and nothing else names it.
    /// Its constructors (`splat`, `load`) are safe to call, so this is a rule of the crate
    /// that any new user must keep; debug builds check it.
    /// Every method is `#[inline(always)]`, so in those it is compiled with the AVX caller's
    /// instruction set.
    #[derive(Clone, Copy)]
    pub struct Avx(__m256d);

    // SAFETY (every `unsafe` block below): a value of `Avx` exists only where AVX was detected
    // (see the type's documentation), so the AVX instructions are available; loads and stores
    // go through `[f64; 4]` arrays of the right length.

    macro_rules! binary {
        ($tr:ident, $f:ident, $intr:ident, $atr:ident, $af:ident) => {
            impl $tr for Avx {
                type Output = Avx;
                #[inline(always)]
                fn $f(self, o: Avx) -> Avx {
                    Avx(unsafe { $intr(self.0, o.0) })
                }
            }
            impl $atr for Avx {
                #[inline(always)]
                fn $af(&mut self, o: Avx) {
                    *self = $tr::$f(*self, o);
                }
            }
        };
    }
    binary!(Add, add, _mm256_add_pd, AddAssign, add_assign);
    binary!(Mul, mul, _mm256_mul_pd, MulAssign, mul_assign);

    impl Sub for Avx {
        type Output = Avx;
        #[inline(always)]
        fn sub(self, o: Avx) -> Avx {
            Avx(unsafe { _mm256_sub_pd(self.0, o.0) })
        }
    }

    impl Div for Avx {
        type Output = Avx;
        #[inline(always)]
        fn div(self, o: Avx) -> Avx {
            Avx(unsafe { _mm256_div_pd(self.0, o.0) })
        }
    }

    impl Quad for Avx {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            debug_assert!(
                std::arch::is_x86_feature_detected!("avx"),
                "AVX lanes without AVX"
            );
            Avx(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn load(v: &f64x4) -> Self {
            debug_assert!(
                std::arch::is_x86_feature_detected!("avx"),
                "AVX lanes without AVX"
            );
            Avx(unsafe { _mm256_loadu_pd(v.as_array().as_ptr()) })
        }
        #[inline(always)]
        fn store(self) -> f64x4 {
            // SAFETY: both are four `f64`s in 32 bytes, and every bit pattern is a valid value of
            // either (`f64x4` is plain old data).
            unsafe { std::mem::transmute::<__m256d, f64x4>(self.0) }
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut a = [0.0; 4];
            unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
            a
        }
        #[inline(always)]
        fn abs(self) -> Self {
            Avx(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            // As `wide` (and SSE2's minpd): `self < o ? self : o`, and `self` where `o` is not a
            // number.
            unsafe {
                let m = _mm256_min_pd(self.0, o.0);
                let o_nan = _mm256_cmp_pd::<_CMP_UNORD_Q>(o.0, o.0);
                Avx(_mm256_blendv_pd(m, self.0, o_nan))
            }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            Avx(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn all_gt(self, o: Self) -> bool {
            unsafe { _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0)) == 0b1111 }
        }
        #[inline(always)]
        fn gt_bits(self, o: Self) -> u32 {
            unsafe { _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0)) as u32 }
        }
        #[inline(always)]
        fn le_bits(self, o: Self) -> u32 {
            unsafe { _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0)) as u32 }
        }
        #[inline(always)]
        fn reduce_add(self) -> f64 {
            unsafe {
                let lo = _mm256_castpd256_pd128(self.0);
                let hi = _mm256_extractf128_pd::<1>(self.0);
                // [l₀ + l₁, l₂ + l₃], then their sum.
                let h = _mm_hadd_pd(lo, hi);
                _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)))
            }
        }
        #[inline(always)]
        fn transpose(m: [Self; 4]) -> [Self; 4] {
            unsafe {
                let a = _mm256_unpacklo_pd(m[0].0, m[1].0); // m00 m10 m02 m12
                let b = _mm256_unpackhi_pd(m[0].0, m[1].0); // m01 m11 m03 m13
                let c = _mm256_unpacklo_pd(m[2].0, m[3].0); // m20 m30 m22 m32
                let d = _mm256_unpackhi_pd(m[2].0, m[3].0); // m21 m31 m23 m33
                [
                    Avx(_mm256_permute2f128_pd::<0x20>(a, c)),
                    Avx(_mm256_permute2f128_pd::<0x20>(b, d)),
                    Avx(_mm256_permute2f128_pd::<0x31>(a, c)),
                    Avx(_mm256_permute2f128_pd::<0x31>(b, d)),
                ]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use wide::f64x4;

    use super::Quad;

    /// Each operation of [`super::Avx`] gives the bits of `wide`'s, on ordinary numbers, signed
    /// zeros, infinities and NaNs (the evaluator's results are then the same on every CPU).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_lanes_give_the_bits_of_wide_lanes() {
        use super::Avx;
        if !std::arch::is_x86_feature_detected!("avx") {
            eprintln!("no AVX on this CPU: nothing to compare");
            return;
        }
        let vals = [
            1.5,
            -2.25,
            0.0,
            -0.0,
            1e-300,
            3.7e12,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            0.1,
            -7.0,
            2.0f64.sqrt(),
        ];
        let mut quads: Vec<[f64; 4]> = (0..vals.len())
            .map(|i| [0, 5, 7, 3].map(|k| vals[(i + k) % vals.len()]))
            .collect();
        // Sums whose value depends on the order of the lanes' additions.
        quads.push([1e16, 1.0, -1e16, 1.0]);
        quads.push([1.0, 1e16, 1.0, -1e16]);
        let bits = |a: [f64; 4]| a.map(f64::to_bits);
        let same = |w: f64x4, a: Avx, what: &str| {
            assert_eq!(bits(w.to_array()), bits(a.to_array()), "{what}");
        };
        for x in &quads {
            for y in &quads {
                let (wx, wy) = (f64x4::new(*x), f64x4::new(*y));
                let (ax, ay) = (Avx::load(&wx), Avx::load(&wy));
                same(wx + wy, ax + ay, "add");
                same(wx - wy, ax - ay, "sub");
                same(wx * wy, ax * ay, "mul");
                same(wx / wy, ax / ay, "div");
                same(Quad::min(wx, wy), Quad::min(ax, ay), "min");
                assert_eq!(wx.all_gt(wy), ax.all_gt(ay), "gt {x:?} {y:?}");
                assert_eq!(wx.gt_bits(wy), ax.gt_bits(ay), "gt bits {x:?} {y:?}");
                assert_eq!(wx.le_bits(wy), ax.le_bits(ay), "le bits {x:?} {y:?}");
            }
            let wx = f64x4::new(*x);
            let ax = Avx::load(&wx);
            same(Quad::abs(wx), Quad::abs(ax), "abs");
            same(Quad::sqrt(wx), Quad::sqrt(ax), "sqrt");
            same(Quad::exp(wx), Quad::exp(ax), "exp");
            let (ws, wc) = Quad::sin_cos(wx);
            let (as_, ac) = Quad::sin_cos(ax);
            same(ws, as_, "sin");
            same(wc, ac, "cos");
            assert_eq!(
                Quad::reduce_add(wx).to_bits(),
                Quad::reduce_add(ax).to_bits(),
                "sum {x:?}"
            );
        }
        for k in 0..quads.len() {
            let m = [0, 1, 2, 3].map(|j| quads[(k + j) % quads.len()]);
            let w = Quad::transpose(m.map(f64x4::new));
            let a = Quad::transpose(m.map(|r| Avx::load(&f64x4::new(r))));
            for j in 0..4 {
                same(w[j], a[j], "transpose");
            }
        }
    }
}
