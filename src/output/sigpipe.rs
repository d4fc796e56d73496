//! `delam check CASE | head`: when the reader of stdout goes away, the process ends quietly
//! as Unix tools do (the default action of SIGPIPE) instead of panicking in a failed print
//! (Rust ignores SIGPIPE by default, so a print to a closed pipe is an error and `println!`
//! panics on it).

/// Restore the default action of SIGPIPE (Unix; elsewhere nothing to do).
pub fn restore_default_sigpipe() {
    #[cfg(unix)]
    {
        unsafe extern "C" {
            fn signal(signum: i32, handler: usize) -> usize;
        }
        const SIGPIPE: i32 = 13;
        const SIG_DFL: usize = 0;
        // SAFETY: signal(2) with SIG_DFL installs no handler; called once at start-up, before
        // any thread exists.
        unsafe {
            signal(SIGPIPE, SIG_DFL);
        }
    }
}
