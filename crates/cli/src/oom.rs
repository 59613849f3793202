//! Out of memory as the program's one-line error.
//!
//! Rust's default answer to a failed allocation prints a backtrace and
//! aborts (exit status 134). [`OneLineOnFailure`] wraps the system
//! allocator and instead writes one line naming the request to standard
//! error and exits with status 1, as every other error does. The program
//! never asks for memory it can do without (no `try_reserve`), so every
//! failed allocation is fatal.

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::Write;

/// The system allocator; a failed request ends the program with one line.
pub struct OneLineOnFailure;

// SAFETY: every call is passed to `System` unchanged; only a null result
// is intercepted, and that path never returns.
unsafe impl GlobalAlloc for OneLineOnFailure {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        checked(unsafe { System.alloc(layout) }, layout.size())
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        checked(unsafe { System.alloc_zeroed(layout) }, layout.size())
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        checked(unsafe { System.realloc(ptr, layout, new_size) }, new_size)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

fn checked(ptr: *mut u8, bytes: usize) -> *mut u8 {
    if ptr.is_null() {
        out_of_memory(bytes)
    }
    ptr
}

/// Writes the line from a stack buffer (nothing here may allocate) and exits.
#[cold]
fn out_of_memory(bytes: usize) -> ! {
    let mut line = std::io::Cursor::new([0u8; 192]);
    let mib = bytes.div_ceil(1 << 20);
    let _ = writeln!(
        line,
        "jointlab: out of memory: {mib} MiB more could not be had; \
         free memory or split the recording"
    );
    let written = line.position() as usize;
    let _ = std::io::stderr().write_all(&line.get_ref()[..written]);
    std::process::exit(1)
}
