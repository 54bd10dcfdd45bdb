#!/usr/bin/env bash
# `viscache view --script` in a real window on a virtual display (Xvfb, Mesa's llvmpipe):
# runs window_script.txt, then checks its screenshots (check_screenshots.py), the files it
# saved, and that `render --camera-path` takes the keyframe it appended.
# usage: view_window_test.sh VISCACHE_BINARY SOURCE_DIR OUT_DIR
set -euo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
cp "$src/tests/viewer/window_script.txt" "$out/script.txt"

# Sanitizer builds: what LeakSanitizer may report that is not ours (see the file).
filter=$src/tests/viewer/leak_filter.sh
# A leak report exits with 23 (an ASan error still stops at once, before any leak check).
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}exitcode=23"

# -a picks a free display number, so parallel test runs do not collide.
xvfb-run -a -s "-screen 0 1280x1024x24" bash -c 'source "$0"; expect_status 0 "$@"' "$filter" "$out/view.log" \
    "$bin" view --res 256x256 --records 300 --map-res 32 --script "$out/script.txt" \
    --log "$out/log.json"
grep -v '^    #\|leak of\|LeakSanitizer\|^$\|SUMMARY' "$out/view.log" || true
"$src/tests/viewer/check_screenshots.py" "$out"  # Debian's python3: numpy and PIL
test -s "$out/saved.exr" && test -s "$out/saved.png" && test -s "$out/saved.vcache"
"$bin" cache inspect "$out/saved.vcache" > /dev/null
"$bin" render --camera-path "$out/camera-path.txt" --spp 1 --res 32x32 --quiet --out "$out/from-keyframe.exr"
grep -q ' mirrored$' "$out/camera-path.txt"  # the Cornell box's camera transform mirrors

# Ctrl-C while rendering: the window closes and the render thread ends within seconds (exit
# status 130, as `render` gives), no hang. Signalled inside the virtual display's session, so
# that it reaches viscache and not xvfb-run.
printf 'screenshot started.png\nwait-passes 1000000\n' > "$out/endless.txt"
cat > "$out/interrupt.sh" <<INNER
source "$filter"
"$bin" view --res 128x128 --script "$out/endless.txt" 2> "$out/interrupted.log" &
pid=\$!
i=0; until test -s "$out/started.png" || test \$i -ge 600; do sleep 0.1; i=\$((i+1)); done
kill -INT \$pid
i=0; while kill -0 \$pid 2>/dev/null && test \$i -lt 100; do sleep 0.1; i=\$((i+1)); done
if kill -0 \$pid 2>/dev/null; then kill -KILL \$pid; echo "view did not end within 10 s of SIGINT"; exit 1; fi
status=0; wait \$pid || status=\$?
if [ \$status -eq 23 ] && leaks_only_from_unloaded_code "$out/interrupted.log"; then status=130; fi
[ \$status -eq 130 ] || { cat "$out/interrupted.log"; echo "status \$status after SIGINT, expected 130"; exit 1; }
INNER
xvfb-run -a -s "-screen 0 1280x1024x24" bash "$out/interrupt.sh"
echo "ok   Ctrl-C ends the viewer cleanly"
