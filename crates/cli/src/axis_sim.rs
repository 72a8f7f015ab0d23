//! `contour axis-sim`: the simulated axis process. Subscribes to the machine's setpoint
//! service, drives a servo model per axis (`contour-axis-sim`, with the parameters of the
//! machine file's `[servo]` section), checks the stream and prints a summary when the
//! end-of-program setpoint arrives.
//!
//! The trace (`--trace`) has the columns of `contour simulate --trace`
//! (`t,x,y,z[,a,b,c],v,line`, `t = seq·T` from the integer `seq`, shortest-round-trip floats)
//! followed by the following error per axis (`ex,ey,ez[,ea,eb,ec]`, mm). `v` is the norm of
//! the setpoint's velocity vector (the setpoint carries no path speed), so it can differ from
//! the simulator's path speed in the last bits; every other shared column is identical.

use crate::axis_io::IoLog;
use crate::program::load_machine;
use crate::{EXIT_FAILED, EXIT_USAGE};
use contour_axis_sim::{AxisSim, Report, SimConfig};
use contour_ipc::{
    AXES, FLAG_END_OF_PROGRAM, FLAG_FAULT, IpcConfig, IpcError, PeerState, Setpoint,
    SetpointSubscriber,
};
use contour_kernel::trace::{AXIS_NAMES, TraceLayout, TraceRow};
use contour_machine::Machine;
use serde_json::{Value, json};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Options of `contour axis-sim`.
#[derive(clap::Args, Debug, Clone)]
pub struct AxisSimArgs {
    /// Machine description (TOML); the built-in default machine when left out.
    #[arg(long)]
    pub machine: Option<PathBuf>,
    /// Write what was received (t,x,y,z[,a,b,c],v,line as `simulate --trace`, then the
    /// following errors ex,ey,ez[,ea,eb,ec]).
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Service (machine) name to subscribe to instead of the machine's name (tests).
    #[arg(long, hide = true)]
    pub service_name: Option<String>,
    /// How long to wait for the publisher and between setpoints, s.
    #[arg(long, hide = true, default_value_t = 30.0)]
    pub timeout_s: f64,
    /// A setpoint arriving this much later than the earliest one (relative to its
    /// commanded time) counts as late, us.
    #[arg(long, hide = true, default_value_t = 2000.0)]
    pub late_after_us: f64,
    /// Programs to receive before exiting (from `contour daemon`, which runs them one
    /// after another); one summary per program.
    #[arg(long, default_value_t = 1)]
    pub programs: u32,
}

/// The servo parameters and limits the simulation runs with.
fn sim_config(m: &Machine, late_after_us: f64) -> SimConfig {
    let limits = m.axis_limits();
    let mut max_velocity = [0.0; AXES];
    for (v, (feed, rapid)) in max_velocity
        .iter_mut()
        .zip(limits.velocity.iter().zip(&limits.rapid))
    {
        *v = feed.max(*rapid);
    }
    SimConfig {
        period_s: f64::from(m.interpolator.period_us) * 1e-6,
        axes: if m.has_rotary_axes() { 6 } else { 3 },
        servo: m.servo,
        max_velocity,
        max_acceleration: limits.acceleration,
        late_after_ns: (late_after_us * 1e3).max(0.0) as u64,
    }
}

/// The JSON summary of a report and the program's I/O events.
fn summary(
    report: &Report,
    io: &IoLog,
    config: &SimConfig,
    service: &str,
    fault: Option<&str>,
) -> Value {
    let axes: serde_json::Map<String, Value> = report
        .axes
        .iter()
        .zip(AXIS_NAMES)
        .zip(&config.servo)
        .map(|((a, name), s)| {
            (
                name.to_owned(),
                json!({
                    "following_error_max_mm": a.following_error_max_mm,
                    "following_error_rms_mm": a.following_error_rms_mm,
                    "velocity_ratio": a.velocity_ratio,
                    "acceleration_ratio": a.acceleration_ratio,
                    "servo": {
                        "kp_per_s": s.kp_per_s,
                        "kv_rad_s": s.kv_rad_s,
                        "ti_s": s.ti_s,
                        "inertia_kg": s.inertia_kg,
                        "viscous_n_s_per_m": s.viscous_n_s_per_m,
                        "coulomb_n": s.coulomb_n,
                        "force_limit_n": s.force_limit_n,
                    },
                }),
            )
        })
        .collect();
    let (io_events, outputs) = io.to_json();
    let ok = !report.discontinuous()
        && !report.limit_violation()
        && report.end_of_program
        && fault.is_none();
    json!({
        "service": service,
        "period_us": config.period_s * 1e6,
        "received": report.received,
        "first_seq": report.first_seq,
        "last_seq": report.last_seq,
        "gaps": report.gaps,
        "missing": report.missing,
        "duplicates": report.duplicates,
        "late": report.late,
        "max_late_us": report.max_late_ns as f64 * 1e-3,
        "end_of_program": report.end_of_program,
        "limit_violation": report.limit_violation(),
        "fault": fault,
        "ok": ok,
        "axes": axes,
        "io_events": io_events,
        "outputs": outputs,
    })
}

/// Writes the trace row of setpoint `sp`, whose following errors are `errors`, into `row`
/// and then `w`.
fn trace_row(
    w: &mut impl Write,
    row: &mut String,
    sp: &Setpoint,
    period_s: f64,
    layout: TraceLayout,
    errors: &[f64; AXES],
) -> std::io::Result<()> {
    let axes = layout.axes();
    let trace_row = TraceRow {
        t_s: sp.seq as f64 * period_s,
        position: sp.pos,
        speed_mm_s: sp.vel[..axes].iter().map(|v| v * v).sum::<f64>().sqrt(),
        line: sp.line,
        following_error: *errors,
    };
    row.clear();
    trace_row
        .write(row, layout)
        .map_err(std::io::Error::other)?;
    w.write_all(row.as_bytes())
}

/// `contour axis-sim`: returns the exit code (0 ok, 1 a check failed, 2 usage/IPC error).
pub fn run(args: &AxisSimArgs) -> u8 {
    let m = match load_machine(args.machine.as_ref()) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("contour: {e}");
            return EXIT_USAGE;
        }
    };
    let config = sim_config(&m, args.late_after_us);
    let service = args.service_name.clone().unwrap_or_else(|| m.name.clone());
    let mut writer = match args.trace.as_ref().map(File::create).transpose() {
        Ok(w) => w.map(BufWriter::new),
        Err(e) => {
            let path = args.trace.as_ref().map(|p| p.display().to_string());
            eprintln!("contour: {}: {e}", path.unwrap_or_default());
            return EXIT_USAGE;
        }
    };
    let mut subscriber = match SetpointSubscriber::new(&service, &IpcConfig::default()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("contour: axis-sim: {e}");
            return EXIT_USAGE;
        }
    };
    let layout = TraceLayout::new(config.axes == 6, true);
    if let Some(w) = writer.as_mut()
        && let Err(e) = w.write_all(layout.header().as_bytes())
    {
        eprintln!("contour: trace: {e}");
        return EXIT_USAGE;
    }
    let mut row = String::new();
    let timeout = Duration::from_secs_f64(args.timeout_s.max(0.001));
    if !subscriber.wait_for_publisher(timeout) {
        eprintln!(
            "contour: axis-sim: no publisher on {} within {:.1} s",
            subscriber.service_names().setpoints().as_str(),
            timeout.as_secs_f64()
        );
        return EXIT_USAGE;
    }
    let mut sim = AxisSim::new(config);
    let mut io = IoLog::default();
    let start = Instant::now();
    let mut last_setpoint = Instant::now();
    let mut fault: Option<&str> = None;
    let (mut programs_left, mut all_ok) = (args.programs.max(1), true);
    'stream: loop {
        let wakeup = match subscriber.wait(Duration::from_millis(10)) {
            Ok(w) => w,
            Err(e) => {
                eprintln!("contour: axis-sim: {e}");
                return EXIT_USAGE;
            }
        };
        loop {
            let sp = match subscriber.try_receive() {
                Ok(Some(sp)) => sp,
                Ok(None) => break,
                Err(e) => {
                    eprintln!("contour: axis-sim: {e}");
                    return EXIT_USAGE;
                }
            };
            let arrival = u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX);
            last_setpoint = Instant::now();
            let errors = sim.receive(&sp, arrival);
            if let Some(w) = writer.as_mut()
                && let Err(e) = trace_row(w, &mut row, &sp, config.period_s, layout, &errors)
            {
                eprintln!("contour: trace: {e}");
                return EXIT_USAGE;
            }
            if sp.flags & FLAG_FAULT != 0 {
                fault = Some("the interpolator faulted");
                break 'stream;
            }
            if sp.flags & FLAG_END_OF_PROGRAM != 0 {
                // The program's events were published before its last setpoint.
                if let Err(e) = drain_io(&mut subscriber, &mut io) {
                    eprintln!("contour: axis-sim: {e}");
                    return EXIT_USAGE;
                }
                programs_left -= 1;
                if programs_left == 0 {
                    break 'stream;
                }
                let report = sim.report();
                all_ok &= print_summary(&report, &io, &config, &service, None, args.json);
                sim = AxisSim::new(config);
                io = IoLog::default();
            }
        }
        if let Err(e) = drain_io(&mut subscriber, &mut io) {
            eprintln!("contour: axis-sim: {e}");
            return EXIT_USAGE;
        }
        if wakeup.publisher_left
            || (wakeup.is_timeout() && subscriber.check_publisher() == PeerState::Lost)
        {
            // A departed publisher's last setpoints stay readable, and may have arrived
            // after the drain above (the publisher stalled past the wait, then sent its
            // last burst and left): take them through the loop above before giving up.
            match subscriber.has_pending() {
                Ok(true) => continue,
                Ok(false) => {}
                Err(e) => {
                    eprintln!("contour: axis-sim: {e}");
                    return EXIT_USAGE;
                }
            }
            fault = Some("the publisher left before the end of the program");
            break;
        }
        if last_setpoint.elapsed() > timeout {
            fault = Some("no setpoint within the timeout");
            break;
        }
    }
    if let Some(Err(e)) = writer.as_mut().map(Write::flush) {
        eprintln!("contour: trace: {e}");
        return EXIT_USAGE;
    }
    all_ok &= print_summary(&sim.report(), &io, &config, &service, fault, args.json);
    if all_ok { 0 } else { EXIT_FAILED }
}

/// Takes every I/O event waiting.
fn drain_io(subscriber: &mut SetpointSubscriber, io: &mut IoLog) -> Result<(), IpcError> {
    while let Some(e) = subscriber.try_receive_io()? {
        io.receive(e);
    }
    Ok(())
}

/// Prints the summary of one program (JSON or table); returns whether it is ok.
fn print_summary(
    report: &Report,
    io: &IoLog,
    config: &SimConfig,
    service: &str,
    fault: Option<&str>,
    json: bool,
) -> bool {
    let value = summary(report, io, config, service, fault);
    if json {
        println!("{value}");
    } else {
        print_table(report, io, &value);
    }
    value["ok"] == true
}

/// The human-readable summary.
fn print_table(report: &Report, io: &IoLog, value: &Value) {
    println!(
        "axis-sim {}: {} setpoints (seq {}..{}), {} gaps ({} missing), {} duplicates, {} late (max {:.0} us){}",
        value["service"].as_str().unwrap_or(""),
        report.received,
        report.first_seq.unwrap_or(0),
        report.last_seq.unwrap_or(0),
        report.gaps,
        report.missing,
        report.duplicates,
        report.late,
        report.max_late_ns as f64 * 1e-3,
        match value["fault"].as_str() {
            Some(f) => format!("; fault: {f}"),
            None => String::new(),
        }
    );
    println!("axis  fe_max_um  fe_rms_um  v_ratio  a_ratio");
    for (a, name) in report.axes.iter().zip(AXIS_NAMES) {
        println!(
            "{name:>4}  {:>9.3}  {:>9.3}  {:>7.4}  {:>7.4}",
            a.following_error_max_mm * 1e3,
            a.following_error_rms_mm * 1e3,
            a.velocity_ratio,
            a.acceleration_ratio
        );
    }
    if io.len() > 0 {
        println!(
            "{} I/O events; outputs at the end: {}",
            io.len(),
            value["outputs"]
        );
    }
    println!("{}", if value["ok"] == true { "ok" } else { "FAILED" });
}
