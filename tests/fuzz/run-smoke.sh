#!/bin/sh
# Fuzz smoke: runs each reader's libFuzzer target for its share of about one
# minute (FUZZ_SECONDS, default 60, split evenly), starting from the committed
# seeds, and prints one summary line per target. Exit status 1 when a target
# found something (crash, sanitizer report, leak, timeout, out-of-memory);
# the reproducer is left in BUILD_DIR/fuzz-work/<target>/.
# Usage: tests/fuzz/run-smoke.sh BUILD_DIR
set -u
if [ $# -ne 1 ] || [ ! -d "$1" ]; then
  echo "usage: $0 BUILD_DIR (a build configured with -DTELENANO_FUZZ=ON and built with --target fuzz_all)" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
readers="gwy gsf text_matrix json png tiff tnrec"
total=${FUZZ_SECONDS:-60}
share=$((total / 7))
[ "$share" -ge 1 ] || share=1
status=0
for reader in $readers; do
  exe=$build/bin/fuzz_$reader
  if [ ! -x "$exe" ]; then
    echo "fuzz_$reader: not built ($exe missing)" >&2
    status=1
    continue
  fi
  work=$build/fuzz-work/fuzz_$reader
  mkdir -p "$work/corpus"
  dict=""
  [ -f "$here/$reader.dict" ] && dict="-dict=$here/$reader.dict"
  # The first folder collects new inputs; the seed folder is only read.
  "$exe" -max_total_time="$share" -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
    -artifact_prefix="$work/" $dict "$work/corpus" "$here/corpus/$reader" >"$work/log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/log" | tail -n 1)
  cov=$(grep -o 'cov: [0-9]*' "$work/log" | tail -n 1)
  if [ $rc -eq 0 ]; then
    echo "fuzz_$reader: ${execs:-?} execs (${rate:-?}/s) in ${share} s, ${cov:-cov: ?}, no findings"
  else
    echo "fuzz_$reader: FINDING (exit $rc) after ${execs:-?} execs; see $work/log and $work/crash-* etc."
    grep -E 'ERROR|SUMMARY|fuzz finding|==[0-9]+==' "$work/log" | head -n 5
    status=1
  fi
done
exit $status
