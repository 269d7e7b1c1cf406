#!/usr/bin/env bash
# Fails when an executable links a display toolkit — Qt Widgets, Qt Gui, Qt OpenGL, VTK or
# SDL — directly or through another library: the GUI-less build's `cairn` must run on a
# server without them. Debian's OpenCV core itself needs libX11 and libGLX (its OpenGL
# interop), so those plain X client libraries are named but not refused.
#   ./installer/check-no-display-libs.sh EXECUTABLE
set -euo pipefail
exe="$1"
libs="$(ldd "$exe")"
found="$(grep -Ei 'libQt6(Widgets|Gui|OpenGL)|libvtk|libSDL' <<<"$libs" || true)"
if [ -n "$found" ]; then
  echo "check-no-display-libs: $exe links display toolkits:" >&2
  echo "$found" >&2
  exit 1
fi
x11="$(grep -Eo 'lib(X11|GLX|GL)\.so[^ ]*' <<<"$libs" | sort -u | tr '\n' ' ' || true)"
echo "check-no-display-libs: $exe links no Qt Widgets, Gui or OpenGL, no VTK, no SDL ($(wc -l <<<"$libs") libraries${x11:+; through OpenCV: $x11})"
