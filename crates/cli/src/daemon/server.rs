//! The daemon's Unix socket: where it lives, taking it over safely, accepting clients.

use super::protocol::{Refusal, err};
use super::session::{Context, serve};
use std::fs;
use std::os::unix::fs::{DirBuilderExt, FileTypeExt, MetadataExt, PermissionsExt};
use std::os::unix::net::{UnixListener, UnixStream};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Most connections served at once; more are refused with `ERR busy`.
const MAX_CONNECTIONS: usize = 64;

/// `$XDG_RUNTIME_DIR/contour.sock`, else `/tmp/contour-<uid>.sock`.
pub fn default_socket_path() -> PathBuf {
    match std::env::var_os("XDG_RUNTIME_DIR").filter(|d| !d.is_empty()) {
        Some(dir) => PathBuf::from(dir).join("contour.sock"),
        None => {
            let uid = fs::metadata("/proc/self").map_or(0, |m| m.uid());
            std::env::temp_dir().join(format!("contour-{uid}.sock"))
        }
    }
}

/// Binds the socket at `path` with mode 0600. Refuses when a daemon answers there or when
/// the path is something other than a socket; removes a stale socket (nobody listening).
///
/// The socket is bound inside a fresh directory of mode 0700 beside `path`, restricted to
/// 0600 and then renamed into place, so nobody else can connect in between.
pub fn bind(path: &Path) -> Result<UnixListener, String> {
    let shown = path.display();
    if let Ok(meta) = fs::symlink_metadata(path) {
        if !meta.file_type().is_socket() {
            return Err(format!("{shown} exists and is not a socket"));
        }
        if UnixStream::connect(path).is_ok() {
            return Err(format!("a daemon is already listening on {shown}"));
        }
        fs::remove_file(path).map_err(|e| format!("cannot remove the stale {shown}: {e}"))?;
        eprintln!("contour daemon: removed the stale socket {shown}");
    }
    let name = path
        .file_name()
        .ok_or_else(|| format!("{shown} is not a file path"))?;
    let private = path.with_file_name(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    fs::DirBuilder::new()
        .mode(0o700)
        .create(&private)
        .map_err(|e| format!("cannot create {}: {e}", private.display()))?;
    let inner = private.join("s");
    let bound = UnixListener::bind(&inner)
        .map_err(|e| format!("cannot listen on {shown}: {e}"))
        .and_then(|listener| {
            fs::set_permissions(&inner, fs::Permissions::from_mode(0o600))
                .and_then(|()| fs::rename(&inner, path))
                .map_err(|e| format!("cannot put the socket at {shown}: {e}"))?;
            Ok(listener)
        });
    let _ = fs::remove_file(&inner);
    let _ = fs::remove_dir(&private);
    bound
}

/// Accepts clients forever, one thread each.
pub fn accept(listener: UnixListener, ctx: Context) {
    let open = Arc::new(AtomicUsize::new(0));
    for stream in listener.incoming() {
        let Ok(mut stream) = stream else { continue };
        if open.load(Ordering::Relaxed) >= MAX_CONNECTIONS {
            let r = Refusal::new("busy", format!("{MAX_CONNECTIONS} clients are connected"));
            let _ = std::io::Write::write_all(&mut stream, err(&r).as_bytes());
            continue;
        }
        let Ok(out) = stream.try_clone() else {
            continue;
        };
        open.fetch_add(1, Ordering::Relaxed);
        let (ctx, count) = (ctx.clone(), open.clone());
        let spawned = std::thread::Builder::new()
            .name("contour-session".into())
            .spawn(move || {
                serve(stream, out, &ctx);
                count.fetch_sub(1, Ordering::Relaxed);
            });
        if spawned.is_err() {
            open.fetch_sub(1, Ordering::Relaxed);
            eprintln!("contour daemon: cannot start a session thread");
        }
    }
}
