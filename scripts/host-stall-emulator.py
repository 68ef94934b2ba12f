#!/usr/bin/env python3
"""Emulate a bad hypervisor hour for the realtime tests: a SCHED_FIFO 99 busy loop
takes a random CPU for 2-10 ms every 100-300 ms (what a shared VM's host did to this
machine's vCPUs in the CI run of 2026-12-17). Run it beside the bridge suite to see
which claims the suite judges and which it reports as not judged:
    chrt -f 99 scripts/host-stall-emulator.py SECONDS [SEED] &
Needs root (SCHED_FIFO). It only takes CPU time; it touches no other process."""
import os
import random
import sys
import time

random.seed(int(sys.argv[2]) if len(sys.argv) > 2 else 1)
end = time.monotonic() + float(sys.argv[1])
while time.monotonic() < end:
    time.sleep(random.uniform(0.1, 0.3))
    os.sched_setaffinity(0, {random.randrange(2)})
    t = time.monotonic() + random.uniform(0.002, 0.010)
    while time.monotonic() < t:
        pass
