#!/usr/bin/env bash
# `mpirun -np N viscache render` on one machine (docs/distributed.md):
#  1. path: the image of 2 and of 3 ranks is the image of one process, bit for bit (same seed
#     and spp; 7 spp does not divide among 2 or 3);
#  2. cache-path with 2 ranks (each refining its own copy of rank 0's cache) agrees with one
#     process as closely as two seeds of one process agree with each other;
#  3. a rank that fails (bad input on one rank only) or is killed ends the job within
#     seconds, with its error, and a non-zero status;
#  4. Ctrl-C (SIGINT to mpirun) still writes the image of every rank's passes so far;
#  5. --camera-path with --frames-out: the ranks share the frames, each the frame of one
#     process bit for bit.
# usage: mpi_render_test.sh VISCACHE_BINARY MPIRUN OUT_DIR
set -euo pipefail
bin=$1 mpirun=$2 out=$3
rm -rf "$out"; mkdir -p "$out"
run_mpi() { "$mpirun" --allow-run-as-root --oversubscribe "$@"; }
relmse() { "$bin" diff "$1" "$2" --json | sed -n 's/.*"relmse": *\([0-9.eE+-]*\).*/\1/p'; }

common=(render --spp 7 --res 40x32 --seed 5 --filter triangle --quiet)
"$bin" "${common[@]}" --out "$out/one.exr"
for np in 2 3; do
    run_mpi -np $np "$bin" "${common[@]}" --out "$out/ranks$np.exr"
    idiff -fail 0 -failpercent 0 -warn 0 "$out/one.exr" "$out/ranks$np.exr" > "$out/idiff$np.txt" ||
        { cat "$out/idiff$np.txt"; echo "FAIL $np ranks: not the image of one process"; exit 1; }
    oiiotool --info -v "$out/ranks$np.exr" | grep -q "viscache:ranks: \"$np\""
    oiiotool --info -v "$out/ranks$np.exr" | grep -q 'viscache:spp: "7"'
    echo "ok   path, $np ranks: bit for bit the image of one process"
done

printf '0 0.278 0.273 -0.8 0.278 0.273 0.2 0 1 0 39.3 mirrored\n2 0.2 0.3 -0.7 0.278 0.273 0.2 0 1 0 39.3 mirrored\n5 0.3 0.25 -0.9 0.25 0.3 0.2 0 1 0 35 mirrored\n' > "$out/path.txt"
frames=(render --camera-path "$out/path.txt" --spp 7 --res 40x32 --seed 2 --quiet)
"$bin" "${frames[@]}" --frames-out "$out/one-f%02d.exr"
run_mpi -np 2 "$bin" "${frames[@]}" --frames-out "$out/ranks-f%02d.exr"
for f in 00 01 02; do
    idiff -fail 0 -failpercent 0 -warn 0 "$out/one-f$f.exr" "$out/ranks-f$f.exr" > /dev/null ||
        { echo "FAIL frame $f of 2 ranks differs from one process's"; exit 1; }
done
oiiotool --info -v "$out/ranks-f02.exr" | grep -q 'viscache:spp: "2"'  # passes 5 and 6
echo "ok   --frames-out, 2 ranks: 3 frames, each bit for bit one process's"

cache=(render --integrator cache-path --spp 16 --res 40x32 --records 200 --map-res 32 --quiet)
"$bin" "${cache[@]}" --seed 1 --out "$out/cache-seed1.exr"
"$bin" "${cache[@]}" --seed 2 --out "$out/cache-seed2.exr"
run_mpi -np 2 "$bin" "${cache[@]}" --seed 1 --out "$out/cache-ranks2.exr"
seeds=$(relmse "$out/cache-seed1.exr" "$out/cache-seed2.exr")
ranks=$(relmse "$out/cache-ranks2.exr" "$out/cache-seed1.exr")
awk -v s="$seeds" -v r="$ranks" 'BEGIN {exit !(r < 2 * s)}' ||
    { echo "FAIL cache-path, 2 ranks: relMSE $ranks against one process, two seeds give $seeds"; exit 1; }
echo "ok   cache-path, 2 ranks: relMSE $ranks against one process (two seeds: $seeds)"

start=$(date +%s)
status=0
timeout 60 "$mpirun" --allow-run-as-root --oversubscribe \
    -np 1 "$bin" render --spp 100000 --res 64x64 --quiet --out "$out/never.exr" : \
    -np 1 "$bin" render "$out/absent.pbrt" --quiet --out "$out/never.exr" > "$out/failing.log" 2>&1 ||
    status=$?
took=$(( $(date +%s) - start ))
[ "$status" -ne 0 ] && [ "$status" -ne 124 ] || { cat "$out/failing.log"; echo "FAIL status $status"; exit 1; }
grep -q "error: rank 1 of 2: .*absent.pbrt" "$out/failing.log" || { cat "$out/failing.log"; exit 1; }
[ "$took" -le 20 ] || { echo "FAIL the failing job took $took s"; exit 1; }
echo "ok   a failing rank ends the job in $took s (status $status)"

# A rank killed in the middle of its passes (the shell is what mpirun started as rank 1).
start=$(date +%s)
status=0
timeout 60 "$mpirun" --allow-run-as-root --oversubscribe \
    -np 1 "$bin" render --spp 100000 --res 64x64 --quiet --out "$out/never.exr" : \
    -np 1 sh -c '"$0" render --spp 100000 --res 64x64 --quiet --out "$1" & sleep 2; kill -KILL $!; wait $!' \
    "$bin" "$out/never1.exr" > "$out/killed.log" 2>&1 || status=$?
took=$(( $(date +%s) - start ))
[ "$status" -ne 0 ] && [ "$status" -ne 124 ] && [ "$took" -le 20 ] ||
    { cat "$out/killed.log"; echo "FAIL status $status after $took s"; exit 1; }
echo "ok   a killed rank ends the job in $took s (status $status)"

# Ctrl-C: every rank finishes its pass, the films are summed, rank 0 writes the image. The
# signal waits for rank 0's first line: before its handler is installed a background job
# ignores SIGINT.
"$mpirun" --allow-run-as-root --oversubscribe -np 2 "$bin" render --spp 1000000 --res 64x64 \
    --out "$out/interrupted.exr" > "$out/interrupted.log" 2>&1 &
pid=$!
i=0; until grep -q ' triangles, ' "$out/interrupted.log" || test $i -ge 600; do sleep 0.1; i=$((i+1)); done
sleep 1
kill -INT $pid
wait $pid || true
test -s "$out/interrupted.exr" || { cat "$out/interrupted.log"; echo "FAIL no image after Ctrl-C"; exit 1; }
oiiotool --info -v "$out/interrupted.exr" | grep -q 'viscache:interrupted: "true"'
oiiotool --info -v "$out/interrupted.exr" | grep -q 'viscache:ranks: "2"'
echo "ok   Ctrl-C writes the image of both ranks' passes"
