#!/bin/sh
# Runs a command under its own virtual X server, for the viewer tests (CTest uses this as the
# tests' launcher). Xvfb chooses a free display itself (-displayfd) and reports it, so tests run
# in parallel never race for one: `xvfb-run -a` probes for a free number and two runs starting at
# once can pick the same. Exits with the command's status; the server is stopped afterwards.
set -eu
dir=$(mktemp -d)
xvfb=""
cleanup() {
    [ -n "$xvfb" ] && kill "$xvfb" 2>/dev/null || true
    rm -rf "$dir"
}
trap cleanup EXIT INT TERM
mkfifo "$dir/display"
Xvfb -displayfd 3 -screen 0 1600x1200x24 -nolisten tcp -noreset 3>"$dir/display" 2>"$dir/log" &
xvfb=$!
display=""
read -r display < "$dir/display" || true
if [ -z "$display" ]; then
    echo "run-with-xvfb: Xvfb did not start:" >&2
    cat "$dir/log" >&2
    exit 1
fi
status=0
DISPLAY=":$display" XDG_RUNTIME_DIR="$dir" "$@" || status=$?
exit "$status"
