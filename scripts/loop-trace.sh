#!/usr/bin/env bash
# Runs `rgbt-rig run` under the kernel's scheduler trace and says where each late wake-up and each
# long cycle went: a timer interrupt that came late (the CPU itself was not running: a hypervisor,
# firmware), a thread that waited for its CPU (and behind whom), or the rig's own work.
# Usage: scripts/loop-trace.sh [--out DIR] [--late-ms MS] [--rig BINARY] -- RUN_ARGUMENTS...
#   e.g. sudo scripts/loop-trace.sh -- --cycles 10000 --rt-priority 80 --lock-memory
# Needs root (tracefs); exit 77: no tracefs here. DIR keeps trace.txt, the run's output and the
# report (default: a new folder under /tmp).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out= late_ms=1 rig=$here/../build/release/app/rgbt-rig
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --late-ms) late_ms=$2; shift 2 ;;
    --rig) rig=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "loop-trace: unknown argument $1 (run arguments go after --)" >&2; exit 2 ;;
  esac
done
[ -x "$rig" ] || { echo "loop-trace: $rig: no rgbt-rig binary (build it, or pass --rig)" >&2; exit 2; }
tracing=/sys/kernel/tracing
[ -d "$tracing/events" ] || mount -t tracefs nodev "$tracing" 2>/dev/null || true
[ -w "$tracing/trace" ] || { echo "SKIPPED: no writable tracefs at $tracing (root?)"; exit 77; }
out=${out:-$(mktemp -d /tmp/loop-trace.XXXXXX)}
mkdir -p "$out"

events=(sched/sched_switch sched/sched_waking sched/sched_wakeup timer/hrtimer_start
        timer/hrtimer_expire_entry irq_vectors/local_timer_entry irq/irq_handler_entry)
tracing_off() {
  echo 0 >"$tracing/tracing_on"
  for event in "${events[@]}"; do echo 0 >"$tracing/events/$event/enable"; done
}
trap tracing_off EXIT
echo 0 >"$tracing/tracing_on"
echo >"$tracing/trace"
echo mono >"$tracing/trace_clock"  # the rig's CLOCK_MONOTONIC, so timer deadlines compare
echo 131072 >"$tracing/buffer_size_kb"
for event in "${events[@]}"; do echo 1 >"$tracing/events/$event/enable"; done
echo 1 >"$tracing/tracing_on"
status=0
"$rig" run "$@" >"$out/run.txt" 2>"$out/status.txt" &
pid=$!
wait "$pid" || status=$?
tracing_off
cat "$tracing/trace" >"$out/trace.txt"
head -5 "$out/trace.txt" | grep -q "entries-in-buffer/entries-written: \([0-9]*\)/\1 " ||
  echo "loop-trace: the trace buffer overflowed; the report covers the end of the run only" >&2
echo >"$tracing/trace"
cat "$out/run.txt"
python3 "$here/loop_trace_report.py" "$out/trace.txt" "$pid" "$late_ms" | tee "$out/report.txt"
echo "trace, run output and report: $out"
exit "$status"
