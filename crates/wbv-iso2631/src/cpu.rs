//! CPU-feature dispatch for the hot loops of this crate and of `wbv`, so that one binary is fast
//! on AVX-512 and AVX2 machines and still runs on any CPU.
//!
//! The one mechanism of both crates: [`selected_path`] is the only place the CPU is asked what it
//! has; every kernel with vector copies takes a [`Path`] and runs that copy, after
//! [`Path::check`] (so a bad path panics instead of executing an unsupported instruction); and
//! [`multiversion!`](crate::multiversion) compiles one body for each path. Because the path is an
//! argument, a test can run the portable copy on any machine and knows which copy it compared.
//!
//! Hidden from the docs: shared with `wbv` (which depends on this crate), not part of the
//! standard's API. Hand-written kernels and `#[target_feature]` beat the `multiversion` crate
//! here: most kernels have a different body per path (intrinsics), which that crate does not
//! express, and its choice of copy is not visible to a caller or a test.

/// A set of vector extensions a kernel copy is compiled for, weakest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Path {
    /// No extension assumed: safe slice code, the same on every CPU.
    Portable,
    /// x86-64 with AVX2 and FMA.
    Avx2Fma,
    /// x86-64 with AVX-512F (with AVX2 and FMA, which every AVX-512F CPU has).
    Avx512,
}

impl Path {
    /// Every path, weakest first.
    pub const ALL: [Path; 3] = [Path::Portable, Path::Avx2Fma, Path::Avx512];

    /// Whether this CPU runs code compiled for this path.
    pub fn is_supported(self) -> bool {
        self <= selected_path()
    }

    /// This path, after making sure this CPU runs it: what a kernel calls before it enters the
    /// copy compiled for the path, which is then sound.
    ///
    /// # Panics
    /// If this CPU lacks the path's extensions.
    #[track_caller]
    #[inline]
    pub fn check(self) -> Path {
        assert!(self.is_supported(), "this CPU cannot run the {self:?} path (its best is {:?})", selected_path());
        self
    }
}

/// The strongest path this CPU runs: the copy every kernel takes outside tests.
#[inline]
pub fn selected_path() -> Path {
    // std caches the answer: each query is one load.
    #[cfg(target_arch = "x86_64")]
    {
        let avx2_fma = std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma");
        if avx2_fma && std::arch::is_x86_feature_detected!("avx512f") {
            return Path::Avx512;
        }
        if avx2_fma {
            return Path::Avx2Fma;
        }
    }
    Path::Portable
}

/// The paths this CPU runs, portable first and [`selected_path`] last: what a test comparing a
/// kernel's copies goes through. Says on stderr which copies of `kernel` go untested here, so
/// that a run on a smaller CPU shows it compared fewer copies instead of passing silently.
pub fn paths_under_test(kernel: &str) -> Vec<Path> {
    let (run, skipped): (Vec<Path>, Vec<Path>) = Path::ALL.into_iter().partition(|p| p.is_supported());
    if !skipped.is_empty() {
        eprintln!("{kernel}: this CPU lacks the {skipped:?} path(s); only {run:?} compared");
    }
    run
}

/// Defines `fn name(path: Path, args…) -> ret` whose body is compiled once for each [`Path`]
/// and runs the copy of `path` (checked, see [`Path::check`]); callers pass
/// [`selected_path`]`()`, tests any supported path. Plain arithmetic in the body gives the same
/// result on every path: the compiler does not fuse a·b + c unless the body asks for `mul_add`.
#[macro_export]
#[doc(hidden)]
macro_rules! multiversion {
    ($(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty $body:block) => {
        $(#[$meta])*
        #[allow(clippy::too_many_arguments)]
        $vis fn $name(path: $crate::cpu::Path, $($arg: $ty),*) -> $ret {
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn body($($arg: $ty),*) -> $ret $body
            match path.check() {
                #[cfg(target_arch = "x86_64")]
                $crate::cpu::Path::Avx512 => {
                    #[target_feature(enable = "avx512f,avx2,fma")]
                    #[allow(clippy::too_many_arguments)]
                    unsafe fn avx512($($arg: $ty),*) -> $ret {
                        body($($arg),*)
                    }
                    // SAFETY: `check` found the features this copy is compiled for.
                    unsafe { avx512($($arg),*) }
                }
                #[cfg(target_arch = "x86_64")]
                $crate::cpu::Path::Avx2Fma => {
                    #[target_feature(enable = "avx2,fma")]
                    #[allow(clippy::too_many_arguments)]
                    unsafe fn avx2($($arg: $ty),*) -> $ret {
                        body($($arg),*)
                    }
                    // SAFETY: as above.
                    unsafe { avx2($($arg),*) }
                }
                _ => body($($arg),*),
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The selector agrees with the CPU's own answer, and the paths under test are the
    /// supported ones, portable always among them.
    #[test]
    fn the_selected_path_is_what_the_cpu_has() {
        #[cfg(target_arch = "x86_64")]
        {
            let (avx512, avx2, fma) =
                (std::arch::is_x86_feature_detected!("avx512f"), std::arch::is_x86_feature_detected!("avx2"), std::arch::is_x86_feature_detected!("fma"));
            let want = if avx512 && avx2 && fma {
                Path::Avx512
            } else if avx2 && fma {
                Path::Avx2Fma
            } else {
                Path::Portable
            };
            assert_eq!(selected_path(), want);
        }
        #[cfg(not(target_arch = "x86_64"))]
        assert_eq!(selected_path(), Path::Portable);
        let paths = paths_under_test("selector");
        assert_eq!(paths.first(), Some(&Path::Portable));
        assert_eq!(paths.last(), Some(&selected_path()));
        assert!(Path::ALL.iter().all(|p| paths.contains(p) == p.is_supported()));
    }

    /// A path this CPU lacks is refused, not run.
    #[test]
    fn an_unsupported_path_panics() {
        match Path::ALL.into_iter().find(|p| !p.is_supported()) {
            Some(p) => assert!(std::panic::catch_unwind(|| p.check()).is_err()),
            None => eprintln!("this CPU runs every path: nothing to refuse"),
        }
    }

    crate::multiversion! {
        /// Σ x_i·y_i in plain arithmetic, which must not depend on the path.
        fn dot(x: &[f64], y: &[f64]) -> f64 {
            x.iter().zip(y).map(|(a, b)| a * b).sum()
        }
    }

    /// Every copy the macro compiles gives the portable result, bit for bit.
    #[test]
    fn every_multiversion_copy_equals_the_portable_one() {
        let x: Vec<f64> = (0..1001).map(|i| (i as f64 * 0.37).sin()).collect();
        let y: Vec<f64> = (0..1001).map(|i| (i as f64 * 0.11).cos() / 3.0).collect();
        let portable = dot(Path::Portable, &x, &y);
        for path in paths_under_test("multiversion dot") {
            assert_eq!(dot(path, &x, &y).to_bits(), portable.to_bits(), "{path:?}");
        }
    }
}
