//! `contour-samples`: writes generated G-code sample programs.
//!
//! ```text
//! contour-samples dense OUT.ngc [--blocks N]
//! contour-samples cam OUT.ngc --family raster|contour|curve3d|cornered|constant-step
//!     [--seed N] [--exact] [--inch] [--dialect linuxcnc|fanuc|siemens] [--chord MM]
//!     [--tolerance MM] [--max-segment MM] [--step MM] [--feed MM_PER_MIN] [--blocks N]
//! contour-samples campaign OUT [--seed N] [--machine M.toml]
//! contour-samples smooth OUT --family fanuc|siemens|linuxcnc|arc|arc-chain [--seed N]
//!     [--machine M.toml]
//! ```

use contour_samples::cam::{self, CamDialect, CamSpec, Family};
use contour_samples::smooth;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "usage: contour-samples dense OUT.ngc [--blocks N]\n\
  \x20      contour-samples cam OUT.ngc --family raster|contour|curve3d|cornered|constant-step\n\
  \x20          [--seed N] [--exact] [--inch] [--dialect linuxcnc|fanuc|siemens] [--chord MM]\n\
  \x20          [--tolerance MM] [--max-segment MM] [--step MM] [--feed MM_PER_MIN] [--blocks N]\n\
  \x20      contour-samples campaign OUT [--seed N] [--machine M.toml]\n\
  \x20      contour-samples smooth OUT --family fanuc|siemens|linuxcnc|arc|arc-chain [--seed N]\n\
  \x20          [--machine M.toml]\n\
  dense   a 3D finishing pass over z = 2*sin(x/7)*cos(y/5) - 5 (default 120000 blocks)\n\
  cam     a seeded CAM-style program, coordinates rounded as posts do (3 decimals mm, 4 inch)\n\
  \x20       or with --exact its exact twin (9/10 decimals); defaults: seed 1, mm, linuxcnc,\n\
  \x20       --chord 0.002 (chord tolerance, mm), --tolerance 0.01 (blend tolerance, mm),\n\
  \x20       --max-segment 2, --step 0.05 (constant-step), --feed 3000, --blocks 6000\n\
  campaign  the planner campaign's case of a seed (default 1): the program to OUT, its machine\n\
  \x20         to --machine (default: OUT with the extension .toml)\n\
  smooth    one smooth rest-to-rest path of a family and seed (default 1) on a random machine,\n\
  \x20         written as campaign writes; measure it with contour plan --optimum";

/// Why a command failed: its arguments (the usage follows the message) or writing a file.
enum Fault {
    Usage(String),
    Io(String),
}

impl From<String> for Fault {
    fn from(message: String) -> Fault {
        Fault::Usage(message)
    }
}

impl From<&str> for Fault {
    fn from(message: &str) -> Fault {
        Fault::Usage(message.to_owned())
    }
}

/// Prints a line of the report on stdout; a reader that has gone (`| head`) does not fail
/// the command, whose files are written by then.
fn say(line: std::fmt::Arguments<'_>) {
    let _ = writeln!(std::io::stdout(), "{line}");
}

/// Options and the output path after the command word.
struct Args<'a> {
    rest: std::slice::Iter<'a, String>,
    out: Option<PathBuf>,
}

impl<'a> Args<'a> {
    /// The next option as `(name, inline value)`, or `None` at the end; positional arguments
    /// become the output path.
    fn next_option(&mut self) -> Result<Option<(&'a str, Option<&'a str>)>, String> {
        for arg in self.rest.by_ref() {
            if let Some(option) = arg.strip_prefix("--") {
                return Ok(Some(match option.split_once('=') {
                    Some((name, value)) => (name, Some(value)),
                    None => (option, None),
                }));
            }
            if arg.starts_with('-') || self.out.is_some() {
                return Err(format!("unexpected argument '{arg}'"));
            }
            self.out = Some(PathBuf::from(arg));
        }
        Ok(None)
    }

    /// The value of `--name`: inline or the next argument.
    fn value(&mut self, name: &str, inline: Option<&'a str>) -> Result<&'a str, String> {
        inline
            .or_else(|| self.rest.next().map(String::as_str))
            .ok_or_else(|| format!("--{name} needs a value"))
    }

    /// The value of `--name` parsed as a `T`.
    fn parse<T: std::str::FromStr>(
        &mut self,
        name: &str,
        inline: Option<&'a str>,
    ) -> Result<T, String> {
        let v = self.value(name, inline)?;
        v.parse()
            .map_err(|_| format!("--{name}: '{v}' is not a valid value"))
    }
}

/// Creates `path` (and its directory) and runs `write` on a buffered writer to it.
fn write_file<T>(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<T>,
) -> Result<T, Fault> {
    let io = |at: &Path, e: std::io::Error| Fault::Io(format!("{}: {e}", at.display()));
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    }
    let file = File::create(path).map_err(|e| io(path, e))?;
    let mut w = BufWriter::new(file);
    write(&mut w)
        .and_then(|n| w.flush().map(|()| n))
        .map_err(|e| io(path, e))
}

fn dense(mut args: Args<'_>) -> Result<(), Fault> {
    let mut blocks = contour_samples::DEFAULT_DENSE_BLOCKS;
    while let Some((name, inline)) = args.next_option()? {
        match name {
            "blocks" => blocks = args.parse(name, inline)?,
            _ => return Err(Fault::Usage(format!("unknown option '--{name}'"))),
        }
    }
    let path = args.out.ok_or("missing output file OUT.ngc")?;
    let bytes = write_file(&path, |w| contour_samples::dense_finishing(w, blocks))?;
    say(format_args!(
        "wrote {}: {blocks} blocks, {bytes} bytes",
        path.display()
    ));
    Ok(())
}

fn cam(mut args: Args<'_>) -> Result<(), Fault> {
    let mut family = None;
    let mut spec = CamSpec::new(Family::Raster, 1);
    while let Some((name, inline)) = args.next_option()? {
        match name {
            "family" => {
                let v = args.value(name, inline)?;
                family = Some(Family::from_name(v).ok_or_else(|| {
                    format!(
                        "--family: '{v}' is not raster, contour, curve3d, cornered or constant-step"
                    )
                })?);
            }
            "dialect" => {
                let v = args.value(name, inline)?;
                spec.dialect = CamDialect::from_name(v)
                    .ok_or_else(|| format!("--dialect: '{v}' is not linuxcnc, fanuc or siemens"))?;
            }
            "seed" => spec.seed = args.parse(name, inline)?,
            "chord" => spec.chord_tolerance_mm = args.parse(name, inline)?,
            "tolerance" => spec.blend_tolerance_mm = args.parse(name, inline)?,
            "max-segment" => spec.max_segment_mm = args.parse(name, inline)?,
            "step" => spec.step_mm = args.parse(name, inline)?,
            "feed" => spec.feed_mm_per_min = args.parse(name, inline)?,
            "blocks" => spec.blocks_hint = args.parse(name, inline)?,
            "exact" | "inch" if inline.is_some() => {
                return Err(Fault::Usage(format!("--{name} takes no value")));
            }
            "exact" => spec.rounded = false,
            "inch" => spec.inch = true,
            _ => return Err(Fault::Usage(format!("unknown option '--{name}'"))),
        }
    }
    spec.family = family.ok_or("missing --family")?;
    spec.validate()?;
    let path = args.out.ok_or("missing output file OUT.ngc")?;
    let s = write_file(&path, |w| cam::write_cam(&spec, w))?;
    say(format_args!(
        "wrote {}: {} lines, {} feed blocks, {:.1} mm path, segments {:.4}-{:.4} mm, {} bytes",
        path.display(),
        s.lines,
        s.feed_blocks,
        s.path_length_mm,
        s.min_segment_mm,
        s.max_segment_mm,
        s.bytes
    ));
    Ok(())
}

fn campaign(mut args: Args<'_>) -> Result<(), Fault> {
    let mut seed = 1u64;
    let mut machine = None;
    while let Some((name, inline)) = args.next_option()? {
        match name {
            "seed" => seed = args.parse(name, inline)?,
            "machine" => machine = Some(PathBuf::from(args.value(name, inline)?)),
            _ => return Err(Fault::Usage(format!("unknown option '--{name}'"))),
        }
    }
    let (path, machine) = outputs(args.out, machine)?;
    let c = contour_samples::campaign::case(seed);
    write_file(&path, |w| w.write_all(c.program.as_bytes()))?;
    write_file(&machine, |w| {
        w.write_all(c.machine.to_toml_string().as_bytes())
    })?;
    say(format_args!(
        "wrote {} ({}, {} code lines, about {:.3} s of motion) and its machine {}",
        path.display(),
        c.dialect.name(),
        c.code_lines,
        c.estimate_s,
        machine.display()
    ));
    for control in &c.controls {
        say(format_args!("  the campaign test applies: {control}"));
    }
    say(format_args!(
        "check: contour simulate --verify --machine {} {}",
        machine.display(),
        path.display()
    ));
    Ok(())
}

/// The program path and the machine path (`--machine`, or OUT with the extension `.toml`).
fn outputs(out: Option<PathBuf>, machine: Option<PathBuf>) -> Result<(PathBuf, PathBuf), String> {
    let path = out.ok_or("missing output file OUT")?;
    let machine = machine.unwrap_or_else(|| path.with_extension("toml"));
    if machine == path {
        return Err(String::from("the machine file would overwrite the program"));
    }
    Ok((path, machine))
}

fn smooth(mut args: Args<'_>) -> Result<(), Fault> {
    let (mut seed, mut family, mut machine) = (1u64, None, None);
    while let Some((name, inline)) = args.next_option()? {
        match name {
            "seed" => seed = args.parse(name, inline)?,
            "family" => {
                let v = args.value(name, inline)?;
                family = Some(smooth::Family::from_name(v).ok_or_else(|| {
                    format!("--family: '{v}' is not fanuc, siemens, linuxcnc, arc or arc-chain")
                })?);
            }
            "machine" => machine = Some(PathBuf::from(args.value(name, inline)?)),
            _ => return Err(Fault::Usage(format!("unknown option '--{name}'"))),
        }
    }
    let family = family.ok_or("missing --family")?;
    let (path, machine) = outputs(args.out, machine)?;
    let c = smooth::case(seed, family);
    write_file(&path, |w| w.write_all(c.program.as_bytes()))?;
    write_file(&machine, |w| {
        w.write_all(c.machine.to_toml_string().as_bytes())
    })?;
    say(format_args!(
        "wrote {} ({}: {}) and its machine {}",
        path.display(),
        c.dialect.name(),
        c.description,
        machine.display()
    ));
    say(format_args!(
        "measure: contour plan --optimum --machine {} {}",
        machine.display(),
        path.display()
    ));
    Ok(())
}

fn run(args: &[String]) -> Result<(), Fault> {
    let mut rest = args.iter();
    let command = rest.next().map(String::as_str);
    let args = Args { rest, out: None };
    match command {
        Some("dense") => dense(args),
        Some("cam") => cam(args),
        Some("campaign") => campaign(args),
        Some("smooth") => smooth(args),
        Some("-h" | "--help") => {
            say(format_args!("{USAGE}"));
            Ok(())
        }
        Some(other) => Err(Fault::Usage(format!("unknown command '{other}'"))),
        None => Err(Fault::Usage(String::from("missing command"))),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Fault::Usage(e)) => {
            eprintln!("contour-samples: {e}\n{USAGE}");
            ExitCode::from(2)
        }
        Err(Fault::Io(e)) => {
            eprintln!("contour-samples: {e}");
            ExitCode::from(1)
        }
    }
}
