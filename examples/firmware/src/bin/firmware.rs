//! The firmware as a `no_std`, `no_main` program: the C runtime calls `main`
//! and `write(2)` reports the state, so it runs on the host the way it would
//! on a board with semihosting. Build with
//! `cargo build --release --features host-bin --bin firmware` (panic = abort).
#![no_std]
#![no_main]

use core::fmt::Write;
use rudy_firmware::{run_f32, UPRIGHT};

// The host's C library: its start-up code calls `main`, `write` reports.
#[link(name = "c")]
extern "C" {
    fn write(fd: i32, buf: *const u8, count: usize) -> isize;
}

/// Never called with `panic = "abort"`; the precompiled `core` still names
/// it on this target.
#[no_mangle]
extern "C" fn rust_eh_personality() {}

/// A fixed buffer for one line of output.
struct Line {
    buf: [u8; 256],
    len: usize,
}

impl Write for Line {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let bytes = s.as_bytes();
        if self.len + bytes.len() > self.buf.len() {
            return Err(core::fmt::Error);
        }
        self.buf[self.len..self.len + bytes.len()].copy_from_slice(bytes);
        self.len += bytes.len();
        Ok(())
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[no_mangle]
pub extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    // 0.3 m off and tilted 0.2 rad, ten seconds of the 1 kHz loop.
    let mut x = [0.3f32, UPRIGHT[1] as f32 + 0.2, 0.0, 0.0];
    let mut line = Line { buf: [0; 256], len: 0 };
    let status = match run_f32(&mut x, 10_000) {
        Ok(()) => {
            let _ = writeln!(line, "final state (f32): {:e} {:e} {:e} {:e}", x[0], x[1], x[2], x[3]);
            0
        }
        Err(_) => {
            let _ = writeln!(line, "the mass matrix became singular");
            1
        }
    };
    unsafe {
        write(1, line.buf.as_ptr(), line.len);
    }
    status
}
