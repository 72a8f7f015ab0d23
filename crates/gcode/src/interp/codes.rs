//! G and M code numbers, their modal groups, and validation of the number itself.

use crate::dialect::Dialect;
use alloc::format;
use alloc::string::String;

/// Modal groups (RS274/NGC Table 4 with LinuxCNC and Siemens additions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Non-modal (G4, G9, G10, G28, G30, G53, G92...).
    NonModal,
    /// Motion.
    Motion,
    /// Plane selection.
    Plane,
    /// Distance mode.
    Distance,
    /// Arc centre distance mode.
    ArcDistance,
    /// Feed-rate mode.
    FeedMode,
    /// Units.
    Units,
    /// Cutter compensation.
    CutterComp,
    /// Tool length offset.
    ToolLength,
    /// Canned-cycle return mode.
    CannedReturn,
    /// Coordinate system.
    CoordSystem,
    /// Path control.
    PathControl,
    /// Spindle speed mode (G96/G97).
    SpindleMode,
    /// Siemens exact-stop criterion (G601..G603).
    ExactStopCriterion,
    /// Fanuc high-precision contour control (G05, G05.1).
    HighPrecision,
    /// LinuxCNC lathe diameter (G7) or radius (G8) mode.
    LatheDiameter,
}

/// A G code as `round(10 * value)`: `G1` = 10, `G6.2` = 62, `G641` = 6410.
pub type GCode = u16;

/// Reads a G number: negative → error, not within 0.001 of a tenth → error (LinuxCNC rule).
pub fn g_key(value: f64) -> Result<GCode, &'static str> {
    if value < 0.0 {
        return Err("Negative g code used");
    }
    let tenths = value * 10.0;
    let r = libm::round(tenths);
    if (tenths - r).abs() > 0.001 || r > 9999.0 {
        return Err("G-code out of range");
    }
    Ok(r as GCode)
}

/// Reads an M number: a non-negative integer up to 999.
pub fn m_key(value: f64) -> Result<u16, &'static str> {
    if value < 0.0 {
        return Err("Negative m code used");
    }
    let r = libm::round(value);
    if (value - r).abs() > 1e-4 || r > 999.0 {
        return Err("M code out of range");
    }
    Ok(r as u16)
}

/// The group of a G code in `dialect`, or `None` when the code is unknown there.
pub fn g_group(dialect: Dialect, g: GCode) -> Option<Group> {
    use Group::*;
    let siemens = dialect == Dialect::Siemens;
    let fanuc = dialect == Dialect::Fanuc;
    Some(match g {
        0 | 10 | 20 | 30 | 800 => Motion,
        50 | 51 if fanuc => HighPrecision,
        50 | 51 | 52 | 62 => Motion,
        53 if !fanuc && !siemens => NonModal,
        40 | 90 | 100 | 280 | 300 | 530 | 520 | 920 | 921 | 922 | 923 => NonModal,
        170 | 180 | 190 => Plane,
        900 | 910 => Distance,
        901 | 911 => ArcDistance,
        930 | 940 | 950 => FeedMode,
        200 | 210 => Units,
        700 | 710 | 7000 | 7100 if siemens => Units,
        400 | 410 | 420 => CutterComp,
        411 | 421 if dialect == Dialect::LinuxCnc => CutterComp,
        430 | 490 => ToolLength,
        980 | 990 => CannedReturn,
        540 | 550 | 560 | 570 | 580 | 590 => CoordSystem,
        5000 | 5001 if siemens => CoordSystem,
        610 | 611 | 640 => PathControl,
        600 | 6410 | 6420 | 6450 if siemens => PathControl,
        6010 | 6020 | 6030 if siemens => ExactStopCriterion,
        960 | 970 => SpindleMode,
        730 | 740 | 810..=890 => Motion,
        // Known codes contour does not implement: reported as unsupported by the interpreter.
        330 | 331 | 382..=385 | 760 => Motion,
        700 | 710 | 711 | 712 | 720 | 721 | 722 if !siemens => NonModal,
        70 | 80 if dialect == Dialect::LinuxCnc => LatheDiameter,
        171 | 181 | 191 | 591 | 592 | 593 | 150 | 160 | 680 | 690 | 70 | 80 => NonModal,
        431 | 432 => ToolLength,
        _ => return None,
    })
}

/// Known G codes that contour rejects with an `unsupported` diagnostic in `dialect`, and why.
pub fn g_unsupported(dialect: Dialect, g: GCode) -> Option<&'static str> {
    let siemens = dialect == Dialect::Siemens;
    Some(match g {
        730 | 740 | 810..=890 if siemens => {
            "G73, G74, G81-G89 are not Siemens codes (Siemens drills with CYCLE81-CYCLE83)"
        }
        760 => {
            "G76 (LinuxCNC threading, Fanuc fine boring) needs spindle synchronisation or an oriented spindle stop, which contour does not model"
        }
        870 => {
            "G87 back boring needs an oriented spindle stop (M19), which contour's events do not have"
        }
        880 => {
            "G88 stops for the operator to retract the tool by hand, which a planned program cannot model"
        }
        700 | 710 | 711 | 712 | 720 | 721 | 722 if !siemens => {
            "lathe cycles (G70, G71, G72) are not supported"
        }
        150 | 160 => "polar coordinates (G15/G16) are not supported",
        330 | 331 if dialect != Dialect::LinuxCnc => {
            "G33 and G33.1 are implemented as LinuxCNC's threading and rigid tapping only"
        }
        382..=385 => "probing (G38.x) is not supported",
        520 => "G52 local offsets are not supported",
        171 | 181 | 191 => "planes G17.1, G18.1, G19.1 (UVW) are not supported",
        591..=593 => "coordinate systems G59.1-G59.3 are not supported",
        680 => "coordinate rotation (G68) is not supported",
        70 if dialect != Dialect::LinuxCnc => "lathe diameter mode (G7) is LinuxCNC's",
        431 | 432 => "dynamic tool length offsets (G43.1/G43.2) are not supported",
        923 => "G92.3 (restore offsets from parameters) is not supported",
        _ => return None,
    })
}

/// M-code groups for the one-per-group rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MGroup {
    /// M0 M1 M2 M30 M60 (and Siemens M17).
    Stop,
    /// M6.
    ToolChange,
    /// M3 M4 M5.
    Spindle,
    /// M7 M8 M9 (M7 and M8 may appear together).
    Coolant,
    /// M48 M49 and the LinuxCNC override controls M50-M53.
    Override,
    /// M98 M99: numbered subprogram call and return (LinuxCNC and Fanuc).
    Subprogram,
    /// M73: save the modal state, restored on return from the subroutine (LinuxCNC).
    ModalState,
    /// M62-M68: motion-synchronised and immediate I/O (LinuxCNC group 5).
    Io,
    /// M100-M199: user M codes (LinuxCNC group 10).
    User,
}

/// The group of an M code, or `None` when contour does not know it.
pub fn m_group(dialect: Dialect, m: u16) -> Option<MGroup> {
    Some(match m {
        0 | 1 | 2 | 30 | 60 => MGroup::Stop,
        17 if dialect == Dialect::Siemens => MGroup::Stop,
        6 => MGroup::ToolChange,
        3..=5 => MGroup::Spindle,
        7..=9 => MGroup::Coolant,
        48..=53 => MGroup::Override,
        98 | 99 if dialect != Dialect::Siemens => MGroup::Subprogram,
        73 if dialect == Dialect::LinuxCnc => MGroup::ModalState,
        62..=68 if dialect == Dialect::LinuxCnc => MGroup::Io,
        100..=199 if dialect == Dialect::LinuxCnc => MGroup::User,
        _ => return None,
    })
}

/// `62` → `6.2`, `10` → `1`.
pub(crate) fn fmt_code(g: GCode) -> String {
    if g.is_multiple_of(10) {
        format!("{}", g / 10)
    } else {
        format!("{}.{}", g / 10, g % 10)
    }
}
