//! Error details for C: what went wrong beyond the status code (the capacity a neighbour list
//! needed, the offending particle or node, the argument or quantity, its value).
//!
//! **Design.** Every `extern "C"` function of undex runs its body through one `guard`, the single
//! place where a core [`Error`] becomes a [`Status`]; it also records the error's fields there, and
//! `undex_last_error` hands them out afterwards, as `git_error_last` does in libgit2 and `errno`
//! in C. An optional out-parameter on every function was the alternative; it was not chosen
//! because it would change the signature of every existing function (breaking every C caller and the
//! ABI) for information that is needed only after a failure, while the record costs nothing on
//! success (nothing is written when a call succeeds) and covers every entry point, present and
//! future, through `guard`.
//!
//! **Threads.** With the `std` feature (the default, and the C library as built by the Makefile and
//! the README) the record is **thread-local**: a call's detail is seen only by the thread that made
//! the call, so hosts with OpenMP or pthreads may call undex from many threads at once. Without
//! `std` (bare-metal firmware) there are no thread-locals: the record is one **process-wide** static
//! behind an atomic try-lock, holding the detail of the most recent failure on any thread or
//! interrupt; a failure that finds the record busy is not recorded (it never blocks or spins), and
//! `undex_last_error` then reports `UNDEX_STATUS_INVALID_STATE`. On such targets read the detail from
//! the same context, right after the failing call.
//!
//! The record is **not cleared by a successful call**: read it right after a call that returned a
//! status other than `UNDEX_STATUS_OK`, or clear it first with `undex_clear_last_error`.

use crate::{Error, Status};
use core::ffi::c_char;

/// Bytes of [`ErrorDetail::field`], NUL included.
pub const FIELD_LEN: usize = 32;
const _: () = assert!(FIELD_LEN == 32); // the struct spells the literal for cbindgen

/// Details of the most recent failing call (see `undex_last_error`).
///
/// Fields that do not apply to a status keep their "none" value: `index` = `SIZE_MAX`, `needed` and
/// `got` = 0, `value`, `min` and `max` = NaN, `field` empty.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorDetail {
    /// The status the call returned (`UNDEX_STATUS_OK`: no failure recorded).
    pub status: u32,
    /// Reserved, 0.
    pub reserved: u32,
    /// Offending particle (`PARTICLE_LOST`, `NEIGHBOUR_OVERFLOW`) or pivot (`SINGULAR_MATRIX`);
    /// `SIZE_MAX` when none.
    pub index: usize,
    /// Capacity or length needed (`NEIGHBOUR_OVERFLOW`: entries per particle; `CELL_OVERFLOW`:
    /// cells; `WORKSPACE_TOO_SMALL`: elements; `LENGTH_MISMATCH`: expected length); 0 when none.
    pub needed: usize,
    /// Capacity or length supplied (same units as `needed`); 0 when none.
    pub got: usize,
    /// Offending value (`NON_POSITIVE`, `OUT_OF_RANGE`: the value; `COMPRESSION_LIMIT`: μ;
    /// `FILM_CLOSED`: the gap; `BEM_UNRESOLVED`: the energy error or the time step, as `field`
    /// says); NaN when none.
    pub value: f64,
    /// Lower end of the admissible range (`OUT_OF_RANGE`; `BEM_UNRESOLVED`: the time-step floor);
    /// NaN when none.
    pub min: f64,
    /// Upper end of the admissible range (`OUT_OF_RANGE`; `COMPRESSION_LIMIT`: μ_max;
    /// `BEM_UNRESOLVED`: the energy tolerance); NaN when none.
    pub max: f64,
    /// The argument, array or quantity concerned, NUL-terminated (truncated to 31 bytes); empty when
    /// none. For `OVERLAP`, the output buffer that overlaps another.
    pub field: [c_char; 32],
}

impl ErrorDetail {
    /// No failure recorded.
    pub const NONE: ErrorDetail = ErrorDetail {
        status: Status::Ok as u32,
        reserved: 0,
        index: usize::MAX,
        needed: 0,
        got: 0,
        value: f64::NAN,
        min: f64::NAN,
        max: f64::NAN,
        field: [0; FIELD_LEN],
    };

    /// The detail of a core error.
    pub fn from_error(e: &Error) -> ErrorDetail {
        let mut d = ErrorDetail {
            status: e.status() as u32,
            ..ErrorDetail::NONE
        };
        let what = match *e {
            Error::NullPointer { what }
            | Error::NonFinite { what }
            | Error::InvalidParameter { what }
            | Error::NotConverged { what }
            | Error::InvalidState { what } => what,
            Error::LengthMismatch { what, expected, got } => {
                (d.needed, d.got) = (expected, got);
                what
            }
            Error::NonPositive { what, value } => {
                d.value = value;
                what
            }
            Error::OutOfRange { what, value, min, max } => {
                (d.value, d.min, d.max) = (value, min, max);
                what
            }
            Error::CompressionLimit { mu, mu_max } => {
                (d.value, d.max) = (mu, mu_max);
                "compression mu"
            }
            Error::NeighbourOverflow {
                particle,
                needed,
                capacity,
            } => {
                (d.index, d.needed, d.got) = (particle, needed, capacity);
                "neighbour list capacity"
            }
            Error::CellOverflow { needed, capacity } => {
                (d.needed, d.got) = (needed, capacity);
                "cells"
            }
            Error::WorkspaceTooSmall { needed, got } => {
                (d.needed, d.got) = (needed, got);
                "workspace"
            }
            Error::SingularMatrix { pivot } => {
                d.index = pivot;
                "pivot"
            }
            Error::FilmClosed { gap } => {
                d.value = gap;
                "film gap"
            }
            Error::ParticleLost { particle } => {
                d.index = particle;
                "particle"
            }
            Error::Overlap { output, .. } => output,
            Error::WallPenetrated { particle, depth, .. } => {
                (d.index, d.value) = (particle, depth);
                "wall penetration depth"
            }
            Error::BemUnresolved {
                energy_error,
                energy_tol,
                dt,
                dt_min,
                ..
            } => {
                if energy_tol > 0.0 && energy_error > energy_tol {
                    (d.value, d.max) = (energy_error, energy_tol);
                    "BEM energy error"
                } else {
                    (d.value, d.min) = (dt, dt_min);
                    "BEM time step"
                }
            }
        };
        for (o, b) in d.field.iter_mut().zip(what.bytes().take(FIELD_LEN - 1)) {
            *o = b as c_char;
        }
        d
    }

    /// The name in `field` (up to its NUL).
    pub fn field_str(&self) -> &str {
        let n = self.field.iter().position(|&c| c == 0).unwrap_or(FIELD_LEN);
        // SAFETY: c_char and u8 have the same size and alignment; the first n bytes are initialised.
        let bytes = unsafe { core::slice::from_raw_parts(self.field.as_ptr() as *const u8, n) };
        core::str::from_utf8(bytes).unwrap_or("")
    }
}

#[cfg(feature = "std")]
mod store {
    use super::ErrorDetail;
    use core::cell::Cell;

    std::thread_local! {
        static LAST: Cell<ErrorDetail> = const { Cell::new(ErrorDetail::NONE) };
    }

    pub(super) fn put(d: ErrorDetail) {
        // `try_with`: a call made while the thread is being torn down records nothing.
        let _ = LAST.try_with(|c| c.set(d));
    }

    pub(super) fn get() -> Option<ErrorDetail> {
        LAST.try_with(|c| c.get()).ok()
    }
}

#[cfg(not(feature = "std"))]
mod store {
    use super::ErrorDetail;
    use core::cell::UnsafeCell;
    use core::sync::atomic::{AtomicBool, Ordering};

    struct Slot {
        busy: AtomicBool,
        value: UnsafeCell<ErrorDetail>,
    }

    // SAFETY: `value` is only accessed by whoever won `busy` (an acquire/release try-lock).
    unsafe impl Sync for Slot {}

    static LAST: Slot = Slot {
        busy: AtomicBool::new(false),
        value: UnsafeCell::new(ErrorDetail::NONE),
    };

    fn with<R>(f: impl FnOnce(&mut ErrorDetail) -> R) -> Option<R> {
        LAST.busy
            .compare_exchange(false, true, Ordering::Acquire, Ordering::Relaxed)
            .ok()?;
        // SAFETY: this context holds the lock.
        let r = f(unsafe { &mut *LAST.value.get() });
        LAST.busy.store(false, Ordering::Release);
        Some(r)
    }

    pub(super) fn put(d: ErrorDetail) {
        let _ = with(|v| *v = d);
    }

    pub(super) fn get() -> Option<ErrorDetail> {
        with(|v| *v)
    }
}

/// Records `e` as the last error and returns its status (called by the `guard` of every C entry).
pub(crate) fn record(e: &Error) -> Status {
    store::put(ErrorDetail::from_error(e));
    e.status()
}

/// Records a caught panic.
#[cfg(feature = "std")]
pub(crate) fn record_panic() -> Status {
    store::put(ErrorDetail {
        status: Status::Panic as u32,
        ..ErrorDetail::NONE
    });
    Status::Panic
}

/// The detail of the most recent failing call (this thread's with `std`; module docs), if the
/// record could be read.
pub fn last_error() -> Option<ErrorDetail> {
    store::get()
}

/// Writes the detail of the most recent failing undex call (of this thread, in the default `std`
/// build; see the module documentation for bare-metal builds) to `out`. `out->status` is
/// `UNDEX_STATUS_OK` when no failure was recorded since the thread started or since
/// `undex_clear_last_error`. Successful calls do not clear the record. Returns
/// `UNDEX_STATUS_NULL_POINTER` for a NULL `out` and, in bare-metal builds only,
/// `UNDEX_STATUS_INVALID_STATE` when the record is being written by another context. This call
/// itself never changes the record.
///
/// # Safety
/// `out` must be NULL or point to a writable `UndexErrorDetail`.
#[no_mangle]
pub unsafe extern "C" fn undex_last_error(out: *mut ErrorDetail) -> Status {
    if out.is_null() || !out.is_aligned() {
        return Status::NullPointer;
    }
    match store::get() {
        Some(d) => {
            // SAFETY: checked non-null and aligned; writable by the caller's contract.
            unsafe { *out = d };
            Status::Ok
        }
        None => Status::InvalidState,
    }
}

/// Clears the record of `undex_last_error` (of this thread, in the default `std` build).
#[no_mangle]
pub extern "C" fn undex_clear_last_error() {
    store::put(ErrorDetail::NONE);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn details_carry_the_fields_of_the_error() {
        let d = ErrorDetail::from_error(&Error::NeighbourOverflow {
            particle: 7,
            needed: 91,
            capacity: 64,
        });
        assert_eq!(d.status, Status::NeighbourOverflow as u32);
        assert_eq!((d.index, d.needed, d.got), (7, 91, 64));
        let long = "a name much longer than thirty-one bytes, cut";
        let d = ErrorDetail::from_error(&Error::NonPositive {
            what: long,
            value: -2.5,
        });
        assert_eq!(d.field_str(), &long[..31]);
        assert_eq!(d.value, -2.5);
        assert_eq!(d.index, usize::MAX);
        // A misaligned or NULL `out` is refused without touching the record.
        assert_eq!(unsafe { undex_last_error(core::ptr::null_mut()) }, Status::NullPointer);
    }

    #[test]
    fn the_record_is_per_thread_and_survives_success() {
        undex_clear_last_error();
        assert_eq!(last_error().unwrap().status, Status::Ok as u32);
        let s = super::super::guard(|| Err(Error::ParticleLost { particle: 3 }));
        assert_eq!(s, Status::ParticleLost);
        assert_eq!(super::super::guard(|| Ok(())), Status::Ok);
        let d = last_error().unwrap();
        assert_eq!((d.status, d.index), (Status::ParticleLost as u32, 3));
        // Another thread sees its own (empty) record.
        let other = std::thread::spawn(|| last_error().unwrap().status).join().unwrap();
        assert_eq!(other, Status::Ok as u32);
    }
}
