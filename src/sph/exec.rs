//! The per-particle loop, abstracted so that the same core code runs serially here and in parallel
//! in the std driver (`driver::sph_par`). Every particle's output is written by exactly one call of
//! the closure, which reads shared inputs only: results are bit-identical for any thread count.

use crate::error::Result;

/// Proof that the CPU supports AVX2 (x86-64). With it, [`super::integrate::evaluate`] runs the pair
/// passes as a copy of the same code compiled for AVX2 (bit-identical results: the compiler does
/// not contract to FMA, and every operation is an IEEE one either way; tested against the serial
/// executor). The `no_std` core cannot detect CPU features itself: the std driver's executor does
/// (`driver::sph_par::Rayon`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Avx2(());

impl Avx2 {
    /// The proof, unchecked.
    ///
    /// # Safety
    ///
    /// The CPU running the code must support AVX2.
    pub unsafe fn assume() -> Self {
        Avx2(())
    }
}

/// Runs a closure once per particle (or per fixed-size chunk of an output slice).
pub trait Exec: Sync {
    /// Calls `f(i, &mut out[i*chunk .. (i+1)*chunk])` for every `i`; returns the error of the
    /// lowest index `i` that failed, if any.
    fn run<T, F>(&self, out: &mut [T], chunk: usize, f: F) -> Result<()>
    where
        T: Send,
        F: Fn(usize, &mut [T]) -> Result<()> + Sync;

    /// Calls `f(i, &mut a[i*ca .. (i+1)*ca], &mut b[i])` for every `i`; lowest-index error.
    fn run2<A, B, F>(&self, a: &mut [A], ca: usize, b: &mut [B], f: F) -> Result<()>
    where
        A: Send,
        B: Send,
        F: Fn(usize, &mut [A], &mut B) -> Result<()> + Sync;

    /// AVX2 support of the CPU, where the executor knows it (default: not used).
    fn avx2(&self) -> Option<Avx2> {
        None
    }
}

/// The serial executor (the `no_std` core's own).
#[derive(Debug, Clone, Copy, Default)]
pub struct Serial;

impl Exec for Serial {
    fn run<T, F>(&self, out: &mut [T], chunk: usize, f: F) -> Result<()>
    where
        T: Send,
        F: Fn(usize, &mut [T]) -> Result<()> + Sync,
    {
        for (i, o) in out.chunks_mut(chunk.max(1)).enumerate() {
            f(i, o)?;
        }
        Ok(())
    }

    fn run2<A, B, F>(&self, a: &mut [A], ca: usize, b: &mut [B], f: F) -> Result<()>
    where
        A: Send,
        B: Send,
        F: Fn(usize, &mut [A], &mut B) -> Result<()> + Sync,
    {
        for (i, (x, y)) in a.chunks_mut(ca.max(1)).zip(b.iter_mut()).enumerate() {
            f(i, x, y)?;
        }
        Ok(())
    }
}
