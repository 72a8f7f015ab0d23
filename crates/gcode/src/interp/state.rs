//! The modal state of the interpreter and its unit and offset arithmetic.

use super::cycles::{CycleCode, CycleModes};
use super::sync::SyncKind;
use crate::block::Arg;
use crate::command::{
    Axes, BlendKind, Compressor, Dynamics, Modes, PathControl, Plane, SpindleDir,
};
use crate::config::{InterpConfig, Tool};
use crate::dialect::Dialect;
use alloc::format;
use alloc::rc::Rc;
use alloc::string::String;
use alloc::vec::Vec;

/// Active motion mode (group 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// G80 or start-up: axis words are an error.
    None,
    /// G0.
    Rapid,
    /// G1.
    Linear,
    /// G2 (clockwise) / G3.
    Arc {
        /// G2.
        clockwise: bool,
    },
    /// G5 cubic Bézier.
    Cubic,
    /// G5.1 quadratic Bézier.
    Quadratic,
    /// G5.2 LinuxCNC NURBS.
    Nurbs52,
    /// G6.2 NURBS (Fanuc or LinuxCNC form).
    Nurbs62,
    /// Siemens BSPLINE.
    Bspline,
    /// A canned cycle (G73, G74, G81-G89): axis words drill at the point.
    Cycle(CycleCode),
    /// LinuxCNC G33 or G33.1: a feed move at the pitch K times the spindle speed.
    Sync(SyncKind),
}

impl Motion {
    /// The mode of a group-1 G code.
    pub fn from_code(g: u16, dialect: Dialect) -> Motion {
        match g {
            0 => Motion::Rapid,
            10 => Motion::Linear,
            20 => Motion::Arc { clockwise: true },
            30 => Motion::Arc { clockwise: false },
            50 if dialect != Dialect::Fanuc => Motion::Cubic,
            51 if dialect != Dialect::Fanuc => Motion::Quadratic,
            52 => Motion::Nurbs52,
            62 => Motion::Nurbs62,
            330 if dialect == Dialect::LinuxCnc => Motion::Sync(SyncKind::Thread),
            331 if dialect == Dialect::LinuxCnc => Motion::Sync(SyncKind::RigidTap),
            _ => CycleCode::from_g(g).map_or(Motion::None, Motion::Cycle),
        }
    }
}

/// Feed-rate mode (group 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeedMode {
    /// G94: units per minute.
    PerMinute,
    /// G93: inverse time.
    InverseTime,
    /// G95: units per revolution.
    PerRevolution,
}

/// Path-control mode (group 13 / Siemens group 10).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathMode {
    /// G61.1 / G60.
    ExactStop,
    /// G61.
    ExactPath,
    /// G64 and the Siemens rounding modes.
    Blend(BlendKind),
}

/// Everything modal.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Current position, machine coordinates.
    pub pos: Axes,
    /// Motion mode.
    pub motion: Motion,
    /// Arc plane.
    pub plane: Plane,
    /// G20 active.
    pub inch: bool,
    /// G90 (true) or G91.
    pub absolute: bool,
    /// G90.1 (true) or G91.1.
    pub arc_absolute: bool,
    /// Feed mode.
    pub feed_mode: FeedMode,
    /// Programmed F, program units per minute (or per revolution, or inverse minutes).
    pub feed: f64,
    /// Spindle speed, rpm.
    pub spindle_rpm: f64,
    /// Spindle direction (M3, M4, M5).
    pub spindle: SpindleDir,
    /// Tool selected by T.
    pub tool_selected: u32,
    /// Tool in the spindle after M6.
    pub tool_loaded: u32,
    /// Work offset index 0..6 (G54..G59); `usize::MAX` = none (Siemens G500).
    pub coord: usize,
    /// Work offsets G54..G59 (set from the machine, changed by G10 L2/L20), mm.
    pub work_offsets: Rc<[Axes; 6]>,
    /// Rotation of each work system about Z (G10 L2 R), degrees counter-clockwise.
    pub rotations: [f64; 6],
    /// The running tool table: the machine's, changed by G10 L1/L10.
    pub tools: Rc<Vec<Tool>>,
    /// G7 lathe diameter mode: X words are diameters (LinuxCNC).
    pub diameter_mode: bool,
    /// G92 offset, mm.
    pub g92: Axes,
    /// G43 tool length along Z, mm.
    pub tool_length_mm: f64,
    /// Cutter radius compensation (G41/G42); `None` = G40.
    pub comp: Option<super::comp::Mode>,
    /// Path mode.
    pub path: PathMode,
    /// G64 P, mm.
    pub p_tolerance_mm: Option<f64>,
    /// Siemens ADIS (G641 rounding distance of feed moves), mm.
    pub adis_mm: f64,
    /// Siemens ADISPOS (G641 rounding distance of rapids), mm.
    pub adispos_mm: f64,
    /// Siemens CTOL, mm.
    pub ctol_mm: Option<f64>,
    /// Tolerance of the last CYCLE832, mm.
    pub cycle832_mm: Option<f64>,
    /// The dialect, whose rules select the smoothing.
    pub dialect: Dialect,
    /// Siemens compressor selection (COMPON, COMPCURV, COMPCAD, COMPOF).
    pub compressor: Compressor,
    /// Fanuc high-precision contour control (G05 P10000, G05.1 Q1).
    pub high_precision: bool,
    /// LinuxCNC G64 Q naive-CAM tolerance, mm; `None` = as P.
    pub naive_cam_mm: Option<f64>,
    /// Mist coolant on.
    pub mist: bool,
    /// Flood coolant on.
    pub flood: bool,
    /// Other modes carried on moves.
    pub modes: Modes,
    /// G9 on the block being executed (never set in the committed state).
    pub exact_stop_here: bool,
    /// The last move was a G33 move: the planner stops before the next move of another kind.
    pub synced: bool,
    /// P, Q of the last G5 (for tangent continuation when I, J are omitted), program units.
    pub last_g5_pq: Option<[f64; 2]>,
    /// Canned cycles: G98/G99, the sticky words, the Siemens modal call.
    pub cycle: CycleModes,
}

impl State {
    /// Start-up state: origin, G17 G21 G90 G91.1 G94 G64 SOFT DYNNORM, no motion mode.
    pub fn initial(config: &InterpConfig, dialect: Dialect) -> Self {
        State {
            pos: [0.0; 6],
            motion: Motion::None,
            plane: Plane::Xy,
            inch: false,
            absolute: true,
            arc_absolute: false,
            feed_mode: FeedMode::PerMinute,
            feed: 0.0,
            spindle_rpm: 0.0,
            spindle: SpindleDir::Off,
            tool_selected: 0,
            tool_loaded: 0,
            coord: 0,
            work_offsets: Rc::new(config.work_offsets),
            rotations: [0.0; 6],
            tools: Rc::new(config.tools.clone()),
            diameter_mode: false,
            g92: [0.0; 6],
            tool_length_mm: 0.0,
            comp: None,
            path: PathMode::Blend(BlendKind::G64),
            p_tolerance_mm: None,
            adis_mm: 0.0,
            adispos_mm: 0.0,
            ctol_mm: None,
            cycle832_mm: None,
            dialect,
            compressor: Compressor::Off,
            high_precision: false,
            naive_cam_mm: None,
            mist: false,
            flood: false,
            modes: Modes {
                path: PathControl::Blend {
                    kind: BlendKind::G64,
                    tolerance_mm: config.path_tolerance_mm,
                },
                exact_stop_here: false,
                soft: true,
                dynamics: Dynamics::Norm,
                feed_forward: false,
                smoothing_mm: 0.0,
            },
            last_g5_pq: None,
            exact_stop_here: false,
            synced: false,
            cycle: CycleModes::default(),
        }
    }

    /// M2/M30 reset (RS274 §3.6.1): G54, G92 cleared, G17, G90, G94, M5, M9, motion G1;
    /// position, parameters, work offsets with their rotations, the tool table and G7/G8 stay.
    pub fn program_end_reset(&mut self, config: &InterpConfig) {
        let (pos, work, tools) = (self.pos, self.work_offsets.clone(), self.tools.clone());
        let (rotations, diameter_mode) = (self.rotations, self.diameter_mode);
        *self = State::initial(config, self.dialect);
        self.pos = pos;
        self.work_offsets = work;
        self.rotations = rotations;
        self.tools = tools;
        self.diameter_mode = diameter_mode;
        self.motion = Motion::Linear;
    }

    /// Factor from program units to mm for linear axes.
    pub fn lin_scale(&self) -> f64 {
        if self.inch { 25.4 } else { 1.0 }
    }

    /// Factor from program units for axis `i` (rotary axes stay in degrees).
    pub fn scale(&self, i: usize) -> f64 {
        if i < 3 { self.lin_scale() } else { 1.0 }
    }

    /// Work offset plus tool length of axis `i`, mm.
    pub fn fixed_offset(&self, i: usize, _config: &InterpConfig) -> f64 {
        let work = self.work_offsets.get(self.coord).map_or(0.0, |w| w[i]);
        work + if i == 2 { self.tool_length_mm } else { 0.0 }
    }

    /// Program-to-machine offset of axis `i`, mm.
    pub fn offset(&self, i: usize, config: &InterpConfig) -> f64 {
        self.fixed_offset(i, config) + self.g92[i]
    }

    /// The modes to attach to a move (a rapid when `rapid`), with the tolerance resolved.
    ///
    /// Under G641 the tolerance is the rounding distance (ADIS for feed moves, ADISPOS for
    /// rapids): the planner starts the blend at most that far before the corner, which also
    /// bounds the deviation. Without one, G641 rounds like G64.
    pub fn move_modes(&self, config: &InterpConfig, rapid: bool) -> Modes {
        let default = config.path_tolerance_mm;
        let path = match self.path {
            PathMode::ExactStop => PathControl::ExactStop,
            PathMode::ExactPath => PathControl::ExactPath,
            PathMode::Blend(kind) => {
                let tolerance_mm = match kind {
                    BlendKind::G64 => self.p_tolerance_mm.or(self.ctol_mm).unwrap_or(default),
                    BlendKind::G641 => {
                        let distance = if rapid { self.adispos_mm } else { self.adis_mm };
                        if distance > 0.0 { distance } else { default }
                    }
                    _ => self.ctol_mm.or(self.cycle832_mm).unwrap_or(default),
                };
                PathControl::Blend { kind, tolerance_mm }
            }
        };
        Modes {
            path,
            exact_stop_here: self.exact_stop_here,
            smoothing_mm: if rapid {
                0.0
            } else {
                self.smoothing_mm(path, default)
            },
            ..self.modes
        }
    }

    /// The smoothing band of feed moves under `path`, mm (0 = off), by the dialect's rule:
    /// LinuxCNC smooths under G64 within Q (as P when Q is not given, never above P; `G64 Q0`
    /// turns it off); Siemens under COMPON, COMPCURV or COMPCAD (CYCLE832 selects COMPCAD)
    /// within CTOL, else the CYCLE832 tolerance, else the machine's; Fanuc under G05.1 Q1 or
    /// G05 P10000 within the machine's tolerance. Exact stop and exact path modes never smooth.
    fn smoothing_mm(&self, path: PathControl, default_mm: f64) -> f64 {
        let PathControl::Blend { tolerance_mm, .. } = path else {
            return 0.0;
        };
        match self.dialect {
            Dialect::LinuxCnc => self
                .naive_cam_mm
                .map_or(tolerance_mm, |q| q.min(tolerance_mm)),
            Dialect::Siemens if self.compressor != Compressor::Off => {
                self.ctol_mm.or(self.cycle832_mm).unwrap_or(default_mm)
            }
            Dialect::Fanuc if self.high_precision => default_mm,
            _ => 0.0,
        }
    }
}

/// Applies `CYCLE832(tolerance, mode, orientation tolerance)`.
///
/// Mode: a symbol (`_OFF`, `_FINISH`, `_SEMIFIN`, `_ROUGH`, optionally with `_ORI_`/`_TOP_`
/// prefixes or `+` sums) or a number whose units digit selects 0 deselect, 1 finishing
/// (DYNFINISH), 2 semi-finishing (DYNSEMIFIN), 3 roughing (DYNROUGH), 4 smooth finishing
/// (DYNFINISH); in the legacy six-digit form the hundred-thousands digit selects the compressor
/// (0 COMPOF, 1 COMPCAD, 2 COMPCURV), the ten-thousands digit feed-forward (1 FFWON, 2 BRISK)
/// and the thousands digit the blend (0 G64, 1 G641, 2 G642). `CYCLE832()` deselects.
/// Selection sets the blend tolerance, COMPCAD and FFWON unless the legacy digits say otherwise.
pub fn cycle832(st: &mut State, args: &[Arg]) -> Result<(), String> {
    let tol = match args.first() {
        None | Some(Arg::Empty) => None,
        Some(Arg::Number(t)) if *t >= 0.0 => Some(*t * st.lin_scale()),
        Some(other) => {
            return Err(format!(
                "CYCLE832 tolerance must be a non-negative number, got {other:?}"
            ));
        }
    };
    let (technology, legacy) = match args.get(1) {
        None | Some(Arg::Empty) => (0, None),
        Some(Arg::Number(m)) => {
            let m = libm::round(*m) as i64;
            ((m % 10) as u8, (m >= 10_000).then_some(m))
        }
        Some(Arg::Symbol(s)) => {
            let t = if s.contains("_SEMIFIN") {
                2
            } else if s.contains("_FINISH") {
                1
            } else if s.contains("_ROUGH") {
                3
            } else if s.contains("_OFF") {
                0
            } else {
                return Err(format!("CYCLE832 mode {s} is not known"));
            };
            (t, None)
        }
        Some(other) => {
            return Err(format!(
                "CYCLE832 mode must be a number or symbol, got {other:?}"
            ));
        }
    };
    if technology == 0 || tol.is_none() {
        st.path = PathMode::Blend(BlendKind::G64);
        st.cycle832_mm = None;
        st.modes.dynamics = Dynamics::Norm;
        st.compressor = Compressor::Off;
        st.modes.feed_forward = false;
        return Ok(());
    }
    st.modes.dynamics = match technology {
        2 => Dynamics::SemiFinish,
        3 => Dynamics::Rough,
        _ => Dynamics::Finish,
    };
    st.cycle832_mm = tol;
    st.path = PathMode::Blend(BlendKind::Cycle832);
    st.compressor = Compressor::Cad;
    st.modes.feed_forward = true;
    if let Some(m) = legacy {
        st.compressor = match (m / 100_000) % 10 {
            0 => Compressor::Off,
            2 => Compressor::Curvature,
            _ => Compressor::Cad,
        };
        match (m / 10_000) % 10 {
            0 => st.modes.feed_forward = false,
            2 => st.modes.soft = false,
            _ => st.modes.feed_forward = true,
        }
        st.path = PathMode::Blend(match (m / 1000) % 10 {
            0 => BlendKind::G64,
            1 => BlendKind::G641,
            _ => BlendKind::G642,
        });
        st.ctol_mm = tol;
    }
    Ok(())
}
