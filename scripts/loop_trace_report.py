#!/usr/bin/env python3
"""Splits the rig loop's lateness and compute time, read from a scheduler trace, into the parts
that were the CPU's (a timer interrupt that came late, stretches with no interrupt at all: the CPU
was not running) and the parts that were the scheduler's or the rig's own.

Usage: loop_trace_report.py TRACE LOOP_TID [LATE_MS]   (TRACE: tracefs text, trace_clock mono)
"""
import collections
import re
import sys

LINE = re.compile(r"^\s*(.+?)-(\d+)\s+\[(\d+)\]\s+\S+\s+([\d.]+): (\w+): (.*)$")
FIELD = re.compile(r"(\w+)=(\S+)")


def percentile(values, p):
    ordered = sorted(values)
    if not ordered:
        return 0.0
    return ordered[min(len(ordered) - 1, int(p / 100.0 * len(ordered)))]


def spread(values):
    return "p50 %.3f  p99 %.3f  max %.3f ms" % (
        percentile(values, 50), percentile(values, 99), max(values, default=0.0))


class Cycle:
    def __init__(self, deadline_s):
        self.deadline_s = deadline_s
        self.fired_s = None  # the timer interrupt that woke the loop
        self.running_s = None  # the loop on a CPU again
        self.behind = None  # who ran on that CPU just before it
        self.sleeping_s = None  # the loop asleep on its next deadline
        self.gaps_s = []  # the compute's longer gaps between events on the loop's CPU
        self.silent_s = 0.0  # of them, the stretches with no interrupt: over two ticks
        self.preempted_s = 0.0


# No tick is shorter than 1 ms (HZ ≤ 1000), so shorter gaps can never be a silent stretch.
SHORTEST_SILENCE_S = 2e-3


def read_cycles(path, loop):
    """The loop's cycles and the scheduler tick's period, in one pass over the trace."""
    cycles = []
    tick_gaps = collections.Counter()  # between the tick handler's runs, in 0.1 ms bins
    last_tick_s = {}  # per CPU
    timers = {}  # hrtimer pointer -> its cycle, for the loop's own sleeps
    current = None  # the cycle whose compute is running
    last_event_s = {}  # per CPU
    loop_cpu = None
    preempted_at = None
    for line in open(path, errors="replace"):
        match = LINE.match(line)
        if not match:
            continue
        _, pid, cpu, stamp, event, rest = match.groups()
        pid, cpu, now = int(pid), int(cpu), float(stamp)
        if current is not None and cpu == loop_cpu and preempted_at is None:
            gap = now - last_event_s.get(cpu, now)
            if gap >= SHORTEST_SILENCE_S:
                current.gaps_s.append(gap)
        last_event_s[cpu] = now
        if event not in ("hrtimer_start", "hrtimer_expire_entry", "sched_switch"):
            continue
        if event == "hrtimer_expire_entry" and "function=tick_" in rest:  # tick_nohz_handler, …
            if cpu in last_tick_s:
                tick_gaps[round((now - last_tick_s[cpu]) * 1e4)] += 1
            last_tick_s[cpu] = now
            continue
        fields = dict(FIELD.findall(rest))
        if event == "hrtimer_start" and pid == loop and fields.get("function") == "hrtimer_wakeup":
            if current is not None:
                current.sleeping_s = now
            cycle = Cycle(int(fields["softexpires"]) / 1e9)
            timers[fields["hrtimer"]] = cycle
            cycles.append(cycle)
            current, loop_cpu = None, None
        elif event == "hrtimer_expire_entry" and fields["hrtimer"] in timers:
            timers.pop(fields["hrtimer"]).fired_s = int(fields["now"]) / 1e9
        elif event == "sched_switch":
            if int(fields["prev_pid"]) == loop and fields["prev_state"].startswith("R"):
                preempted_at = now
            if int(fields["next_pid"]) == loop:
                loop_cpu = cpu
                if preempted_at is not None and current is not None:
                    current.preempted_s += now - preempted_at
                preempted_at = None
                if cycles and cycles[-1].running_s is None and cycles[-1].fired_s is not None:
                    current = cycles[-1]
                    current.running_s = now
                    current.behind = "%s-%s" % (fields["prev_comm"], fields["prev_pid"])
    common = [g for g, _ in tick_gaps.most_common() if g > 0]
    tick_s = (common[0] if common else 40) / 1e4
    for cycle in cycles:
        cycle.silent_s = sum(g - tick_s for g in cycle.gaps_s if g > 2 * tick_s)
    complete = [c for c in cycles if c.running_s is not None and c.sleeping_s is not None]
    return on_the_period(complete), tick_s


def on_the_period(cycles):
    """The loop's own cycles: the longest run of sleeps whose deadlines keep to one period (the
    thread's other sleeps, before and after the loop, do not)."""
    steps = collections.Counter(
        round((b.deadline_s - a.deadline_s) * 1e4) for a, b in zip(cycles, cycles[1:]))
    if not steps:
        return cycles
    period_s = steps.most_common(1)[0][0] / 1e4
    best, run = [], []
    for cycle in cycles:
        if run:
            periods = (cycle.deadline_s - run[-1].deadline_s) / period_s
            if periods < 0.5 or abs(periods - round(periods)) > 0.01:
                run = []
        run.append(cycle)
        if len(run) > len(best):
            best = run
    return best


def report(cycles, late_ms, tick_s):
    if not cycles:
        sys.exit("loop_trace_report: no cycles of that thread in the trace (the loop's TID?)")
    ms = 1e3
    wake = [(c.running_s - c.deadline_s) * ms for c in cycles]
    interrupt = [(c.fired_s - c.deadline_s) * ms for c in cycles]
    waited = [(c.running_s - c.fired_s) * ms for c in cycles]
    compute = [(c.sleeping_s - c.running_s) * ms for c in cycles]
    running = [(c.sleeping_s - c.running_s - c.silent_s - c.preempted_s) * ms for c in cycles]
    print("%d cycles traced; timer tick %.1f ms" % (len(cycles), tick_s * ms))
    print("wake-up lateness (deadline to running)   " + spread(wake))
    print("  the timer interrupt's delay            " + spread(interrupt))
    print("  then the wait for a CPU                " + spread(waited))
    late = [c for c, w in zip(cycles, wake) if w > late_ms]
    cpu_late = [c for c in late if (c.fired_s - c.deadline_s) * ms > late_ms / 2]
    print("late wake-ups (> %g ms): %d" % (late_ms, len(late)))
    print("  the interrupt came late (the CPU was not running): %d" % len(cpu_late))
    held = [c for c in late if c not in cpu_late]
    idle = [c for c in held if c.behind.startswith("swapper/")]
    print("  woken on time, then an idle CPU slow to start (its wake-up interrupt late): %d"
          % len(idle))
    behind = collections.Counter(c.behind for c in held if c not in idle)
    print("  woken on time, then waited for a busy CPU: %d %s" % (
        sum(behind.values()), ", ".join("behind %s ×%d" % kv for kv in behind.most_common())))
    for c in sorted(held, key=lambda c: c.deadline_s - c.running_s)[:5]:
        print("    %.1f ms at %.3f s, behind %s" % (
            (c.running_s - c.deadline_s) * ms, c.deadline_s, c.behind))
    print("compute (woken to asleep again)          " + spread(compute))
    print("  less stretches with no interrupt on its CPU (over 2 ticks) and preemption")
    print("                                         " + spread(running))
    silent = [c for c in cycles if c.silent_s > 0]
    print("cycles with such a stretch: %d, longest %.1f ms" % (
        len(silent), max((c.silent_s for c in silent), default=0.0) * ms))


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    path, loop = sys.argv[1], int(sys.argv[2])
    late_ms = float(sys.argv[3]) if len(sys.argv) == 4 else 1.0
    cycles, tick_s = read_cycles(path, loop)
    report(cycles, late_ms, tick_s)


if __name__ == "__main__":
    main()
