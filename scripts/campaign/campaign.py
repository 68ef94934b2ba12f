#!/usr/bin/env python3
"""Driver of `ehctl campaign SPEC.yaml` (the C++ command checks its command line and
execs this with --ehctl set to its own binary).

Runs every row of the campaign as an `ehctl sim` process, on a local pool of threads
(each waits on its child processes) or on a Dask distributed cluster, journals each
finished row in OUT/journal.jsonl, and when every row is there writes OUT/runs.parquet,
OUT/runs.csv, OUT/summary.{json,md} and OUT/plots/. A restart with the same spec runs
only the rows missing from the journal. Exit 0 done, 2 bad spec or usage, 1 failure.
"""
import argparse
import concurrent.futures
import json
import os
import pathlib
import signal
import sys
import threading
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import campaign_runs  # noqa: E402
import campaign_spec  # noqa: E402

JOURNAL_VERSION = 1


class UsageError(Exception):
    pass


# ---- journal ----------------------------------------------------------------------

class Journal:
    """OUT/journal.jsonl: a header line (spec fingerprint, run count), then one JSON row
    per finished run, appended and flushed as rows arrive. A line cut by a kill is
    dropped when the journal is opened again."""

    def __init__(self, path, campaign, fresh):
        self.path = path
        self.rows = {}
        header = {"journal": JOURNAL_VERSION, "spec": campaign.fingerprint(),
                  "runs": campaign.n_runs}
        if fresh and path.exists():
            path.unlink()
        if path.exists():
            good = 0
            with open(path, "rb") as f:
                data = f.read()
            lines = data.split(b"\n")
            for n, line in enumerate(lines[:-1]):  # the last piece has no newline
                try:
                    entry = json.loads(line)
                except ValueError:
                    break
                if n == 0:
                    if entry != header:
                        raise UsageError(
                            f"{path} is the journal of another campaign (spec fingerprint "
                            f"{entry.get('spec')}, {entry.get('runs')} runs; this spec: "
                            f"{header['spec']}, {header['runs']} runs): use another --out, or "
                            f"--fresh to discard it")
                else:
                    self.rows[entry["run"]] = entry
                good += len(line) + 1
            if good < len(data):
                with open(path, "r+b") as f:
                    f.truncate(good)
            if good == 0:
                path.unlink()
        if not path.exists():
            with open(path, "w", encoding="utf-8") as f:
                f.write(json.dumps(header) + "\n")
        self.file = open(path, "a", encoding="utf-8")

    def append(self, rows):
        for row in rows:
            self.rows[row["run"]] = row
            self.file.write(json.dumps(row) + "\n")
        self.file.flush()

    def close(self):
        self.file.close()


def journal_row(result):
    """What the journal keeps of a run result (the table is built from these)."""
    return {k: result[k] for k in ("run", "sample", "scenario", "controller", "friction_comp",
                                   "seed", "status", "exit_code", "message", "metrics")} | \
        {"values": result["values"]}


# ---- progress ---------------------------------------------------------------------

class Progress:
    """One stderr line: done/total, runs/s over this session, ETA, rows not ok."""

    def __init__(self, total, already):
        self.total, self.done, self.start_done = total, already, already
        self.bad = 0
        self.t0 = time.monotonic()
        self.last = 0.0
        self.tty = sys.stderr.isatty()

    def update(self, rows, force=False):
        self.done += len(rows)
        self.bad += sum(r["status"] != campaign_runs.OK for r in rows)
        now = time.monotonic()
        if not force and now - self.last < (0.5 if self.tty else 10.0):
            return
        self.last = now
        ran = self.done - self.start_done
        rate = ran / max(now - self.t0, 1e-9)
        left = self.total - self.done
        eta = "-:--:--"
        if rate > 0:
            secs = int(left / rate)
            eta = f"{secs // 3600}:{secs // 60 % 60:02d}:{secs % 60:02d}"
        line = (f"campaign: {self.done}/{self.total} runs ({100.0 * self.done / self.total:.0f} %), "
                f"{rate:.1f} runs/s, ETA {eta}, {self.bad} not ok")
        sys.stderr.write(("\r" + line + "\033[K") if self.tty else line + "\n")
        sys.stderr.flush()

    def finish(self):
        self.update([], force=True)
        if self.tty:
            sys.stderr.write("\n")
        return self.done - self.start_done, time.monotonic() - self.t0


# ---- executors --------------------------------------------------------------------

def batches_of(campaign, todo, size):
    runs = [campaign.run(i) for i in todo]
    return [runs[k:k + size] for k in range(0, len(runs), size)]


def strip(batch):
    """The run dicts as the runner takes them (no drawn-values dict to ship)."""
    return [{k: v for k, v in r.items() if k != "values"} for r in batch]


def execute_local(ehctl, batches, timeout_s, workers, on_done):
    stop = threading.Event()

    def work(batch):
        out = []
        for run in batch:
            if stop.is_set():
                break
            out.append(campaign_runs.run_one(ehctl, run, timeout_s))
        return out

    pool = concurrent.futures.ThreadPoolExecutor(max_workers=workers)
    futures = {pool.submit(work, strip(b)): b for b in batches}
    try:
        for fut in concurrent.futures.as_completed(futures):
            on_done(futures[fut], fut.result())
    finally:
        stop.set()
        pool.shutdown(wait=True, cancel_futures=True)


def execute_dask(address, ehctl, batches, timeout_s, on_done):
    try:
        from distributed import Client, as_completed
    except ImportError as e:
        raise RuntimeError(f"--scheduler needs the dask distributed package ({e})")
    try:
        client = Client(address, timeout="30s")
    except (OSError, TimeoutError) as e:
        raise RuntimeError(f"cannot reach the Dask scheduler at {address}: {e}")
    try:
        # The workers import the runner from this file (standard library only).
        client.upload_file(str(HERE / "campaign_runs.py"))
        futures = {}
        for b in batches:
            fut = client.submit(campaign_runs.run_batch, ehctl, strip(b), timeout_s, pure=False)
            futures[fut] = b
        lost = 0
        for fut in as_completed(list(futures)):
            try:
                results = fut.result()
            except Exception as e:  # a worker died with the batch: not a row, run again
                lost += len(futures[fut])
                print(f"campaign: a batch of {len(futures[fut])} runs was lost on the cluster "
                      f"({type(e).__name__}: {e})", file=sys.stderr)
                continue
            on_done(futures[fut], results)
        return lost
    finally:
        client.close()


# ---- main -------------------------------------------------------------------------

def parse_args(argv):
    ap = argparse.ArgumentParser(prog="ehctl campaign", description=__doc__)
    ap.add_argument("spec")
    ap.add_argument("--ehctl", required=True, help="the ehctl binary (set by `ehctl campaign`)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--scheduler", default="")
    ap.add_argument("--workers", type=int, default=0)
    ap.add_argument("--batch", type=int, default=0)
    ap.add_argument("--worker-ehctl", default="")
    ap.add_argument("--fresh", action="store_true")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--check", action="store_true")
    return ap.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    ehctl = str(pathlib.Path(args.ehctl).resolve())
    run_ehctl = args.worker_ehctl or ehctl
    try:
        campaign = campaign_spec.load(args.spec, ehctl)
    except campaign_spec.SpecError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.check:
        print(f"{args.spec}: ok, {campaign.n_runs} runs = {campaign.samples} samples x "
              f"{len(campaign.cases)} cases (" +
              ", ".join(f"{c['scenario']} {c['controller']} {c['friction_comp']}"
                        for c in campaign.cases) + "); parameters: " +
              ("; ".join(f"{p.key} {p.describe()}" for p in campaign.parameters) or "none"))
        return 0
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        journal = Journal(out / "journal.jsonl", campaign, args.fresh)
    except UsageError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    total = campaign.n_runs
    todo = [i for i in range(total) if i not in journal.rows]
    where = f"Dask scheduler {args.scheduler}" if args.scheduler else \
        f"local pool of {args.workers or os.cpu_count()}"
    print(f"campaign {campaign.name or args.spec}: {total} runs = {campaign.samples} samples x "
          f"{len(campaign.cases)} cases; {len(journal.rows)} in the journal, {len(todo)} to run "
          f"on the {where}", file=sys.stderr)
    workers = args.workers or os.cpu_count() or 1
    batch = args.batch or max(1, min(16, len(todo) // (workers * 8) or 1))
    progress = Progress(total, len(journal.rows))
    interrupted = 0

    def on_done(batch_runs, results):
        nonlocal interrupted
        values = {r["run"]: r["values"] for r in batch_runs}
        rows = []
        for res in results:
            if res["status"] == campaign_runs.INTERRUPTED:
                continue
            res["values"] = values[res["run"]]
            rows.append(journal_row(res))
        interrupted += len(batch_runs) - len(rows)
        journal.append(rows)
        progress.update(rows)

    def stop(signum, frame):
        raise KeyboardInterrupt  # SIGTERM stops like Ctrl-C: journal kept, exit 130

    signal.signal(signal.SIGTERM, stop)
    t0 = time.monotonic()
    try:
        batches = batches_of(campaign, todo, batch)
        if args.scheduler:
            interrupted += execute_dask(args.scheduler, run_ehctl, batches, campaign.timeout_s,
                                        on_done)
        else:
            execute_local(run_ehctl, batches, campaign.timeout_s, workers, on_done)
    except KeyboardInterrupt:
        progress.finish()
        journal.close()
        print(f"campaign: interrupted, {len(journal.rows)} of {total} rows in {journal.path}; "
              f"run the same command again to finish", file=sys.stderr)
        return 130
    except RuntimeError as e:
        journal.close()
        print(f"error: {e}", file=sys.stderr)
        return 1
    ran, elapsed = progress.finish()
    journal.close()
    missing = total - len(journal.rows)
    if missing:
        print(f"error: {missing} runs did not complete (interrupted or lost); run the same "
              f"command again to finish them", file=sys.stderr)
        return 1
    import campaign_report
    info = {"ran_this_session": ran, "elapsed_s": elapsed, "wall_s": time.monotonic() - t0,
            "runs_per_s": ran / elapsed if elapsed > 0 else None,
            "executor": where, "batch": batch}
    campaign_report.write_all(campaign, journal.rows, out, ehctl, info, plots=not args.no_plots)
    print(f"campaign: ran {ran} runs in {elapsed:.1f} s"
          f"{f' ({ran / elapsed:.1f} runs/s)' if elapsed > 0 and ran else ''}; wrote "
          f"{out / 'runs.parquet'}, runs.csv, summary.md", file=sys.stderr)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except RuntimeError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(1)
