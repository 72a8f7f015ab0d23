#!/bin/sh
# Builds contour's C library (cargo, release) and the C example (the system C compiler) when
# they are out of date, then runs the example:
#
#   examples/c/run.sh FILE OUT.csv [--machine M.toml] [--realtime]
#
# The trace OUT.csv is byte for byte what `contour simulate --trace OUT.csv FILE` writes.
# CARGO_TARGET_DIR and CC are honoured.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
lib=$target/release/libcontour.a
exe=$target/c-example/contour-c-example

cargo build --quiet --release -p contour-capi --manifest-path "$root/Cargo.toml"
if [ ! -x "$exe" ] || [ "$here/main.c" -nt "$exe" ] || [ "$lib" -nt "$exe" ] \
    || [ "$root/crates/capi/include/contour.h" -nt "$exe" ]; then
    mkdir -p "$(dirname "$exe")"
    # The static library needs what Rust's standard library links on Linux. Built beside
    # and renamed into place, so that a run of the previous build is never disturbed.
    "${CC:-cc}" -std=c11 -O2 -Wall -Wextra -Werror -I "$root/crates/capi/include" \
        "$here/main.c" "$lib" -lpthread -ldl -lm -lrt -lgcc_s -lc -o "$exe.$$"
    mv -f "$exe.$$" "$exe"
fi
exec "$exe" "$@"
