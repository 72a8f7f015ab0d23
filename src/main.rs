//! The `contour` command-line tool; all logic lives in `contour-cli`.

fn main() -> std::process::ExitCode {
    contour_cli::main()
}
