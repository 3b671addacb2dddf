//! The one place the crate chooses AVX2 at run time ([`with_avx2!`](crate::with_avx2)), asks
//! for memory ahead of use ([`prefetch_lines`]) and names an x86-64 vector instruction
//! ([`sign_bits`]): its only `unsafe` calls.

use crate::lanes::Mask;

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
        use std::arch::x86_64::{_mm_castsi128_ps, _mm_movemask_ps, _mm_set_epi32};
        let half = |m: &[u32]| {
            // SAFETY: these intrinsics need SSE and SSE2, which every x86-64 CPU has (they
            // are in the baseline target); they read only their arguments.
            #[allow(unsafe_code)]
            unsafe {
                let lanes = _mm_set_epi32(m[3] as i32, m[2] as i32, m[1] as i32, m[0] as i32);
                _mm_movemask_ps(_mm_castsi128_ps(lanes)) as u32
            }
        };
        half(&mask[..4]) | half(&mask[4..]) << 4
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        mask.iter().enumerate().fold(0, |bits, (i, &m)| bits | (m >> 31) << i)
    }
}

/// Defines a function that runs `$body` (an `#[inline(always)]` function of the same
/// arguments) compiled for AVX2 where the CPU has it, and compiled for the baseline (SSE2 on
/// x86-64) elsewhere. `[$($decl)*]` are the generic parameters as declared, `[$($use)*]` as
/// passed on. This macro holds one of the crate's two `unsafe` calls.
#[macro_export]
#[doc(hidden)]
macro_rules! with_avx2 {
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
