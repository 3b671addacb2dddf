//! The one place the crate chooses AVX2 at run time: [`with_avx2!`](crate::with_avx2).

/// Defines a function that runs `$body` (an `#[inline(always)]` function of the same
/// arguments) compiled for AVX2 where the CPU has it, and compiled for the baseline (SSE2 on
/// x86-64) elsewhere. `[$($decl)*]` are the generic parameters as declared, `[$($use)*]` as
/// passed on. This macro holds the crate's only `unsafe` call.
#[macro_export]
#[doc(hidden)]
macro_rules! with_avx2 {
    (
        $(#[$attr:meta])*
        $vis:vis fn $name:ident [$($decl:tt)*] [$($use:tt)*] ($($arg:ident : $ty:ty),* $(,)?) => $body:ident
    ) => {
        $(#[$attr])*
        $vis fn $name<$($decl)*>($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2<$($decl)*>($($arg: $ty),*) {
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
