#!/usr/bin/env python3
"""Summarises a scheduler trace of curbsided under load (bench/service-sched).

Input: `perf script -F comm,tid,cpu,time,event,trace` of sched:sched_switch and
sched:sched_wakeup events. Threads are grouped by the names curbsided gives them
(base/thread_name.hpp): the workers (curbside-w*), the receive thread (curbside-recv), the status
and metrics threads (curbside-status, curbside-metrics), Fast DDS's threads in the service (the
process's own name, curbsided*); the load generator (curbside-load, its Fast DDS threads
included), idle (swapper), everything else. Prints, for the whole trace and inside the windows
where a worker runs (worker runs less than 5 ms apart are one window: a burst's span; under a
spread load the whole trace is one window), each group's share of the CPUs; then how long woken
threads waited for a CPU; then which groups preempted which.
  python3 bench/sched_summary.py build/bench-results/sched/sched.txt
"""
import collections
import re
import sys

SWITCH = re.compile(r'\[(\d+)\]\s+([\d.]+): sched:sched_switch: prev_comm=(.*?) prev_pid=(\d+) .*?'
                    r'prev_state=(\S+) ==> next_comm=(.*?) next_pid=(\d+)')
WAKEUP = re.compile(r'\[(\d+)\]\s+([\d.]+): sched:sched_wakeup: comm=(.*?) pid=(\d+) ')
WINDOW_GAP_S = 0.005


def group(comm):
    if comm.startswith('curbside-w'):
        return 'workers'
    if comm == 'curbside-recv':
        return 'receive thread'
    if comm in ('curbside-status', 'curbside-metrics'):
        return 'service status'
    if comm.startswith('curbsided'):
        return 'Fast DDS (service)'
    if comm.startswith('curbside-load'):
        return 'load generator'
    if comm.startswith('swapper'):
        return 'idle'
    return 'other'


def shares(title, totals):
    whole = sum(totals.values())
    print(title)
    for name, t in totals.most_common():
        print(f'  {name:20s} {100 * t / whole:5.1f} %')


def main(path):
    runs = collections.defaultdict(list)  # cpu -> [(start, end, comm)]
    current = {}
    woken = {}
    waits = collections.defaultdict(list)
    preempted = collections.Counter()
    for line in open(path):
        m = SWITCH.search(line)
        if m:
            cpu, t = int(m.group(1)), float(m.group(2))
            prev, state, nxt, nxt_pid = m.group(3), m.group(5), m.group(6), m.group(7)
            if cpu in current:
                runs[cpu].append((current[cpu][0], t, current[cpu][1]))
            current[cpu] = (t, nxt)
            if state.startswith('R') and not prev.startswith('swapper'):
                preempted[(group(prev), group(nxt))] += 1
            if nxt_pid in woken:
                waits[group(nxt)].append((t - woken.pop(nxt_pid)) * 1e6)
            continue
        m = WAKEUP.search(line)
        if m:
            woken[m.group(4)] = float(m.group(2))
    if not runs:
        sys.exit(f'sched_summary: no sched_switch events in {path}')
    whole = collections.Counter()
    for cpu_runs in runs.values():
        for a, b, comm in cpu_runs:
            whole[group(comm)] += b - a
    shares(f'share of {len(runs)} CPUs over the trace:', whole)

    windows = []
    for a, b in sorted((a, b) for r in runs.values() for a, b, c in r if group(c) == 'workers'):
        if windows and a - windows[-1][1] < WINDOW_GAP_S:
            windows[-1][1] = max(windows[-1][1], b)
        else:
            windows.append([a, b])
    inside = collections.Counter()
    for a, b in windows:
        for cpu_runs in runs.values():
            for s, e, comm in cpu_runs:
                overlap = min(e, b) - max(s, a)
                if overlap > 0:
                    inside[group(comm)] += overlap
    spans = sorted((b - a) * 1e3 for a, b in windows)
    print(f'worker windows: {len(windows)}, span p50 {spans[len(spans) // 2]:.2f} ms, '
          f'max {spans[-1]:.2f} ms')
    shares('share of the CPUs inside the worker windows:', inside)

    print('woken -> running, us (p50 / p90 / p99 / max):')
    for name, w in sorted(waits.items(), key=lambda kv: -len(kv[1])):
        w.sort()
        n = len(w)
        print(f'  {name:20s} {n:6d} wake-ups  {w[n // 2]:6.0f} / {w[int(n * .9)]:6.0f} / '
              f'{w[int(n * .99)]:6.0f} / {w[-1]:6.0f}')
    print('preempted (still runnable) by:')
    for (victim, by), n in preempted.most_common(8):
        print(f'  {victim:20s} by {by:20s} {n:6d}')


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
