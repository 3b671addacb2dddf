//! Where the crate chooses AVX2 at run time ([`with_avx2!`](crate::with_avx2)), asks for
//! memory ahead of use ([`prefetch_lines`]) and names the rasterizer's x86-64 vector
//! instructions (the lane helpers: [`sign_bits`], [`inside_edges`], [`depth_test_less`], the
//! blends); with `wide.rs` (the lighting kernel's vectors), its only `unsafe` calls. The lane
//! types ([`Lanes`], [`Mask`]) live here, a leaf: the lighting over lanes (`light_lanes.rs`)
//! and the rasterizer use them.

/// Pixels shaded together.
pub const LANES: usize = 8;

/// One `f32` per lane.
pub type Lanes = [f32; LANES];

/// One flag per lane: all bits set (`u32::MAX`) or none; a `u32` rather than a `bool`, so
/// that it is a vector compare's own result and needs no packing.
pub type Mask = [u32; LANES];

/// Asks the CPU to start loading the cache lines of `value` (a hint: it reads nothing the
/// program sees and cannot fault), where the order of the loads is one no hardware
/// prefetcher follows, such as a bin's triangles.
#[inline(always)]
pub fn prefetch_lines<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let start = value as *const T as *const i8;
        for line in (0..std::mem::size_of::<T>()).step_by(64) {
            // SAFETY: `_mm_prefetch` needs SSE, which every x86-64 CPU has (it is in the
            // baseline target); a prefetch of any address is harmless, and these are in
            // `value`.
            #[allow(unsafe_code)]
            unsafe {
                _mm_prefetch::<_MM_HINT_T0>(start.wrapping_add(line));
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}

/// The sign bits of a mask's lanes, lane `i` in bit `i` (one `movmskps` per four lanes on
/// x86-64, where a loop of shifts and ORs compiles to a chain of shuffles).
#[inline(always)]
pub fn sign_bits(mask: &Mask) -> u32 {
    #[cfg(target_arch = "x86_64")]
    {
        let half = |h: usize| {
            // SAFETY: SSE2 is in the x86-64 baseline; `half_i` reads within `mask`.
            #[allow(unsafe_code)]
            unsafe {
                sse::_mm_movemask_ps(sse::_mm_castsi128_ps(sse::half_i(mask, h))) as u32
            }
        };
        half(0) | half(1) << 4
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        mask.iter().enumerate().fold(0, |bits, (i, &m)| bits | (m >> 31) << i)
    }
}

/// The lanes inside three edges: `u32::MAX` where every `e[k] + offsets[k][i]` (wrapping) is
/// non-negative and `within[i]` is set, else 0.
///
/// This and the other lane helpers below are written with SSE2 intrinsics on x86-64: as
/// plain loops over lanes, inlined in a kernel, the compiler's vectorizer spreads their
/// masks over scalar registers and lane shuffles.
#[inline(always)]
pub fn inside_edges(e: [i32; 3], offsets: &[[i32; LANES]; 3], within: &Mask) -> Mask {
    let mut out = [0; LANES];
    #[cfg(target_arch = "x86_64")]
    for h in 0..2 {
        // SAFETY: SSE2 is in the x86-64 baseline; the loads and the store stay within their
        // arrays (`half_*` take half 0 or 1 of eight lanes).
        #[allow(unsafe_code)]
        unsafe {
            use sse::*;
            let edge = |k: usize| _mm_add_epi32(_mm_set1_epi32(e[k]), half_i(&offsets[k], h));
            let signs = _mm_or_si128(_mm_or_si128(edge(0), edge(1)), edge(2));
            let inside = _mm_andnot_si128(_mm_srai_epi32::<31>(signs), half_i(within, h));
            store_half_i(&mut out, h, inside);
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    for i in 0..LANES {
        let signs = (0..3).fold(0, |signs, k| signs | e[k].wrapping_add(offsets[k][i]));
        out[i] = !((signs >> 31) as u32) & within[i];
    }
    out
}

/// Depth test "less" of the `covered` lanes of `z` against `depth`, in place: the lanes
/// that pass (`u32::MAX`) take their `z`.
#[inline(always)]
pub fn depth_test_less(z: &Lanes, covered: &Mask, depth: &mut [f32; LANES]) -> Mask {
    let mut passed = [0; LANES];
    #[cfg(target_arch = "x86_64")]
    for h in 0..2 {
        // SAFETY: SSE2 is in the x86-64 baseline; the loads and stores stay within their
        // arrays.
        #[allow(unsafe_code)]
        unsafe {
            use sse::*;
            let (z, old) = (half_f(z, h), half_f(depth, h));
            let nearer = _mm_and_ps(_mm_cmplt_ps(z, old), _mm_castsi128_ps(half_i(covered, h)));
            store_half_f(depth, h, _mm_or_ps(_mm_and_ps(nearer, z), _mm_andnot_ps(nearer, old)));
            store_half_i(&mut passed, h, _mm_castps_si128(nearer));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    for i in 0..LANES {
        let nearer = z[i] < depth[i] && covered[i] != 0;
        passed[i] = if nearer { u32::MAX } else { 0 };
        depth[i] = if nearer { z[i] } else { depth[i] };
    }
    passed
}

/// Lane `i` of `new` where `mask[i]` is set, else of `old` (floats, bit for bit).
#[inline(always)]
pub fn blend_f32(mask: &Mask, new: &Lanes, old: &Lanes) -> Lanes {
    let mut out = [0.0; LANES];
    #[cfg(target_arch = "x86_64")]
    for h in 0..2 {
        // SAFETY: SSE2 is in the x86-64 baseline; the loads and the store stay within their
        // arrays.
        #[allow(unsafe_code)]
        unsafe {
            use sse::*;
            let mask = _mm_castsi128_ps(half_i(mask, h));
            let (new, old) = (half_f(new, h), half_f(old, h));
            store_half_f(&mut out, h, _mm_or_ps(_mm_and_ps(mask, new), _mm_andnot_ps(mask, old)));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    for i in 0..LANES {
        out[i] = if mask[i] != 0 { new[i] } else { old[i] };
    }
    out
}

/// Lane `i` of `new` where `mask[i]` is set, else of `old`.
#[inline(always)]
pub fn blend(mask: &Mask, new: &[u32; LANES], old: &[u32; LANES]) -> [u32; LANES] {
    let mut out = [0; LANES];
    for i in 0..LANES {
        out[i] = new[i] & mask[i] | old[i] & !mask[i];
    }
    out
}

/// Half-vector loads and stores of eight lanes (SSE2).
#[cfg(target_arch = "x86_64")]
mod sse {
    pub use std::arch::x86_64::*;

    /// Lanes `4h..4h + 4` of `a` (`h` is 0 or 1).
    ///
    /// # Safety
    /// `h < 2`.
    #[inline(always)]
    #[allow(unsafe_code)]
    pub unsafe fn half_i<T: Copy>(a: &[T; 8], h: usize) -> __m128i {
        debug_assert!(h < 2 && size_of::<T>() == 4);
        unsafe { _mm_loadu_si128(a.as_ptr().add(4 * h) as *const __m128i) }
    }

    /// Lanes `4h..4h + 4` of `a` (`h` is 0 or 1).
    ///
    /// # Safety
    /// `h < 2`.
    #[inline(always)]
    #[allow(unsafe_code)]
    pub unsafe fn half_f(a: &[f32; 8], h: usize) -> __m128 {
        debug_assert!(h < 2);
        unsafe { _mm_loadu_ps(a.as_ptr().add(4 * h)) }
    }

    /// Stores `v` into lanes `4h..4h + 4` of `a`.
    ///
    /// # Safety
    /// `h < 2`.
    #[inline(always)]
    #[allow(unsafe_code)]
    pub unsafe fn store_half_i<T: Copy>(a: &mut [T; 8], h: usize, v: __m128i) {
        debug_assert!(h < 2 && size_of::<T>() == 4);
        unsafe { _mm_storeu_si128(a.as_mut_ptr().add(4 * h) as *mut __m128i, v) }
    }

    /// Stores `v` into lanes `4h..4h + 4` of `a`.
    ///
    /// # Safety
    /// `h < 2`.
    #[inline(always)]
    #[allow(unsafe_code)]
    pub unsafe fn store_half_f(a: &mut [f32; 8], h: usize, v: __m128) {
        debug_assert!(h < 2);
        unsafe { _mm_storeu_ps(a.as_mut_ptr().add(4 * h), v) }
    }
}

/// Defines a function that runs `$body` (an `#[inline(always)]` function of the same
/// arguments) compiled for AVX2 where the CPU has it, and compiled for the baseline (SSE2 on
/// x86-64) elsewhere. `[$($decl)*]` are the generic parameters as declared, `[$($use)*]` as
/// passed on. Written `=> $body(isa)`, the body also takes the instruction set's token
/// ([`crate::wide::Avx2`] or [`crate::wide::Baseline`]) first. This macro holds the crate's
/// `unsafe` calls of `target_feature` functions.
#[macro_export]
#[doc(hidden)]
macro_rules! with_avx2 {
    // `$body(isa)`: the body's first generic parameter is an instruction set
    // ([`crate::wide::Isa`]) and its first argument that set's token.
    (
        $(#[$attr:meta])*
        $vis:vis fn $name:ident [$($decl:tt)*] [$($use:tt)*] ($($arg:ident : $ty:ty),* $(,)?) $(-> $ret:ty)? => $body:ident(isa)
    ) => {
        $(#[$attr])*
        $vis fn $name<$($decl)*>($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2<$($decl)*>(isa: $crate::wide::Avx2, $($arg: $ty),*) $(-> $ret)? {
                    $body::<$crate::wide::Avx2, $($use)*>(isa, $($arg),*)
                }
                if let Some(isa) = $crate::wide::Avx2::detect() {
                    // SAFETY: the only requirement of a `target_feature` function is that
                    // the CPU has the feature, which the token proves.
                    #[allow(unsafe_code)]
                    unsafe {
                        return avx2::<$($use)*>(isa, $($arg),*);
                    }
                }
            }
            $body::<$crate::wide::Baseline, $($use)*>($crate::wide::Baseline, $($arg),*)
        }
    };
    (
        $(#[$attr:meta])*
        $vis:vis fn $name:ident [$($decl:tt)*] [$($use:tt)*] ($($arg:ident : $ty:ty),* $(,)?) $(-> $ret:ty)? => $body:ident
    ) => {
        $(#[$attr])*
        $vis fn $name<$($decl)*>($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2<$($decl)*>($($arg: $ty),*) $(-> $ret)? {
                    $body::<$($use)*>($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the only requirement of a `target_feature` function is that
                    // the CPU has the feature, checked just above.
                    #[allow(unsafe_code)]
                    unsafe {
                        return avx2::<$($use)*>($($arg),*);
                    }
                }
            }
            $body::<$($use)*>($($arg),*)
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wide::tests::lane_sets;

    fn mask_of(f: impl Fn(usize) -> bool) -> Mask {
        std::array::from_fn(|i| if f(i) { u32::MAX } else { 0 })
    }

    #[test]
    fn sign_bits_and_blends_take_each_lane_as_it_is() {
        let sets = lane_sets();
        for (k, pair) in sets.windows(2).enumerate() {
            let mask = mask_of(|i| (k >> i) & 1 == 1 || pair[0][i].is_nan());
            let bits = (0..LANES).fold(0, |bits, i| bits | ((mask[i] >> 31) << i));
            assert_eq!(sign_bits(&mask), bits);
            let blended = blend_f32(&mask, &pair[0], &pair[1]);
            for i in 0..LANES {
                let expected = if mask[i] != 0 { pair[0][i] } else { pair[1][i] };
                assert_eq!(blended[i].to_bits(), expected.to_bits(), "lane {i}");
            }
            let (new, old) = (pair[0].map(f32::to_bits), pair[1].map(f32::to_bits));
            let expected: [u32; LANES] = std::array::from_fn(|i| if mask[i] != 0 { new[i] } else { old[i] });
            assert_eq!(blend(&mask, &new, &old), expected);
        }
    }

    #[test]
    fn the_edge_and_depth_tests_are_their_scalar_definitions() {
        let mut random = crate::test_numbers(0x2545_f491_4f6c_dd1d);
        let mut int = || ((random() * 2.0 - 1.0) * i32::MAX as f32) as i32;
        let sets = lane_sets();
        for (k, z) in sets.iter().enumerate() {
            let within = mask_of(|i| ((k * 7) >> i) & 1 == 0);
            let e = [int(), int(), int()];
            let offsets: [[i32; LANES]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| int()));
            let inside = mask_of(|i| within[i] != 0 && (0..3).all(|j| e[j].wrapping_add(offsets[j][i]) >= 0));
            assert_eq!(inside_edges(e, &offsets, &within), inside);
            let old = sets[(k + 1) % sets.len()];
            let mut depth = old;
            let passed = depth_test_less(z, &within, &mut depth);
            assert_eq!(passed, mask_of(|i| within[i] != 0 && z[i] < old[i]));
            for i in 0..LANES {
                let expected = if passed[i] != 0 { z[i] } else { old[i] };
                assert_eq!(depth[i].to_bits(), expected.to_bits(), "lane {i}");
            }
        }
    }
}
