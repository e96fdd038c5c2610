#!/usr/bin/env python3
"""scripts/loop_trace_report.py on a written trace whose every late wake-up and long cycle has a
known cause: one timer interrupt 5 ms late, one wake-up 3 ms behind another task, one cycle whose
CPU went 10 ms without an interrupt."""
import subprocess
import sys
import tempfile

LOOP, PERIOD_MS, TICK_MS = 4242, 33.333, 4.0


def line(comm, pid, cpu, t_ms, event, fields):
    return "%16s-%-7d [%03d] d..2. %.6f: %s: %s\n" % (comm, pid, cpu, t_ms / 1e3, event, fields)


def cycle(k, fired_late_ms=0.0, waited_ms=0.0, behind="swapper/1", silent_ms=0.0):
    deadline = 1000.0 + k * PERIOD_MS
    fired = deadline + 0.05 + fired_late_ms
    running = fired + 0.02 + waited_ms
    out = [line("<idle>", 0, 1, fired, "hrtimer_expire_entry",
                "hrtimer=%012x function=hrtimer_wakeup now=%d" % (k, round(fired * 1e6))),
           line("<idle>", 0, 1, running, "sched_switch",
                "prev_comm=%s prev_pid=7 prev_prio=120 prev_state=R ==> next_comm=rgbt-rig "
                "next_pid=%d next_prio=19" % (behind, LOOP))]
    compute = 6.0 + silent_ms
    t = running + 1.0
    while t < running + compute:
        if not (silent_ms and running + 2.0 < t < running + 2.0 + silent_ms):
            out.append(line("rgbt-rig", LOOP, 1, t, "hrtimer_expire_entry",
                            "hrtimer=ffff0001 function=tick_nohz_handler now=%d" % round(t * 1e6)))
        t += TICK_MS
    asleep = running + compute
    out.append(line("rgbt-rig", LOOP, 1, asleep, "hrtimer_start",
                    "hrtimer=%012x function=hrtimer_wakeup expires=%d softexpires=%d mode=ABS "
                    "was_armed=0" % (k + 1, round((deadline + PERIOD_MS) * 1e6),
                                     round((deadline + PERIOD_MS) * 1e6))))
    out.append(line("rgbt-rig", LOOP, 1, asleep + 0.01, "sched_switch",
                    "prev_comm=rgbt-rig prev_pid=%d prev_prio=19 prev_state=S ==> "
                    "next_comm=swapper/1 next_pid=0 next_prio=120" % LOOP))
    return out


def main():
    report, = sys.argv[1:]
    text = ["# tracer: nop\n",
            line("rgbt-rig", LOOP, 1, 1000.0 - 20.0, "hrtimer_start",
                 "hrtimer=%012x function=hrtimer_wakeup expires=%d softexpires=%d mode=ABS "
                 "was_armed=0" % (0, 1000 * 10**6, 1000 * 10**6))]
    for k in range(12):
        text += cycle(k, fired_late_ms=5.0 if k == 3 else 0.0, waited_ms=3.0 if k == 5 else 0.0,
                      behind="hog" if k == 5 else "swapper/1", silent_ms=10.0 if k == 8 else 0.0)
    with tempfile.NamedTemporaryFile("w", suffix=".txt") as trace:
        trace.writelines(text)
        trace.flush()
        out = subprocess.run([sys.executable, report, trace.name, str(LOOP), "1"], check=True,
                             capture_output=True, text=True).stdout
    expected = ["12 cycles traced; timer tick 4.0 ms",
                "late wake-ups (> 1 ms): 2",
                "the interrupt came late (the CPU was not running): 1",
                "woken on time, then waited for a busy CPU: 1 behind hog-7 ×1",
                "cycles with such a stretch: 1, longest 8.0 ms"]
    missing = [e for e in expected if e not in out]
    if missing:
        sys.exit("FAIL: %s not in the report:\n%s" % (missing, out))
    print(out, end="")


if __name__ == "__main__":
    main()
