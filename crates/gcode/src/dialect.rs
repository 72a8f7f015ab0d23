//! G-code dialects and their automatic detection.

/// A G-code dialect: decides comment syntax, address forms and a few code meanings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dialect {
    /// RS274/NGC as LinuxCNC reads it: `( )` and `;` comments, blanks inside numbers,
    /// `#` parameters and `[ ]` expressions.
    LinuxCnc,
    /// Fanuc: `( )` comments, `;` ends the block, `O` program numbers, `G06.2` NURBS with bare
    /// `K` knot blocks.
    Fanuc,
    /// Siemens SINUMERIK 840D: `;` comments, `NAME=value` addresses, keywords (`BSPLINE`,
    /// `SOFT`, `DYNFINISH`...) and calls (`CYCLE832(...)`, `MSG("...")`).
    Siemens,
}

impl Dialect {
    /// Parses `linuxcnc`, `fanuc` or `siemens` (case-insensitive).
    pub fn from_name(name: &str) -> Option<Dialect> {
        match name.to_ascii_lowercase().as_str() {
            "linuxcnc" | "rs274" | "ngc" => Some(Dialect::LinuxCnc),
            "fanuc" => Some(Dialect::Fanuc),
            "siemens" | "sinumerik" => Some(Dialect::Siemens),
            _ => None,
        }
    }

    /// The lower-case name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Dialect::LinuxCnc => "linuxcnc",
            Dialect::Fanuc => "fanuc",
            Dialect::Siemens => "siemens",
        }
    }

    /// Whether blanks may appear inside words and numbers (RS274 rule).
    pub fn blanks_in_numbers(self) -> bool {
        self == Dialect::LinuxCnc
    }
}

/// Guesses the dialect from the first bytes of a program (the first 64 KiB are plenty).
///
/// Heuristics, strongest first; each hit adds to the dialect's score, the highest score wins,
/// ties and no hits give LinuxCNC:
/// - Siemens: a `%_N_` header, `;$PATH=`, the keywords `BSPLINE`, `CYCLE832`, `CYCLE81(` to
///   `CYCLE83(`, `MCALL`, `SOFT`, `BRISK`, `FFWON`, `DYNNORM`..`DYNFINISH`,
///   `COMPCAD`/`COMPON`/`COMPCURV`, `TRAORI`, `MSG(`, or a `NAME=` address such as `SD=`,
///   `PL=`, `ADIS=`, `CTOL=`.
/// - Fanuc: a line starting with `O` and digits (program number), `G06.2`/`G6.2` followed by
///   bare `K` lines, `G05 P10000`, `G05.1 Q1`, `M98`/`M99`.
/// - LinuxCNC: `#<` named parameters, `o<` or `oNNN sub|call|if|while` words, `G5.2`, `G64 P`.
pub fn detect(head: &[u8]) -> Dialect {
    let mut siemens = 0u32;
    let mut fanuc = 0u32;
    let mut linuxcnc = 0u32;
    // One upper-case copy without comments; keywords are then counted over all of it.
    let mut code = alloc::vec::Vec::with_capacity(head.len());
    for raw in head.split(|&b| b == b'\n') {
        let line = raw.trim_ascii();
        if line.is_empty() {
            continue;
        }
        let upper: alloc::vec::Vec<u8> = line.iter().map(u8::to_ascii_uppercase).collect();
        if upper.starts_with(b"%_N_") || upper.starts_with(b";$PATH=") {
            siemens += 10;
        }
        let stripped = strip_comment(&upper);
        let first = stripped.first().copied();
        if first == Some(b'O') && stripped.get(1).is_some_and(u8::is_ascii_digit) {
            // LinuxCNC O words carry a keyword (sub, call, repeat...); Fanuc program numbers
            // stand alone or with a comment.
            let mut after = stripped[1..]
                .iter()
                .skip_while(|b| b.is_ascii_digit() || **b == b' ');
            if after.next().is_some_and(u8::is_ascii_alphabetic) {
                linuxcnc += 5;
            } else {
                fanuc += 3;
            }
        }
        if first == Some(b'K') {
            fanuc += 1;
        }
        code.extend_from_slice(&stripped);
        code.push(b'\n');
    }
    let count = |needle: &[u8]| memchr::memmem::find_iter(&code, needle).count() as u32;
    for kw in [
        &b"BSPLINE"[..],
        b"CYCLE832",
        b"CYCLE81(",
        b"CYCLE82(",
        b"CYCLE83(",
        b"MCALL",
        b"SOFT",
        b"BRISK",
        b"FFWON",
        b"FFWOF",
        b"DYNNORM",
        b"DYNPOS",
        b"DYNROUGH",
        b"DYNSEMIFIN",
        b"DYNFINISH",
        b"COMPCAD",
        b"COMPON",
        b"COMPCURV",
        b"COMPOF",
        b"TRAORI",
        b"MSG(",
        b"SD=",
        b"PL=",
        b"PW=",
        b"ADIS=",
        b"CTOL=",
        b"G641",
        b"G642",
        b"G645",
    ] {
        siemens += 3 * count(kw);
    }
    fanuc += 3 * (count(b"G06.2") + count(b"G05P10000") + count(b"G05 P10000"));
    fanuc += 2 * (count(b"G05.1") + count(b"M98") + count(b"M99"));
    linuxcnc += 5 * (count(b"#<") + count(b"O<") + count(b"G5.2"));
    linuxcnc += 2 * (count(b"G64P") + count(b"G64 P"));
    if siemens > fanuc && siemens > linuxcnc {
        Dialect::Siemens
    } else if fanuc > linuxcnc {
        Dialect::Fanuc
    } else {
        Dialect::LinuxCnc
    }
}

/// The line without `;` comments and `( )` comments, so keywords inside comments do not
/// count; a bracket right after a name (a Siemens call such as `CYCLE832(`) is kept.
fn strip_comment(line: &[u8]) -> alloc::vec::Vec<u8> {
    let mut out = alloc::vec::Vec::with_capacity(line.len());
    let mut i = 0;
    while i < line.len() {
        let b = line[i];
        if b == b';' {
            break;
        }
        if b == b'(' && !out.last().is_some_and(u8::is_ascii_alphanumeric) {
            while i < line.len() && line[i] != b')' {
                i += 1;
            }
        } else {
            out.push(b);
        }
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detects_each_dialect() {
        assert_eq!(detect(b"%_N_PART_MPF\nG1 X10\n"), Dialect::Siemens);
        assert_eq!(detect(b"G1 X0\nBSPLINE SD=3 X1 PL=1\n"), Dialect::Siemens);
        assert_eq!(detect(b"CYCLE832(0.01,_FINISH,1)\n"), Dialect::Siemens);
        assert_eq!(
            detect(b"G0 X10 Y10\nMCALL CYCLE81(10, 0, 2, -5)\nX20\nMCALL\n"),
            Dialect::Siemens
        );
        assert_eq!(detect(b"%\nO1000 (PART)\nG01 X0\n"), Dialect::Fanuc);
        assert_eq!(
            detect(b"G05 P10000\nG06.2 P4 K0. X0 Y0\nK1.\n"),
            Dialect::Fanuc
        );
        assert_eq!(detect(b"#<depth> = 2\nG1 Z-#<depth>\n"), Dialect::LinuxCnc);
        assert_eq!(detect(b"G1 X1 Y2 F100\n"), Dialect::LinuxCnc);
        assert_eq!(detect(b"o100 sub\n"), Dialect::LinuxCnc);
        assert_eq!(detect(b"o100 repeat [3]\n"), Dialect::LinuxCnc);
        assert_eq!(detect(b"O0001\nG0 X0\n"), Dialect::Fanuc);
    }

    #[test]
    fn keywords_in_comments_do_not_count() {
        assert_eq!(
            detect(b"G1 X1 (BSPLINE SOFT CYCLE832)\n"),
            Dialect::LinuxCnc
        );
        assert_eq!(detect(b"G1 X1 ; SD=3 BSPLINE\n"), Dialect::LinuxCnc);
    }
}
