//! The `cagefree` command line: the editor when given no subcommand, headless tools otherwise.

pub mod animate;
pub mod bench;
pub mod coords;
pub mod deform;
pub mod info;
pub mod loaded_scene;
pub mod output_file;
pub mod render;
pub mod stop_signals;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Cage-free spatial deformation of triangle meshes.
#[derive(Debug, Parser)]
#[command(name = "cagefree", version, args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Mesh or scene (.json) to open in the editor; the embedded teapot when omitted.
    pub file: Option<PathBuf>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Write the coordinates at rest as an N x M float64 .npy matrix.
    Coords(coords::CoordsArgs),
    /// Write the deformed mesh, in any of the formats cagefree reads.
    Deform(deform::DeformArgs),
    /// Print the hull points, interior points, convexes and vertices outside the hull.
    Info(info::InfoArgs),
    /// Reproduce Table 1 of the paper and the editor's per-frame costs.
    Bench(bench::BenchArgs),
    /// Render the deformed scene to a PNG or JPEG with no window (works with DISPLAY unset).
    Render(render::RenderArgs),
    /// Write the scene's animation as a glTF binary: one morph target per key, blended linearly.
    Animate(animate::AnimateArgs),
}

/// Runs a subcommand; `Ok(Some(text))` is printed on standard output.
pub fn run_command(command: &Command) -> anyhow::Result<Option<String>> {
    match command {
        Command::Coords(args) => coords::run(args).map(|()| None),
        Command::Deform(args) => deform::run(args).map(|()| None),
        Command::Info(args) => info::run(args).map(Some),
        Command::Bench(args) => bench::run(args).map(Some),
        Command::Render(args) => render::run(args).map(|()| None),
        Command::Animate(args) => animate::run(args).map(|()| None),
    }
}

/// Entry point of the binary: errors become one line on standard error and exit code 1.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result =
        stop_signals::remove_unfinished_writes_on_stop().and_then(|()| match &cli.command {
            Some(command) => run_command(command),
            None => crate::app::run(cli.file.clone()).map(|()| None),
        });
    match result {
        Ok(output) => {
            if let Some(text) = output {
                #[expect(clippy::print_stdout, reason = "the command's output")]
                {
                    println!("{}", text.trim_end());
                }
            }
            ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("cagefree: {}", one_line(&error));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes on one line, each said once: library errors already quote their
/// source in their message, so a cause whose text is already there is skipped.
fn one_line(error: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in error.chain() {
        let text = cause.to_string();
        if !line.contains(&text) {
            if !line.is_empty() {
                line.push_str(": ");
            }
            line.push_str(&text);
        }
    }
    line.replace('\n', " ")
}
