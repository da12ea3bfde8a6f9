#!/bin/sh
# The soak runs the deployed path: a short lossy soak writes its estimates (--csv) and the lines that
# crossed its bus (--capture); heliest-run on that capture, about the soak's origin, must write the
# same estimates byte for byte.
#   soak_matches_run.sh HELIEST_SOAK HELIEST_RUN WORKDIR
set -eu
soak=$1 run=$2 dir=$3
mkdir -p "$dir"
cd "$dir"
"$soak" --hours 0.2 --window 600 --seed 3 --drop-rate 0.001 --corrupt-rate 0.001 --csv soak.csv --capture soak.log \
  >soak.out 2>&1 || { cat soak.out; echo "FAIL: heliest-soak failed"; exit 1; }
# The soak's origin (tools/soak/main.cpp, kOriginDeg).
"$run" --log soak.log --origin 34.0205,-118.2856,60 --out run.csv 2>run.err || { cat run.err; echo "FAIL: heliest-run failed"; exit 1; }
cmp soak.csv run.csv || { echo "FAIL: heliest-run's estimate differs from the soak's on the soak's own bus"; exit 1; }
echo "PASS: $(($(wc -l <run.csv) - 1)) estimates identical; $(grep -c '' soak.log) lines on the bus"
