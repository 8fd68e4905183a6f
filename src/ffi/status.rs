//! Status codes and their messages for C.

use crate::Status;
use core::ffi::c_char;

/// Returns a static, NUL-terminated English message for a status code (unknown codes included).
/// The pointer is never NULL and must not be freed.
#[no_mangle]
pub extern "C" fn undex_status_message(status: u32) -> *const c_char {
    match Status::from_u32(status) {
        Some(s) => s.message_cstr().as_ptr(),
        None => c"unknown status code".as_ptr(),
    }
}
