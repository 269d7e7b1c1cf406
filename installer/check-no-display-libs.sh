#!/usr/bin/env bash
# Fails when an executable links a display library (Qt Widgets, Qt Gui, Qt OpenGL, VTK,
# SDL, X11, GL): the GUI-less build's `cairn` must run on a server without them.
#   ./installer/check-no-display-libs.sh EXECUTABLE
set -euo pipefail
exe="$1"
found="$(ldd "$exe" | grep -Ei 'libQt6(Widgets|Gui|OpenGL)|libvtk|libSDL|libX11|libGL|libOpenGL' || true)"
if [ -n "$found" ]; then
  echo "check-no-display-libs: $exe links display libraries:" >&2
  echo "$found" >&2
  exit 1
fi
echo "check-no-display-libs: $exe links no display library ($(ldd "$exe" | wc -l) libraries)"
