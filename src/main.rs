//! The `ndbg` command line: a thin layer over the library ([`cli`]).

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Output piped into a reader that stops early (`| head`) ends the program quietly,
    // as command-line tools do, instead of a panic on the broken pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of one signal at start-up, before any
    // thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match cli::args::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(u8::from(e.use_stderr()));
        }
    };
    let json = cli.command.input().is_some_and(|i| i.json);
    match cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            cli::print_error(&e, json);
            ExitCode::from(cli::exit_code(&e))
        }
    }
}
