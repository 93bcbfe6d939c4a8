//! stdout and stderr. This module's `println!`, `print!` and `eprintln!`
//! replace the standard ones in the whole command (they are
//! declared first in main.rs, so they shadow the prelude's): the standard
//! ones panic when a write fails, these never do. A closed stdout
//! (`densest ... | head -1`) ends the process quietly, as it would end any
//! Unix tool (status 141). Any other stdout error (a full disk,
//! `> /dev/full`) is remembered, the command goes on without printing more
//! (its files are still written), and [`finish`] turns it into the
//! one-line error and exit code 2. A message that cannot be written on
//! stderr is dropped: there is nowhere left to report it, and the exit code
//! still says how the command ended.

use std::io::Write;
use std::sync::OnceLock;

/// The first error of a write on stdout other than a closed pipe.
static STDOUT_ERROR: OnceLock<String> = OnceLock::new();

/// `print!` through [`write_out`].
macro_rules! print {
    ($($arg:tt)*) => { $crate::console::write_out(format_args!($($arg)*)) };
}

/// `println!` through [`write_out`].
macro_rules! println {
    () => { $crate::console::write_out(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::console::write_out(format_args!("{}\n", format_args!($($arg)*))) };
}

/// `eprintln!` through [`error_text`].
macro_rules! eprintln {
    ($($arg:tt)*) => { $crate::console::error_text(&format!("{}\n", format_args!($($arg)*))) };
}

/// Writes `args` on stdout (flushed at each newline, as `println!`): a
/// closed pipe ends the process with status 141, any other error is kept
/// for [`finish`] and stdout is not written again.
pub fn write_out(args: std::fmt::Arguments<'_>) {
    if STDOUT_ERROR.get().is_some() {
        return;
    }
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args) {
        stdout_failed(&e);
    }
}

/// Writes `bytes` on stdout and flushes them, as [`write_out`] does.
pub fn write_bytes(bytes: &[u8]) {
    if STDOUT_ERROR.get().is_some() {
        return;
    }
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(bytes).and_then(|()| out.flush()) {
        stdout_failed(&e);
    }
}

/// Writes `text` on stderr; an error is dropped (see the module's notes).
pub fn error_text(text: &str) {
    let _ = std::io::stderr().lock().write_all(text.as_bytes());
}

/// Ends the process on a closed pipe, else remembers the error.
fn stdout_failed(e: &std::io::Error) {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        end_as_if_by_sigpipe();
    }
    let _ = STDOUT_ERROR.set(e.to_string());
}

/// Ends the process as the default action of SIGPIPE would (status 141).
fn end_as_if_by_sigpipe() -> ! {
    let _ = signal_hook::low_level::emulate_default_handler(signal_hook::consts::SIGPIPE);
    std::process::exit(141);
}

/// Flushes stdout and returns the error of any write on it that failed
/// (a closed pipe ends the process here too).
pub fn finish() -> Option<String> {
    if STDOUT_ERROR.get().is_none()
        && let Err(e) = std::io::stdout().lock().flush()
    {
        stdout_failed(&e);
    }
    STDOUT_ERROR.get().cloned()
}
