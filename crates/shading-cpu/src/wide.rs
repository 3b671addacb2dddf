//! Eight `f32` lanes as one vector ([`F32x8`]) and their flags ([`Mask8`]), on an
//! instruction set chosen at run time ([`Isa`]): one 256-bit AVX2 register where the CPU has
//! AVX2 ([`Avx2`]), two SSE2 halves elsewhere on x86-64, plain loops on other targets
//! ([`Baseline`]).
//!
//! The lighting kernel is written on these rather than on loops over `[f32; 8]`: given such
//! loops, the compiler's vectorizer split many of them into 128-bit pieces joined by
//! shuffles (the spot's `cos θ`, five operations, took 45 instructions).
//!
//! Every operation rounds as the scalar one does (no fused multiply-add), so both instruction
//! sets give the same bits.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Sub};

/// Eight `f32`s in memory.
type Lanes = [f32; 8];

/// An instruction set for eight `f32` lanes: its registers and operations. Values of
/// [`F32x8`] and [`Mask8`] carry it (a zero-sized token), so they compile to its
/// instructions.
pub(crate) trait Isa: Copy {
    /// Eight `f32`s.
    type F: Copy;
    /// Eight flags (all bits set, or none), as a float comparison makes them.
    type M: Copy;
    /// `x` in every lane.
    fn splat(self, x: f32) -> Self::F;
    /// The lanes of `x`.
    fn load(self, x: &Lanes) -> Self::F;
    /// The lanes of `v` as an array.
    fn store(self, v: Self::F) -> Lanes;
    /// `a + b`.
    fn add(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a − b`.
    fn sub(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a · b`.
    fn mul(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a / b`.
    fn div(self, a: Self::F, b: Self::F) -> Self::F;
    /// `√a`.
    fn sqrt(self, a: Self::F) -> Self::F;
    /// The lesser of `a` and `b`, and `b` where either is a NaN (x86's rule).
    fn min(self, a: Self::F, b: Self::F) -> Self::F;
    /// The greater of `a` and `b`, and `b` where either is a NaN (x86's rule).
    fn max(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a > b` (false for a NaN).
    fn gt(self, a: Self::F, b: Self::F) -> Self::M;
    /// `a ≥ b` (false for a NaN).
    fn ge(self, a: Self::F, b: Self::F) -> Self::M;
    /// `a < b` (false for a NaN).
    fn lt(self, a: Self::F, b: Self::F) -> Self::M;
    /// `a == b` per lane (false where either is a NaN).
    fn eq(self, a: Self::F, b: Self::F) -> Self::M;
    /// Both flags.
    fn and(self, a: Self::M, b: Self::M) -> Self::M;
    /// Either flag.
    fn or(self, a: Self::M, b: Self::M) -> Self::M;
    /// The flags not set.
    fn not(self, m: Self::M) -> Self::M;
    /// `−a`: `a` with its sign bit flipped.
    fn neg(self, a: Self::F) -> Self::F;
    /// No flag set.
    fn none(self) -> Self::M;
    /// `a` where `m` is set, else `b` (bit for bit).
    fn select(self, m: Self::M, a: Self::F, b: Self::F) -> Self::F;
    /// The flags, lane `i` in bit `i`.
    fn bits(self, m: Self::M) -> u32;
    /// The lanes of `v` whose bit is set in `bits` (`< 256`), in order, then lane 0's.
    fn compress(self, v: Self::F, bits: u32) -> Self::F;
    /// [`Isa::compress`] rotated up by `at` (`< 8`) lanes: kept lane `j` in lane
    /// `(at + j) mod 8`.
    fn compress_at(self, v: Self::F, bits: u32, at: usize) -> Self::F;
}

/// For each set of lanes (bit `i` for lane `i`), the lanes in it in order, then lane 0s: what
/// [`Isa::compress`] gathers.
pub(crate) static KEPT_LANES: [[u32; 8]; 256] = kept_lanes();

/// For each rotation `at`, the lane each lane takes its value from: `(i − at) mod 8` (what
/// [`Isa::compress_at`] applies to [`KEPT_LANES`]).
pub(crate) static ROTATED_LANES: [[u32; 8]; 8] = {
    let mut table = [[0; 8]; 8];
    let mut at = 0;
    while at < 8 {
        let mut lane = 0;
        while lane < 8 {
            table[at][lane] = ((lane + 8 - at) % 8) as u32;
            lane += 1;
        }
        at += 1;
    }
    table
};

/// [`KEPT_LANES`], computed at compile time.
const fn kept_lanes() -> [[u32; 8]; 256] {
    let mut table = [[0; 8]; 256];
    let mut bits = 0;
    while bits < 256 {
        let (mut lane, mut kept) = (0, 0);
        while lane < 8 {
            if bits >> lane & 1 == 1 {
                table[bits][kept] = lane as u32;
                kept += 1;
            }
            lane += 1;
        }
        bits += 1;
    }
    table
}

/// Eight `f32` lanes on the instruction set `I`.
#[derive(Clone, Copy)]
pub(crate) struct F32x8<I: Isa> {
    v: I::F,
    isa: I,
}

/// Eight lane flags on the instruction set `I`.
#[derive(Clone, Copy)]
pub(crate) struct Mask8<I: Isa> {
    m: I::M,
    isa: I,
}

impl<I: Isa> F32x8<I> {
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(isa: I, x: f32) -> Self {
        Self { v: isa.splat(x), isa }
    }

    /// The lanes of `x`.
    #[inline(always)]
    pub fn load(isa: I, x: &Lanes) -> Self {
        Self { v: isa.load(x), isa }
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> Lanes {
        self.isa.store(self.v)
    }

    /// The instruction set.
    #[inline(always)]
    pub fn isa(self) -> I {
        self.isa
    }

    /// `x` in every lane, on this vector's instruction set.
    #[inline(always)]
    pub fn splat_like(self, x: f32) -> Self {
        Self::splat(self.isa, x)
    }

    /// `√x` per lane.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Self { v: self.isa.sqrt(self.v), ..self }
    }

    /// The lesser of each lane and `other`'s, `other`'s where either is a NaN.
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        Self { v: self.isa.min(self.v, other.v), ..self }
    }

    /// The greater of each lane and `other`'s, `other`'s where either is a NaN.
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        Self { v: self.isa.max(self.v, other.v), ..self }
    }

    /// The lanes whose bit is set in `bits` (lane `i` in bit `i`, `bits < 256`), moved down in
    /// order; lane 0's after them.
    #[inline(always)]
    pub fn kept(self, bits: u32) -> Self {
        Self { v: self.isa.compress(self.v, bits), ..self }
    }

    /// [`F32x8::kept`] from lane `at` (`< 8`) on, wrapping: the kept lane `j` in lane
    /// `(at + j) mod 8`, the others lane 0's. (A queue of `at` lanes takes them after its
    /// own, the ones past lane 7 starting the next.)
    #[inline(always)]
    pub fn kept_at(self, bits: u32, at: usize) -> Self {
        Self { v: self.isa.compress_at(self.v, bits, at), ..self }
    }

    /// The lanes greater than `other`'s.
    #[inline(always)]
    pub fn gt(self, other: Self) -> Mask8<I> {
        Mask8 { m: self.isa.gt(self.v, other.v), isa: self.isa }
    }

    /// The lanes at least `other`'s.
    #[inline(always)]
    pub fn ge(self, other: Self) -> Mask8<I> {
        Mask8 { m: self.isa.ge(self.v, other.v), isa: self.isa }
    }

    /// The lanes less than `other`'s.
    #[inline(always)]
    pub fn lt(self, other: Self) -> Mask8<I> {
        Mask8 { m: self.isa.lt(self.v, other.v), isa: self.isa }
    }

    /// The lanes equal to `other`'s.
    #[inline(always)]
    pub fn eq(self, other: Self) -> Mask8<I> {
        Mask8 { m: self.isa.eq(self.v, other.v), isa: self.isa }
    }
}

impl<I: Isa> Mask8<I> {
    /// No lane set.
    #[inline(always)]
    pub fn none(isa: I) -> Self {
        Self { m: isa.none(), isa }
    }

    /// `a` in the lanes set, `b` in the others.
    #[inline(always)]
    pub fn select(self, a: F32x8<I>, b: F32x8<I>) -> F32x8<I> {
        F32x8 { v: self.isa.select(self.m, a.v, b.v), isa: self.isa }
    }

    /// This mask's lanes and those not set in `other`.
    #[inline(always)]
    pub fn or_not(self, other: Self) -> Self {
        Self { m: self.isa.or(self.m, self.isa.not(other.m)), ..self }
    }

    /// The lanes set, lane `i` in bit `i`.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        self.isa.bits(self.m)
    }

    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.bits() != 0
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident) => {
        impl<I: Isa> $trait for F32x8<I> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                Self { v: self.isa.$method(self.v, other.v), ..self }
            }
        }
    };
}
binary!(Add, add);
binary!(Sub, sub);
binary!(Mul, mul);
binary!(Div, div);

impl<I: Isa> Neg for F32x8<I> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self { v: self.isa.neg(self.v), ..self }
    }
}

impl<I: Isa> BitAnd for Mask8<I> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, other: Self) -> Self {
        Self { m: self.isa.and(self.m, other.m), ..self }
    }
}

impl<I: Isa> BitOr for Mask8<I> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, other: Self) -> Self {
        Self { m: self.isa.or(self.m, other.m), ..self }
    }
}

/// The instruction set every CPU of the target has: two SSE2 halves on x86-64, plain loops
/// elsewhere.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Baseline;

/// AVX2's 256-bit registers: a token that only exists where the CPU has AVX2
/// ([`Avx2::detect`]).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(());

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// The token, where the CPU has AVX2.
    #[inline(always)]
    pub fn detect() -> Option<Self> {
        std::arch::is_x86_feature_detected!("avx2").then_some(Self(()))
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{Avx2, Baseline, Isa, Lanes};
    use std::arch::x86_64::*;

    // SAFETY (every `unsafe` block of this impl): the intrinsics need AVX or AVX2, and an
    // `Avx2` exists only where `Avx2::detect` found AVX2 (which implies AVX); the loads and
    // stores are unaligned ones of whole arrays.
    #[allow(unsafe_code)]
    impl Isa for Avx2 {
        type F = __m256;
        type M = __m256;
        #[inline(always)]
        fn splat(self, x: f32) -> __m256 {
            unsafe { _mm256_set1_ps(x) }
        }
        #[inline(always)]
        fn load(self, x: &Lanes) -> __m256 {
            unsafe { _mm256_loadu_ps(x.as_ptr()) }
        }
        #[inline(always)]
        fn store(self, v: __m256) -> Lanes {
            let mut out = [0.0; 8];
            unsafe { _mm256_storeu_ps(out.as_mut_ptr(), v) };
            out
        }
        #[inline(always)]
        fn add(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_add_ps(a, b) }
        }
        #[inline(always)]
        fn sub(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_sub_ps(a, b) }
        }
        #[inline(always)]
        fn mul(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_mul_ps(a, b) }
        }
        #[inline(always)]
        fn div(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_div_ps(a, b) }
        }
        #[inline(always)]
        fn sqrt(self, a: __m256) -> __m256 {
            unsafe { _mm256_sqrt_ps(a) }
        }
        #[inline(always)]
        fn min(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_min_ps(a, b) }
        }
        #[inline(always)]
        fn max(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_max_ps(a, b) }
        }
        #[inline(always)]
        fn gt(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(a, b) }
        }
        #[inline(always)]
        fn ge(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(a, b) }
        }
        #[inline(always)]
        fn lt(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(a, b) }
        }
        #[inline(always)]
        fn eq(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_cmp_ps::<_CMP_EQ_OQ>(a, b) }
        }
        #[inline(always)]
        fn and(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_and_ps(a, b) }
        }
        #[inline(always)]
        fn or(self, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_or_ps(a, b) }
        }
        #[inline(always)]
        fn not(self, m: __m256) -> __m256 {
            unsafe { _mm256_xor_ps(m, _mm256_castsi256_ps(_mm256_set1_epi32(-1))) }
        }
        #[inline(always)]
        fn neg(self, a: __m256) -> __m256 {
            unsafe { _mm256_xor_ps(a, _mm256_set1_ps(-0.0)) }
        }
        #[inline(always)]
        fn none(self) -> __m256 {
            unsafe { _mm256_setzero_ps() }
        }
        #[inline(always)]
        fn select(self, m: __m256, a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_blendv_ps(b, a, m) }
        }
        #[inline(always)]
        fn bits(self, m: __m256) -> u32 {
            unsafe { _mm256_movemask_ps(m) as u32 }
        }
        #[inline(always)]
        fn compress(self, v: __m256, bits: u32) -> __m256 {
            let order = &super::KEPT_LANES[bits as usize & 255];
            unsafe { _mm256_permutevar8x32_ps(v, _mm256_loadu_si256(order.as_ptr() as *const __m256i)) }
        }
        #[inline(always)]
        fn compress_at(self, v: __m256, bits: u32, at: usize) -> __m256 {
            let order = &super::KEPT_LANES[bits as usize & 255];
            let rotation = &super::ROTATED_LANES[at & 7];
            unsafe {
                let order = _mm256_loadu_si256(order.as_ptr() as *const __m256i);
                let rotation = _mm256_loadu_si256(rotation.as_ptr() as *const __m256i);
                _mm256_permutevar8x32_ps(v, _mm256_permutevar8x32_epi32(order, rotation))
            }
        }
    }

    /// Applies a two-operand SSE2 intrinsic to both halves.
    macro_rules! halves {
        ($f:ident, $a:expr, $b:expr) => {
            [$f($a[0], $b[0]), $f($a[1], $b[1])]
        };
    }

    // SAFETY (every `unsafe` block of this impl): SSE2 is in the x86-64 baseline; the loads
    // and stores are unaligned ones within whole arrays.
    #[allow(unsafe_code)]
    impl Isa for Baseline {
        type F = [__m128; 2];
        type M = [__m128; 2];
        #[inline(always)]
        fn splat(self, x: f32) -> [__m128; 2] {
            unsafe { [_mm_set1_ps(x); 2] }
        }
        #[inline(always)]
        fn load(self, x: &Lanes) -> [__m128; 2] {
            unsafe { [_mm_loadu_ps(x.as_ptr()), _mm_loadu_ps(x.as_ptr().add(4))] }
        }
        #[inline(always)]
        fn store(self, v: [__m128; 2]) -> Lanes {
            let mut out = [0.0; 8];
            unsafe {
                _mm_storeu_ps(out.as_mut_ptr(), v[0]);
                _mm_storeu_ps(out.as_mut_ptr().add(4), v[1]);
            }
            out
        }
        #[inline(always)]
        fn add(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_add_ps, a, b) }
        }
        #[inline(always)]
        fn sub(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_sub_ps, a, b) }
        }
        #[inline(always)]
        fn mul(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_mul_ps, a, b) }
        }
        #[inline(always)]
        fn div(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_div_ps, a, b) }
        }
        #[inline(always)]
        fn sqrt(self, a: [__m128; 2]) -> [__m128; 2] {
            unsafe { [_mm_sqrt_ps(a[0]), _mm_sqrt_ps(a[1])] }
        }
        #[inline(always)]
        fn min(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_min_ps, a, b) }
        }
        #[inline(always)]
        fn max(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_max_ps, a, b) }
        }
        #[inline(always)]
        fn gt(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_cmpgt_ps, a, b) }
        }
        #[inline(always)]
        fn ge(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_cmpge_ps, a, b) }
        }
        #[inline(always)]
        fn lt(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_cmplt_ps, a, b) }
        }
        #[inline(always)]
        fn eq(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_cmpeq_ps, a, b) }
        }
        #[inline(always)]
        fn and(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_and_ps, a, b) }
        }
        #[inline(always)]
        fn or(self, a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_or_ps, a, b) }
        }
        #[inline(always)]
        fn not(self, m: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_xor_ps, m, [_mm_castsi128_ps(_mm_set1_epi32(-1)); 2]) }
        }
        #[inline(always)]
        fn neg(self, a: [__m128; 2]) -> [__m128; 2] {
            unsafe { halves!(_mm_xor_ps, a, [_mm_set1_ps(-0.0); 2]) }
        }
        #[inline(always)]
        fn none(self) -> [__m128; 2] {
            unsafe { [_mm_setzero_ps(); 2] }
        }
        #[inline(always)]
        fn select(self, m: [__m128; 2], a: [__m128; 2], b: [__m128; 2]) -> [__m128; 2] {
            // SSE2 has no blend: (m & a) | (!m & b).
            let half = |h: usize| unsafe { _mm_or_ps(_mm_and_ps(m[h], a[h]), _mm_andnot_ps(m[h], b[h])) };
            [half(0), half(1)]
        }
        #[inline(always)]
        fn bits(self, m: [__m128; 2]) -> u32 {
            unsafe { (_mm_movemask_ps(m[0]) | _mm_movemask_ps(m[1]) << 4) as u32 }
        }
        #[inline(always)]
        fn compress(self, v: [__m128; 2], bits: u32) -> [__m128; 2] {
            let (lanes, order) = (self.store(v), &super::KEPT_LANES[bits as usize & 255]);
            self.load(&order.map(|i| lanes[i as usize]))
        }
        #[inline(always)]
        fn compress_at(self, v: [__m128; 2], bits: u32, at: usize) -> [__m128; 2] {
            let (lanes, order) = (self.store(v), &super::KEPT_LANES[bits as usize & 255]);
            let rotation = &super::ROTATED_LANES[at & 7];
            self.load(&rotation.map(|j| lanes[order[j as usize] as usize]))
        }
    }
}

/// Other targets: loops over the lanes, left to the compiler's vectorizer.
#[cfg(not(target_arch = "x86_64"))]
mod portable {
    use super::{Baseline, Isa, Lanes};

    /// A flag as its float's bits: all set, or none.
    fn flag(b: bool) -> f32 {
        f32::from_bits(if b { u32::MAX } else { 0 })
    }

    impl Isa for Baseline {
        type F = Lanes;
        type M = Lanes;
        #[inline(always)]
        fn splat(self, x: f32) -> Lanes {
            [x; 8]
        }
        #[inline(always)]
        fn load(self, x: &Lanes) -> Lanes {
            *x
        }
        #[inline(always)]
        fn store(self, v: Lanes) -> Lanes {
            v
        }
        #[inline(always)]
        fn add(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| a[i] + b[i])
        }
        #[inline(always)]
        fn sub(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| a[i] - b[i])
        }
        #[inline(always)]
        fn mul(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| a[i] * b[i])
        }
        #[inline(always)]
        fn div(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| a[i] / b[i])
        }
        #[inline(always)]
        fn sqrt(self, a: Lanes) -> Lanes {
            a.map(f32::sqrt)
        }
        #[inline(always)]
        fn min(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| if a[i] < b[i] { a[i] } else { b[i] })
        }
        #[inline(always)]
        fn max(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| if a[i] > b[i] { a[i] } else { b[i] })
        }
        #[inline(always)]
        fn gt(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| flag(a[i] > b[i]))
        }
        #[inline(always)]
        fn ge(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| flag(a[i] >= b[i]))
        }
        #[inline(always)]
        fn lt(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| flag(a[i] < b[i]))
        }
        #[inline(always)]
        fn eq(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| flag(a[i] == b[i]))
        }
        #[inline(always)]
        fn and(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| f32::from_bits(a[i].to_bits() & b[i].to_bits()))
        }
        #[inline(always)]
        fn or(self, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| f32::from_bits(a[i].to_bits() | b[i].to_bits()))
        }
        #[inline(always)]
        fn not(self, m: Lanes) -> Lanes {
            m.map(|m| f32::from_bits(!m.to_bits()))
        }
        #[inline(always)]
        fn neg(self, a: Lanes) -> Lanes {
            a.map(|a| -a)
        }
        #[inline(always)]
        fn none(self) -> Lanes {
            [0.0; 8]
        }
        #[inline(always)]
        fn select(self, m: Lanes, a: Lanes, b: Lanes) -> Lanes {
            std::array::from_fn(|i| if m[i].to_bits() != 0 { a[i] } else { b[i] })
        }
        #[inline(always)]
        fn bits(self, m: Lanes) -> u32 {
            (0..8).fold(0, |bits, i| bits | (m[i].to_bits() >> 31) << i)
        }
        #[inline(always)]
        fn compress(self, v: Lanes, bits: u32) -> Lanes {
            super::KEPT_LANES[bits as usize & 255].map(|i| v[i as usize])
        }
        #[inline(always)]
        fn compress_at(self, v: Lanes, bits: u32, at: usize) -> Lanes {
            let order = &super::KEPT_LANES[bits as usize & 255];
            super::ROTATED_LANES[at & 7].map(|j| v[order[j as usize] as usize])
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Lanes a vector holds.
    const LANES: usize = 8;

    /// Eight lanes of special values (signed zeros, one and its neighbours, infinities, NaN,
    /// the smallest normal) and random ones, many times over.
    pub(crate) fn lane_sets() -> Vec<Lanes> {
        let mut random = crate::test_numbers(0x9e37_79b9_7f4a_7c15);
        let special = [
            0.0,
            -0.0,
            1.0,
            f32::from_bits(1.0f32.to_bits() + 1),
            f32::from_bits(1.0f32.to_bits() - 1),
            -1.0,
            0.5,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MIN_POSITIVE,
            1e-30,
        ];
        (0..400)
            .map(|_| {
                std::array::from_fn(|_| {
                    let r = random();
                    if r < 0.5 {
                        special[(random() * special.len() as f32) as usize % special.len()]
                    } else {
                        random() * 4.0 - 2.0
                    }
                })
            })
            .collect()
    }

    /// Each lane of `got` is `expected` of the lanes, bit for bit (any NaN for a NaN).
    fn assert_lanes(got: Lanes, expected: impl Fn(usize) -> f32, what: &str) {
        for (i, &got) in got.iter().enumerate() {
            let expected = expected(i);
            let same = got.to_bits() == expected.to_bits() || (got.is_nan() && expected.is_nan());
            assert!(same, "{what}, lane {i}: {got:?} ({:#x}) vs {expected:?}", got.to_bits());
        }
    }

    /// Every operation of `isa` against its scalar definition, over special and random lanes.
    fn check_operations<I: Isa>(isa: I) {
        let sets = lane_sets();
        for (k, pair) in sets.windows(2).enumerate() {
            let (a, b) = (pair[0], pair[1]);
            let (x, y) = (F32x8::load(isa, &a), F32x8::load(isa, &b));
            assert_lanes(x.to_array(), |i| a[i], "load");
            assert_lanes(F32x8::splat(isa, b[3]).to_array(), |_| b[3], "splat");
            assert_lanes((x + y).to_array(), |i| a[i] + b[i], "add");
            assert_lanes((x - y).to_array(), |i| a[i] - b[i], "sub");
            assert_lanes((x * y).to_array(), |i| a[i] * b[i], "mul");
            assert_lanes((x / y).to_array(), |i| a[i] / b[i], "div");
            assert_lanes(x.sqrt().to_array(), |i| a[i].sqrt(), "sqrt");
            assert_lanes((-x).to_array(), |i| -a[i], "neg");
            // x86's rule: the second operand where either is a NaN (and of equal zeros).
            assert_lanes(x.min(y).to_array(), |i| if a[i] < b[i] { a[i] } else { b[i] }, "min");
            assert_lanes(x.max(y).to_array(), |i| if a[i] > b[i] { a[i] } else { b[i] }, "max");
            let bits = |f: &dyn Fn(usize) -> bool| (0..LANES).fold(0, |bits, i| bits | u32::from(f(i)) << i);
            assert_eq!(x.gt(y).bits(), bits(&|i| a[i] > b[i]), "gt {a:?} {b:?}");
            assert_eq!(x.ge(y).bits(), bits(&|i| a[i] >= b[i]), "ge {a:?} {b:?}");
            assert_eq!(x.lt(y).bits(), bits(&|i| a[i] < b[i]), "lt {a:?} {b:?}");
            assert_eq!(x.eq(y).bits(), bits(&|i| a[i] == b[i]), "eq {a:?} {b:?}");
            // A lane against itself: equal unless a NaN.
            assert_eq!(x.eq(x).bits(), bits(&|i| !a[i].is_nan()), "eq {a:?}");
            // Masks of a pattern that changes with k, combined.
            let pattern = F32x8::load(isa, &std::array::from_fn(|i| ((k >> i) & 1) as f32));
            let (m, n) = (pattern.gt(x.splat_like(0.5)), x.lt(y));
            let (mb, nb) = (m.bits(), n.bits());
            assert_eq!(mb, (k & 0xff) as u32);
            assert_eq!((m & n).bits(), mb & nb);
            assert_eq!((m | n).bits(), mb | nb);
            assert_eq!(m.or_not(n).bits(), (mb | !nb) & 0xff);
            assert_eq!(Mask8::none(isa).bits(), 0);
            assert_eq!(m.any(), mb != 0);
            assert_lanes(m.select(x, y).to_array(), |i| if mb >> i & 1 == 1 { a[i] } else { b[i] }, "select");
            let kept: Vec<f32> = (0..LANES).filter(|&i| mb >> i & 1 == 1).map(|i| a[i]).collect();
            assert_lanes(x.kept(mb).to_array(), |j| kept.get(j).copied().unwrap_or(a[0]), "kept");
            for at in 0..LANES {
                let expected = |i: usize| kept.get((i + LANES - at) % LANES).copied().unwrap_or(a[0]);
                assert_lanes(x.kept_at(mb, at).to_array(), expected, "kept_at");
            }
        }
    }

    #[test]
    fn the_baseline_operations_are_their_scalar_definitions() {
        check_operations(Baseline);
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_operations_are_their_scalar_definitions() {
        match Avx2::detect() {
            Some(isa) => check_operations(isa),
            None => eprintln!("skipped: this CPU has no AVX2"),
        }
    }
}
