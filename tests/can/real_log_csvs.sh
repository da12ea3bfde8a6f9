#!/bin/sh
# The real PX4 logs through tools/ulog-import (sensor CSV version 2), then the C++ reader's test of
# those CSVs (TheRealLogsImportedCsvsReadWithoutErrors) and heliest-run on each: exit status 0 and
# no malformed line. Exit 77 (a skip) when the logs or the importer's Python are absent.
# usage: real_log_csvs.sh SOURCE_DIR OUT_DIR TEST_BINARY HELIEST_RUN
set -eu
src=$1 out=$2 bin=$3 run=$4
logs=${HELIEST_REALDATA:-$src/../shared/realdata}
if [ ! -d "$logs" ] || ! ls "$logs"/*.ulg >/dev/null 2>&1; then
  echo "skip: no real logs in $logs (set HELIEST_REALDATA)"; exit 77
fi
if [ -z "${HELIEST_PYTHON:-}" ] || ! "$HELIEST_PYTHON" -c "import pyulog" 2>/dev/null; then
  echo "skip: no Python with pyulog (tools/setup test sets HELIEST_PYTHON)"; exit 77
fi
mkdir -p "$out"
for log in "$logs"/*.ulg; do
  stem=$(basename "$log" .ulg)
  "$src/tools/ulog-import" "$log" "$out/$stem" > "$out/$stem.import.log" 2>&1 || {
    echo "ulog-import failed on $log:"; cat "$out/$stem.import.log"; exit 1; }
done
HELIEST_REALDATA_CSV_DIR=$out "$bin" --gtest_filter='SensorCsvV2.TheRealLogsImportedCsvsReadWithoutErrors'
for log in "$logs"/*.ulg; do
  stem=$(basename "$log" .ulg)
  if ! "$run" --csv "$out/$stem.csv" --out "$out/$stem.estimate.csv" 2> "$out/$stem.run.log"; then
    echo "heliest-run failed on $stem.csv:"; cat "$out/$stem.run.log"; exit 1
  fi
  if ! grep -q "lines [0-9]*, malformed 0$" "$out/$stem.run.log"; then
    echo "heliest-run found malformed lines in $stem.csv:"; cat "$out/$stem.run.log"; exit 1
  fi
  echo "$stem: $(grep 'rows read' "$out/$stem.run.log")"
done
