//! Reading the caller's arrays: every array pointer the ABI takes is turned into a slice
//! here, NULL checked (pointers to single values are checked and read where they are used).

/// `len` bytes at `p`, `None` for NULL (an empty slice for `len == 0`).
///
/// # Safety
/// `p` is NULL or points to `len` readable bytes that stay unchanged during the call.
pub(crate) unsafe fn bytes<'a>(p: *const u8, len: usize) -> Option<&'a [u8]> {
    if p.is_null() {
        return (len == 0).then_some(&[]);
    }
    // SAFETY: `p` points to `len` readable bytes (this function's contract).
    Some(unsafe { std::slice::from_raw_parts(p, len) })
}

/// `len` writable bytes at `p`, `None` for NULL.
///
/// # Safety
/// `p` is NULL or points to `len` writable bytes not otherwise referenced during the call.
pub(crate) unsafe fn bytes_mut<'a>(p: *mut u8, len: usize) -> Option<&'a mut [u8]> {
    if p.is_null() {
        return None;
    }
    // SAFETY: `p` points to `len` writable bytes (this function's contract).
    Some(unsafe { std::slice::from_raw_parts_mut(p, len) })
}

/// `len` doubles at `p`, `None` for NULL.
///
/// # Safety
/// `p` is NULL or points to `len` readable, aligned doubles.
pub(crate) unsafe fn doubles<'a>(p: *const f64, len: usize) -> Option<&'a [f64]> {
    if p.is_null() {
        return None;
    }
    // SAFETY: `p` points to `len` readable doubles (this function's contract).
    Some(unsafe { std::slice::from_raw_parts(p, len) })
}

/// Six doubles at `p`, `None` for NULL.
///
/// # Safety
/// `p` is NULL or points to 6 readable, aligned doubles.
pub(crate) unsafe fn axes(p: *const f64) -> Option<[f64; 6]> {
    // SAFETY: `p` is NULL or points to 6 doubles (this function's contract).
    let s = unsafe { doubles(p, 6) }?;
    let mut a = [0.0; 6];
    a.copy_from_slice(s);
    Some(a)
}

/// Six doubles at `p`, `default` for NULL.
///
/// # Safety
/// As [`axes`].
pub(crate) unsafe fn axes_or(p: *const f64, default: [f64; 6]) -> [f64; 6] {
    // SAFETY: as [`axes`] (this function's contract).
    unsafe { axes(p) }.unwrap_or(default)
}
