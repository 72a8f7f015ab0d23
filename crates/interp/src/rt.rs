//! Real-time thread setup and the monotonic clock (Linux).
//!
//! [`setup_current_thread`] asks for what a hard-real-time loop wants, checking first whether
//! the process may have it, and prints a single warning naming everything that was not
//! granted; the loop then runs anyway (on a development machine or in CI, ordinary scheduling
//! is expected). Memory locking is process-wide and stays in force after the loop.

use std::string::String;
use std::vec::Vec;
use std::{eprintln, format, fs};

/// Linux capability bit of `CAP_IPC_LOCK`.
const CAP_IPC_LOCK: u32 = 14;
/// Linux capability bit of `CAP_SYS_NICE`.
const CAP_SYS_NICE: u32 = 23;
/// Stack the loop may touch, faulted in once memory is locked.
const STACK_PREFAULT_BYTES: usize = 64 * 1024;

/// What the real-time thread asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RtConfig {
    /// `SCHED_FIFO` priority (1..=99), or `None` to keep the normal scheduler.
    pub fifo_priority: Option<i32>,
    /// Lock all current and future memory (`mlockall(MCL_CURRENT | MCL_FUTURE)`, process-wide).
    pub lock_memory: bool,
    /// Pin the thread to this CPU.
    pub cpu: Option<usize>,
    /// Print the warning when something was not granted.
    pub warn: bool,
}

impl Default for RtConfig {
    /// `SCHED_FIFO` 80, memory locked, no pinning, warnings on.
    fn default() -> RtConfig {
        RtConfig {
            fifo_priority: Some(80),
            lock_memory: true,
            cpu: None,
            warn: true,
        }
    }
}

impl RtConfig {
    /// Asks for nothing: normal scheduling, no memory locking, no pinning (tests, offline use).
    pub fn unprivileged() -> RtConfig {
        RtConfig {
            fifo_priority: None,
            lock_memory: false,
            cpu: None,
            warn: false,
        }
    }
}

/// What the thread got.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RtStatus {
    /// The `SCHED_FIFO` priority in force, if any.
    pub fifo_priority: Option<i32>,
    /// Memory is locked (`mlockall` succeeded).
    pub memory_locked: bool,
    /// The CPU the thread is pinned to, if any.
    pub cpu: Option<usize>,
    /// Timer slack was set to 1 ns (matters under the normal scheduler, whose default slack of
    /// 50 µs delays every wake-up).
    pub timer_slack_1ns: bool,
    /// Something asked for was not granted (the warning says what).
    pub degraded: bool,
}

/// `CLOCK_MONOTONIC` now, ns.
#[inline]
pub fn monotonic_ns() -> u64 {
    clock_ns(libc::CLOCK_MONOTONIC)
}

/// CPU time the calling thread has used, ns (`CLOCK_THREAD_CPUTIME_ID`): it does not advance
/// while the thread is preempted or descheduled, nor (with paravirtual steal-time accounting,
/// as on KVM guests) while the hypervisor runs something else; interrupts handled while the
/// thread runs do count unless the kernel accounts IRQ time separately. Unlike
/// [`monotonic_ns`] it is a real system call (no vDSO), so the loop reads it only when asked
/// to ([`Runner::measure_cpu_time`](crate::Runner::measure_cpu_time)).
#[inline]
pub fn thread_cpu_ns() -> u64 {
    clock_ns(libc::CLOCK_THREAD_CPUTIME_ID)
}

/// The clock `id` now, ns.
#[inline]
fn clock_ns(id: libc::clockid_t) -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; both clocks used here exist on every Linux.
    unsafe { libc::clock_gettime(id, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Context switches of a thread, from `getrusage(RUSAGE_THREAD)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ContextSwitches {
    /// The thread gave up the CPU itself (sleeping, blocking).
    pub voluntary: u64,
    /// The scheduler took the CPU away (preemption by a higher-priority task, or the end of
    /// a time slice). Time taken by the hypervisor does not show here.
    pub involuntary: u64,
}

impl ContextSwitches {
    /// The calling thread's counts so far (zero if `getrusage` fails).
    pub fn current_thread() -> ContextSwitches {
        // SAFETY: rusage is plain data; zero is a valid value.
        let mut usage: libc::rusage = unsafe { core::mem::zeroed() };
        // SAFETY: `usage` is a valid, writable rusage; RUSAGE_THREAD is the calling thread.
        if unsafe { libc::getrusage(libc::RUSAGE_THREAD, &mut usage) } != 0 {
            return ContextSwitches::default();
        }
        ContextSwitches {
            voluntary: usage.ru_nvcsw as u64,
            involuntary: usage.ru_nivcsw as u64,
        }
    }

    /// The switches from `earlier` to `self` (two readings of the same thread).
    pub fn since(self, earlier: ContextSwitches) -> ContextSwitches {
        ContextSwitches {
            voluntary: self.voluntary.saturating_sub(earlier.voluntary),
            involuntary: self.involuntary.saturating_sub(earlier.involuntary),
        }
    }
}

/// Sleeps until `CLOCK_MONOTONIC` reaches `deadline_ns` (absolute, `TIMER_ABSTIME`), retrying
/// with the same deadline when a signal interrupts the sleep. Returns at once for a deadline
/// in the past.
#[inline]
pub fn sleep_until(deadline_ns: u64) {
    let ts = libc::timespec {
        tv_sec: (deadline_ns / 1_000_000_000) as libc::time_t,
        tv_nsec: (deadline_ns % 1_000_000_000) as libc::c_long,
    };
    loop {
        // SAFETY: `ts` is a valid timespec; the remainder pointer may be null with
        // TIMER_ABSTIME.
        let rc = unsafe {
            libc::clock_nanosleep(
                libc::CLOCK_MONOTONIC,
                libc::TIMER_ABSTIME,
                &ts,
                core::ptr::null_mut(),
            )
        };
        if rc != libc::EINTR {
            return;
        }
    }
}

/// Whether the calling thread has capability `bit` in its effective set.
fn has_capability(bit: u32) -> bool {
    let Ok(status) = fs::read_to_string("/proc/thread-self/status") else {
        return false;
    };
    status
        .lines()
        .find_map(|l| l.strip_prefix("CapEff:"))
        .and_then(|hex| u64::from_str_radix(hex.trim(), 16).ok())
        .is_some_and(|caps| caps & (1 << bit) != 0)
}

/// Soft limit of resource `resource`, `None` for unlimited.
fn soft_limit(resource: libc::__rlimit_resource_t) -> Option<u64> {
    let mut lim = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: `lim` is a valid, writable rlimit.
    let rc = unsafe { libc::getrlimit(resource, &mut lim) };
    if rc != 0 || lim.rlim_cur == libc::RLIM_INFINITY {
        None
    } else {
        Some(lim.rlim_cur)
    }
}

fn errno_text() -> String {
    format!("{}", std::io::Error::last_os_error())
}

fn os_error(code: i32) -> String {
    format!("{}", std::io::Error::from_raw_os_error(code))
}

/// Touches the next [`STACK_PREFAULT_BYTES`] of stack so the loop takes no page fault there.
#[inline(never)]
fn prefault_stack() {
    let mut buf = [0u8; STACK_PREFAULT_BYTES];
    for i in (0..buf.len()).step_by(4096) {
        buf[i] = 1;
    }
    core::hint::black_box(&mut buf);
}

fn set_timer_slack() -> bool {
    // SAFETY: PR_SET_TIMERSLACK takes one unsigned long and affects only this thread.
    unsafe { libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong) == 0 }
}

fn pin(cpu: usize) -> Result<(), String> {
    if cpu >= libc::CPU_SETSIZE as usize {
        return Err(format!("CPU {cpu} is beyond CPU_SETSIZE"));
    }
    // SAFETY: cpu_set_t is plain bits; zero is the empty set.
    let mut set: libc::cpu_set_t = unsafe { core::mem::zeroed() };
    // SAFETY: `cpu` < CPU_SETSIZE, checked above.
    unsafe { libc::CPU_SET(cpu, &mut set) };
    // SAFETY: `set` is a valid cpu_set_t of the size passed; pid 0 is the calling thread.
    let rc = unsafe { libc::sched_setaffinity(0, core::mem::size_of::<libc::cpu_set_t>(), &set) };
    if rc == 0 {
        Ok(())
    } else {
        Err(format!("pinning to CPU {cpu} failed: {}", errno_text()))
    }
}

fn lock_memory() -> Result<(), String> {
    let limit = soft_limit(libc::RLIMIT_MEMLOCK);
    if let Some(bytes) = limit
        && !has_capability(CAP_IPC_LOCK)
    {
        // Without CAP_IPC_LOCK, MCL_FUTURE succeeds and then makes every allocation past the
        // limit fail: refuse up front instead.
        return Err(format!(
            "mlockall not attempted: RLIMIT_MEMLOCK is {} KiB and the process lacks \
             CAP_IPC_LOCK (raise `ulimit -l` to unlimited or grant CAP_IPC_LOCK)",
            bytes / 1024
        ));
    }
    // SAFETY: mlockall takes flags only.
    let rc = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) };
    if rc == 0 {
        Ok(())
    } else {
        Err(format!("mlockall failed: {}", errno_text()))
    }
}

fn set_fifo(priority: i32) -> Result<(), String> {
    // SAFETY: plain queries of the priority range.
    let (lo, hi) = unsafe {
        (
            libc::sched_get_priority_min(libc::SCHED_FIFO),
            libc::sched_get_priority_max(libc::SCHED_FIFO),
        )
    };
    if priority < lo || priority > hi {
        return Err(format!(
            "SCHED_FIFO priority {priority} is outside {lo}..={hi}"
        ));
    }
    let rtprio = soft_limit(libc::RLIMIT_RTPRIO);
    if let Some(max) = rtprio
        && (priority as u64) > max
        && !has_capability(CAP_SYS_NICE)
    {
        return Err(format!(
            "SCHED_FIFO {priority} not attempted: RLIMIT_RTPRIO is {max} and the process \
             lacks CAP_SYS_NICE (raise `ulimit -r` or grant CAP_SYS_NICE)"
        ));
    }
    // SAFETY: sched_param is plain data; only sched_priority is meaningful for SCHED_FIFO.
    let mut param: libc::sched_param = unsafe { core::mem::zeroed() };
    param.sched_priority = priority;
    // SAFETY: valid thread handle (ourselves) and parameter block.
    let rc = unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
    if rc == 0 {
        Ok(())
    } else {
        Err(format!(
            "SCHED_FIFO {priority} refused: {} (in a container the cgroup may have no \
             real-time budget)",
            os_error(rc)
        ))
    }
}

/// Applies `config` to the calling thread: CPU pinning, memory locking (then faulting in the
/// stack the loop uses), `SCHED_FIFO`, and 1 ns timer slack. Whatever is not granted is
/// skipped; with `config.warn`, one warning on stderr lists it all.
pub fn setup_current_thread(config: &RtConfig) -> RtStatus {
    let mut problems: Vec<String> = Vec::new();
    let mut status = RtStatus {
        timer_slack_1ns: set_timer_slack(),
        ..RtStatus::default()
    };
    if let Some(cpu) = config.cpu {
        match pin(cpu) {
            Ok(()) => status.cpu = Some(cpu),
            Err(e) => problems.push(e),
        }
    }
    if config.lock_memory {
        match lock_memory() {
            Ok(()) => {
                status.memory_locked = true;
                prefault_stack();
            }
            Err(e) => problems.push(e),
        }
    }
    if let Some(priority) = config.fifo_priority {
        match set_fifo(priority) {
            Ok(()) => status.fifo_priority = Some(priority),
            Err(e) => problems.push(e),
        }
    }
    status.degraded = !problems.is_empty();
    if config.warn && status.degraded {
        eprintln!(
            "contour-interp: warning: real-time setup incomplete: {}; the interpolator runs \
             anyway and may miss deadlines",
            problems.join("; ")
        );
    }
    status
}
