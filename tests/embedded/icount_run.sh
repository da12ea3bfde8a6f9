#!/usr/bin/env bash
# Instructions per step of the firmware under emulation (issue 15 part 3). Builds the emulator image
# (firmware.cpp, startup.cpp and trig.cpp as in the size image, same flags; icount_main.cpp, newlib
# with semihosting; mps2_an386.ld), runs it under qemu-system-arm -M mps2-an386 -icount shift=7 and
# checks what it prints: the calibration (loops of known length must count exactly, the test's
# oracle), that two runs print the same, that no step outran SysTick's 24 bits (the dual timer
# agrees), the estimates against the recorded hover's truth, and the budgets below. Prints the table.
#   icount_run.sh SOURCE_DIR HELIEST_INCLUDE EIGEN_INCLUDE OUT_DIR
# Exit 77 (ctest skip) when the ARM toolchain or qemu-system-arm is missing and CI is not set.
set -euo pipefail
src=$1 inc=$2 eigen=$3 out=$4
source "$src/toolchain.sh"
command -v qemu-system-arm >/dev/null || skip_or_fail "qemu-system-arm"

mkdir -p "$out"
compile "$out" firmware startup trig icount_main
"$cxx" "${ldflags[@]}" --specs=rdimon.specs -Wl,-T,"$src/mps2_an386.ld" -Wl,-Map,"$out/icount.map" \
  "$out"/{firmware,startup,trig,icount_main}.o -lm -o "$out/icount.elf"

# Regression guards, not the goals (under 5 000 instructions per IMU step on average, under
# 20 000 for the worst step): the figures measured on 2026-12-22 after issue 15's structured
# arithmetic (docs/performance.md: 7 285, 16 212 and 48 231 mean; 14 921, 57 775 and 308 507 worst;
# the coupled row 44 444 and 294 325 after its Joseph form by rank-M factors and the shared repair)
# plus about 20 %, mean and worst step per run. The count is deterministic, so a step above them is a
# change in the code, never noise. Raise them with a reason, lower them when a speed-up lands.
declare -A budget_mean=([attitude]=8800 [decoupled]=19500 [coupled]=53300)
declare -A budget_worst=([attitude]=18300 [decoupled]=69500 [coupled]=352900)
# The estimate against the hover's truth after its first 5 s (milli-degrees, millimetres; measured
# 77, 77 and 608 mdeg, -, 169 and 259 mm): the figures count an estimator that works.
declare -A bound_attitude=([attitude]=300 [decoupled]=300 [coupled]=1500)
declare -A bound_position=([attitude]=0 [decoupled]=500 [coupled]=1000)

# -icount shift=7: one instruction is 128 ns of virtual time, whatever the host does (sleep=off:
# virtual time never waits for the host's). Semihosting prints to stdout. Run twice: the two
# outputs must be identical (the count is deterministic).
emulate() {
  local rc=0
  timeout 120 qemu-system-arm -M mps2-an386 -display none -serial none -monitor none \
    -icount shift=7,align=off,sleep=off -semihosting-config enable=on,target=native \
    -kernel "$out/icount.elf" > "$1" || rc=$?
  if ((rc != 0)); then
    cat "$1"
    echo "embedded: FAIL: qemu-system-arm exited with $rc (124: timed out)" >&2
    exit 1
  fi
}
emulate "$out/icount.txt"
emulate "$out/icount.again.txt"
cat "$out/icount.txt"
fail=0
cmp -s "$out/icount.txt" "$out/icount.again.txt" ||
  { echo "embedded: FAIL: two runs printed different figures: not deterministic" >&2; fail=1; }

# The checks and the table, from the figures printed.
for f in attitude decoupled coupled; do
  echo "$f ${budget_mean[$f]} ${budget_worst[$f]} ${bound_attitude[$f]} ${bound_position[$f]}"
done > "$out/limits.txt"
awk -v limits="$out/limits.txt" '
  function value(key,   i, kv) {  # the value of key=value on this line
    for (i = 2; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == key) return kv[2] }
    return ""
  }
  function problem(what) { print "embedded: FAIL: " what > "/dev/stderr"; ++failures }
  BEGIN { while ((getline line < limits) > 0) { split(line, l, " "); mean_max[l[1]] = l[2]; worst_max[l[1]] = l[3];
                                                att_max[l[1]] = l[4]; pos_max[l[1]] = l[5]; order[++filters] = l[1] } }
  $1 != "icount" { next }
  $2 ~ /^calibration/ {
    ++loops
    if (value("systick") + 0 != value("expected") + 0 || value("dual") + 0 != value("dual_expected") + 0)
      problem("calibration: a loop of " value("expected") " instructions counted " value("systick") \
              " (SysTick), " value("dual") " of " value("dual_expected") " (dual timer): not qemu -icount shift=7, " \
              "or the loop changed")
  }
  $2 ~ /^filter=/ {
    f = value("filter"); seen[f] = 1; mean[f] = value("mean"); worst[f] = value("worst"); wkind[f] = value("worst_kind")
    for (k = 0; k < 4; ++k) { split(value(kind[k]), c, "/"); cell[f, k] = c[1] == 0 ? "-" : c[2] " (" c[3] ")" }
    if (value("steps") + 0 != 3000) problem(f ": " value("steps") " steps counted, not 3000")
    if (mean[f] + 0 > mean_max[f] + 0) problem(f ": mean " mean[f] " instructions per step, budget " mean_max[f])
    if (worst[f] + 0 > worst_max[f] + 0) problem(f ": worst step " worst[f] " instructions, budget " worst_max[f])
  }
  $2 == "check" {
    f = value("filter"); checked[f] = 1
    if (value("finite") != 1 || value("not_ok") != 0) problem(f ": estimate not finite or a step not ok: " $0)
    if (value("aliased") != 0) problem(f ": " value("aliased") " steps over SysTick'"'"'s range (the dual timer disagrees)")
    if (value("flags") != 0) problem(f ": the estimator raised flags " value("flags") " after the start")
    if (f != "attitude" && value("mode") != 2) problem(f ": not navigating at the end (mode " value("mode") ")")
    if (value("attitude_error_mdeg") + 0 > att_max[f] + 0)
      problem(f ": attitude error " value("attitude_error_mdeg") " mdeg > " att_max[f])
    if (value("position_error_mm") + 0 > pos_max[f] + 0)
      problem(f ": position error " value("position_error_mm") " mm > " pos_max[f])
  }
  $2 == "end" { ended = 1 }
  BEGIN { kind[0] = "imu"; kind[1] = "attitude"; kind[2] = "gps"; kind[3] = "late" }
  END {
    if (loops != 5) problem("calibration: " loops + 0 " loops printed, not 5")
    if (!ended) problem("the program did not finish (no \"icount end\")")
    printf "embedded: instructions per step under qemu-system-arm -M mps2-an386 -icount shift=7 (-Os), mean (worst):\n"
    printf "  %-10s %8s %8s %-10s %-16s %-16s %-16s %-16s\n", "filter", "mean", "worst", "worst kind", "IMU only",
           "attitude sensor", "GPS fix", "late GPS fix"
    for (i = 1; i <= filters; ++i) {
      f = order[i]
      if (!seen[f] || !checked[f]) { problem(f ": no figures printed"); continue }
      printf "  %-10s %8s %8s %-10s %-16s %-16s %-16s %-16s\n", f, mean[f], worst[f], wkind[f], cell[f, 0], cell[f, 1],
             cell[f, 2], cell[f, 3]
    }
    exit failures > 0
  }' "$out/icount.txt" || fail=1
exit $fail
