//! `contour-samples`: writes generated G-code sample programs.
//!
//! ```text
//! contour-samples dense OUT.ngc [--blocks N]
//! ```

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: contour-samples dense OUT.ngc [--blocks N]\n\
  dense   a 3D finishing pass over z = 2*sin(x/7)*cos(y/5) - 5 (default 120000 blocks)";

fn run(args: &[String]) -> Result<(), String> {
    let mut args = args.iter();
    match args.next().map(String::as_str) {
        Some("dense") => {}
        Some("-h" | "--help") => {
            println!("{USAGE}");
            return Ok(());
        }
        Some(other) => return Err(format!("unknown command '{other}'")),
        None => return Err(String::from("missing command")),
    }
    let mut out: Option<PathBuf> = None;
    let mut blocks = contour_samples::DEFAULT_DENSE_BLOCKS;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--blocks" => {
                let n = args.next().ok_or("--blocks needs a number")?;
                blocks = n
                    .parse()
                    .map_err(|_| format!("--blocks: '{n}' is not a number of blocks"))?;
            }
            s if s.starts_with("--blocks=") => {
                let n = &s["--blocks=".len()..];
                blocks = n
                    .parse()
                    .map_err(|_| format!("--blocks: '{n}' is not a number of blocks"))?;
            }
            s if s.starts_with('-') => return Err(format!("unknown option '{s}'")),
            s if out.is_none() => out = Some(PathBuf::from(s)),
            s => return Err(format!("unexpected argument '{s}'")),
        }
    }
    let path = out.ok_or("missing output file OUT.ngc")?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let file = File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut w = BufWriter::new(file);
    let bytes = contour_samples::dense_finishing(&mut w, blocks)
        .and_then(|n| w.flush().map(|()| n))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    println!("wrote {}: {blocks} blocks, {bytes} bytes", path.display());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("contour-samples: {e}\n{USAGE}");
            ExitCode::from(2)
        }
    }
}
