//! The one place the crate chooses AVX2 at run time ([`with_avx2!`](crate::with_avx2)) and
//! asks for memory ahead of use ([`prefetch_lines`]): its only `unsafe` calls.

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
