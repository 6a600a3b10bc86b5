//! The time loop: the state stepped through one block of samples and recorded row by row
//! (`h[i·width + c]`, time-major: one vector store per lane group) for the output product.

use super::discrete::Discrete;
use super::modal::{Lanes, ModalStepper, LANES};
use crate::cpu::Path;
use nalgebra::DVector;

/// Records the modal coordinates (re places of every group, then im places) as row i of `h`
/// at each sample i < len of the block, then steps them: z ← e^{λh} z + h0·u_i + h1·u_{i+1}
/// in the lane form of [`ModalStepper`], by the copy of `path` (see [`Path::check`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn step_modal(path: Path, m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64]) {
    match path.check() {
        // SAFETY: `check` found the features each copy is compiled for.
        #[cfg(target_arch = "x86_64")]
        Path::Avx512 => unsafe { step_modal_avx512(m, z, u, stride, len, nc, h) },
        #[cfg(target_arch = "x86_64")]
        Path::Avx2Fma => unsafe { step_modal_avx2(m, z, u, stride, len, nc, h) },
        _ => modal_kernel::<false>(m, z, u, stride, len, nc, h),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
#[allow(clippy::too_many_arguments)]
unsafe fn step_modal_avx512(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64]) {
    modal_kernel::<true>(m, z, u, stride, len, nc, h)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
unsafe fn step_modal_avx2(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64]) {
    modal_kernel::<true>(m, z, u, stride, len, nc, h)
}

#[inline(always)]
fn fma<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// Picks a kernel compiled for this model's number of lane groups and contacts, so the
/// coefficients stay in registers across the time loop; any other size takes the general one.
/// The piecewise-linear run steps one input more than the model has contacts (the constant
/// that carries gravity's share), hence the odd counts.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn modal_kernel<const FMA: bool>(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64]) {
    macro_rules! fixed {
        ($($g:literal, $c:literal);*) => {
            match (m.groups(), nc) {
                $(($g, $c) => modal_kernel_fixed::<FMA, $g, $c>(m, z, u, stride, len, h),)*
                _ => modal_kernel_any::<FMA>(m, z, u, stride, len, nc, h),
            }
        };
    }
    fixed!(1, 1; 1, 2; 1, 3; 1, 4; 1, 5; 2, 1; 2, 2; 2, 3; 2, 4; 2, 5; 3, 2; 3, 3; 3, 4; 3, 5; 4, 4; 4, 5)
}

#[inline(always)]
fn modal_kernel_fixed<const FMA: bool, const G: usize, const NC: usize>(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, h: &mut [f64]) {
    let padded = G * LANES;
    let load = |v: &[Lanes], off: usize| -> [Lanes; G] { std::array::from_fn(|g| v[off + g]) };
    let (ca, cb, cc, cd) = (load(&m.a, 0), load(&m.b, 0), load(&m.c, 0), load(&m.d, 0));
    let h0r: [[Lanes; G]; NC] = std::array::from_fn(|j| load(&m.h0_re, j * G));
    let h0i: [[Lanes; G]; NC] = std::array::from_fn(|j| load(&m.h0_im, j * G));
    let h1r: [[Lanes; G]; NC] = std::array::from_fn(|j| load(&m.h1_re, j * G));
    let h1i: [[Lanes; G]; NC] = std::array::from_fn(|j| load(&m.h1_im, j * G));
    let mut zr: [Lanes; G] = std::array::from_fn(|g| z[g * LANES..(g + 1) * LANES].try_into().unwrap());
    let mut zi: [Lanes; G] = std::array::from_fn(|g| z[padded + g * LANES..padded + (g + 1) * LANES].try_into().unwrap());
    for i in 0..len {
        let row = &mut h[i * 2 * padded..(i + 1) * 2 * padded];
        for g in 0..G {
            row[g * LANES..(g + 1) * LANES].copy_from_slice(&zr[g]);
            row[padded + g * LANES..padded + (g + 1) * LANES].copy_from_slice(&zi[g]);
        }
        let u0: [f64; NC] = std::array::from_fn(|j| u[j * stride + i]);
        let u1: [f64; NC] = std::array::from_fn(|j| u[j * stride + i + 1]);
        for g in 0..G {
            let (a, b) = (zr[g], zi[g]);
            // The road's contribution first: it does not depend on z, so only two FMAs per step
            // lie on the loop-carried chain through the state.
            let mut fr = [0.0; LANES];
            let mut fi = [0.0; LANES];
            for j in 0..NC {
                for l in 0..LANES {
                    fr[l] = fma::<FMA>(h1r[j][g][l], u1[j], fma::<FMA>(h0r[j][g][l], u0[j], fr[l]));
                    fi[l] = fma::<FMA>(h1i[j][g][l], u1[j], fma::<FMA>(h0i[j][g][l], u0[j], fi[l]));
                }
            }
            for l in 0..LANES {
                zr[g][l] = fma::<FMA>(ca[g][l], a[l], fma::<FMA>(cb[g][l], b[l], fr[l]));
                zi[g][l] = fma::<FMA>(cc[g][l], b[l], fma::<FMA>(cd[g][l], a[l], fi[l]));
            }
        }
    }
    for g in 0..G {
        z[g * LANES..(g + 1) * LANES].copy_from_slice(&zr[g]);
        z[padded + g * LANES..padded + (g + 1) * LANES].copy_from_slice(&zi[g]);
    }
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn modal_kernel_any<const FMA: bool>(m: &ModalStepper, z: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64]) {
    let groups = m.groups();
    let padded = groups * LANES;
    let mut zr: Vec<Lanes> = (0..groups).map(|g| z[g * LANES..(g + 1) * LANES].try_into().unwrap()).collect();
    let mut zi: Vec<Lanes> = (0..groups).map(|g| z[padded + g * LANES..padded + (g + 1) * LANES].try_into().unwrap()).collect();
    for i in 0..len {
        let row = &mut h[i * 2 * padded..(i + 1) * 2 * padded];
        for g in 0..groups {
            row[g * LANES..(g + 1) * LANES].copy_from_slice(&zr[g]);
            row[padded + g * LANES..padded + (g + 1) * LANES].copy_from_slice(&zi[g]);
        }
        for g in 0..groups {
            let (ca, cb, cc, cd) = (&m.a[g], &m.b[g], &m.c[g], &m.d[g]);
            let (a, b) = (zr[g], zi[g]);
            let mut nr = [0.0; LANES];
            let mut ni = [0.0; LANES];
            for l in 0..LANES {
                nr[l] = fma::<FMA>(ca[l], a[l], cb[l] * b[l]);
                ni[l] = fma::<FMA>(cc[l], b[l], cd[l] * a[l]);
            }
            for j in 0..nc {
                let (u0, u1) = (u[j * stride + i], u[j * stride + i + 1]);
                let k = j * groups + g;
                let (h0r, h0i, h1r, h1i) = (&m.h0_re[k], &m.h0_im[k], &m.h1_re[k], &m.h1_im[k]);
                for l in 0..LANES {
                    nr[l] = fma::<FMA>(h1r[l], u1, fma::<FMA>(h0r[l], u0, nr[l]));
                    ni[l] = fma::<FMA>(h1i[l], u1, fma::<FMA>(h0i[l], u0, ni[l]));
                }
            }
            zr[g] = nr;
            zi[g] = ni;
        }
    }
    for g in 0..groups {
        z[g * LANES..(g + 1) * LANES].copy_from_slice(&zr[g]);
        z[padded + g * LANES..padded + (g + 1) * LANES].copy_from_slice(&zi[g]);
    }
}

/// The dense form: records x as row i of `h` at each sample of the block, then
/// x ← Φx + Γ0 u_i + Γ1 Δu.
#[allow(clippy::too_many_arguments)]
pub(crate) fn step_dense(d: &Discrete, x: &mut [f64], u: &[f64], stride: usize, len: usize, nc: usize, h: &mut [f64]) {
    let ns = x.len();
    let mut cur = DVector::from_column_slice(x);
    let mut next = DVector::zeros(ns);
    for i in 0..len {
        h[i * ns..(i + 1) * ns].copy_from_slice(cur.as_slice());
        d.phi.mul_to(&cur, &mut next);
        for j in 0..nc {
            let (u0, u1) = (u[j * stride + i], u[j * stride + i + 1]);
            for k in 0..ns {
                next[k] += d.gamma0[(k, j)] * u0 + d.gamma1[(k, j)] * (u1 - u0);
            }
        }
        std::mem::swap(&mut cur, &mut next);
    }
    x.copy_from_slice(cur.as_slice());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Discrete, Modes};

    /// Every copy of the modal kernel this CPU runs (portable always; AVX2 and AVX-512 where
    /// present) records the same history as the general portable loop, on the half car (one
    /// group, two contacts, a fixed-size kernel) and the full car (two groups, four contacts),
    /// each also with one input more, as the piecewise-linear run steps them.
    /// The copies differ only in fused or separate multiply-adds, i.e. by rounding.
    #[test]
    fn every_kernel_copy_steps_alike() {
        let paths = crate::cpu::paths_under_test("modal stepping");
        for preset in ["saravanan-half-car", "saravanan-full-car"] {
            let sys = crate::LinearSystem::assemble(&crate::presets::load(preset, &[]).unwrap()).unwrap();
            let ss = sys.state_space();
            for nc in [sys.contacts.len(), sys.contacts.len() + 1] {
                // The extra input: a constant's column, here the first contact's again.
                let b = nalgebra::DMatrix::from_fn(ss.b.nrows(), nc, |r, c| ss.b[(r, c % ss.b.ncols())]);
                let d = Discrete::new(&crate::assembly::StateSpace { a: ss.a.clone(), b }, 1e-3);
                let m = ModalStepper::new(Modes::new(&ss.a).unwrap(), &d);
                let len = 300;
                let stride = len + 1;
                let u: Vec<f64> = (0..nc * stride).map(|k| 0.01 * ((k % stride) as f64 * 0.05 + (k / stride) as f64).sin()).collect();
                let z0: Vec<f64> = (0..m.width()).map(|k| 1e-3 * (k as f64 + 1.0).cos()).collect();
                let run = |kernel: &dyn Fn(&mut [f64], &mut [f64])| {
                    let (mut z, mut h) = (z0.clone(), vec![0.0; len * m.width()]);
                    kernel(&mut z, &mut h);
                    h.extend(z);
                    h
                };
                let reference = run(&|z, h| modal_kernel_any::<false>(&m, z, &u, stride, len, nc, h));
                let scale = reference.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for &path in &paths {
                    let h = run(&|z, h| step_modal(path, &m, z, &u, stride, len, nc, h));
                    let err = h.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                    assert!(err <= 1e-12 * scale, "{preset}, {nc} inputs, {path:?}: {err} of {scale}");
                }
            }
        }
    }
}
