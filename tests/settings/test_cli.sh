#!/bin/sh
# heliest-run and heliest-sim --config / --print-config end to end: the printed settings read back
# to the same print; a preset's value reaches the print; a bad file stops the program with status
# 2 and an error naming file, line and key, before any output is written.
#   test_cli.sh HELIEST_RUN HELIEST_SIM SOURCE_DIR
set -u
run=$1 sim=$2 src=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$run" --print-config > "$tmp/p1.toml" || fail "heliest-run --print-config"
"$run" --config "$tmp/p1.toml" --print-config > "$tmp/p2.toml" || fail "heliest-run reading its own print"
tail -n +2 "$tmp/p1.toml" > "$tmp/a"; tail -n +2 "$tmp/p2.toml" > "$tmp/b"
cmp -s "$tmp/a" "$tmp/b" || fail "print -> read -> print differs"

"$run" --config "$src/configs/mems.toml" --print-config > "$tmp/m.toml" || fail "mems preset"
grep -qx 'gyro_range_per_axis = 34.90658503988659' "$tmp/m.toml" || fail "mems gyro range not in the print"

printf '[attitude]\nsigma_r = 1.0e-4\nsigm_w = 1.0\n' > "$tmp/bad.toml"
"$run" --config "$tmp/bad.toml" --csv "$tmp/none.csv" --out "$tmp/out.csv" 2> "$tmp/err"
rc=$?
[ "$rc" -eq 2 ] || fail "heliest-run with a bad file: status $rc, not 2"
grep -q "bad.toml:3:1: \[attitude\] sigm_w: unknown key (did you mean 'sigma_w'?)" "$tmp/err" || fail "heliest-run error text: $(cat "$tmp/err")"
grep -q "nothing run" "$tmp/err" || fail "no 'nothing run'"
[ ! -e "$tmp/out.csv" ] || fail "heliest-run wrote output despite the bad settings"

"$sim" --config "$tmp/bad.toml" --out "$tmp/sim.csv" 2> "$tmp/err"
rc=$?
[ "$rc" -eq 2 ] || fail "heliest-sim with a bad file: status $rc, not 2"
grep -q "bad.toml:3:1: \[attitude\] sigm_w" "$tmp/err" || fail "heliest-sim error text: $(cat "$tmp/err")"
[ ! -e "$tmp/sim.csv" ] || fail "heliest-sim wrote output despite the bad settings"

# heliest-sim prints what its estimator runs with; heliest-run reads it; a file's value shows.
"$sim" --print-config > "$tmp/s.toml" || fail "heliest-sim --print-config"
"$run" --config "$tmp/s.toml" --print-config > /dev/null || fail "heliest-run cannot read heliest-sim's print"
"$sim" --config "$src/configs/mems.toml" --print-config > "$tmp/sm.toml" || fail "heliest-sim --config mems"
tail -n +2 "$tmp/sm.toml" > "$tmp/c"; tail -n +2 "$tmp/m.toml" > "$tmp/d"
cmp -s "$tmp/c" "$tmp/d" || fail "heliest-sim and heliest-run print different settings for one file"
echo "ok"
