//! The command line: its arguments ([`args`]), why a command failed and its exit code
//! ([`failure`]), the logs ([`logging`]), the thread pool and the signal handler
//! ([`process`]), and one file per command.

pub mod args;
pub mod bench;
pub mod build;
pub mod calibrate;
pub mod check;
pub mod correct;
pub mod failure;
pub mod logging;
pub mod process;
pub mod report;
pub mod run;
pub mod sweep;
pub mod view;
