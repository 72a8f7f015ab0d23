#!/usr/bin/env bash
# Regenerates the README pictures (docs/pictures/*.svg) from gcode-samples/ with
# `contour plot` on the built-in machine. Run from anywhere: scripts/pictures.sh
#
# CONTOUR=path/to/contour uses an existing binary instead of building one (dev profile).
# The pictures are plain SVG of about 100-150 kB each; commit them with the change that
# alters what they show.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ -z "${CONTOUR:-}" ]; then
  cargo build --quiet --bin contour
  CONTOUR="${CARGO_TARGET_DIR:-target}/debug/contour"
fi

out=docs/pictures
mkdir -p "$out"

# program: what it shows
#   pocket-arcs.ngc      arcs and blended line corners, exact stops, the closing rapid
#   linuxcnc-nurbs.ngc   G5.2 NURBS and G5/G5.1 splines at their feed
#   siemens-hsc.mpf      a Siemens high-speed finishing pass (G642 blending, BRISK)
for program in pocket-arcs.ngc linuxcnc-nurbs.ngc siemens-hsc.mpf; do
  picture="$out/${program%.*}.svg"
  "$CONTOUR" plot "gcode-samples/$program" -o "$picture" --width 1600 --height 1300
done
ls -l "$out"
