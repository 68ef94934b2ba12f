"""One campaign run = one `ehctl sim ... --json -` process; a batch = several in a row.

Standard library only: on a Dask cluster this file is shipped to every worker with
`Client.upload_file`, and the workers import it to execute the batches.

A run is a dict: run, sample, scenario, controller, friction_comp, seed and sets (a
list of [key, text] pairs, text exactly as passed to --set). Its result is the same
dict plus status, exit_code, message and metrics (name -> float, NaN for null).
"""
import json
import math
import signal
import subprocess

# status of a run, by how its ehctl process ended
OK = "ok"                    # exit 0, summary parsed
INVALID = "invalid"          # exit 2: ehctl refused the drawn parameters (e.g. f_s < f_c)
FAILED = "failed"            # exit 1 (or any other code, or no readable summary)
CRASHED = "crashed"          # killed by a signal it did not get from the campaign
TIMEOUT = "timeout"          # still running after the spec's timeout_s
INTERRUPTED = "interrupted"  # SIGINT/SIGTERM: the campaign is stopping; never journaled

_INTERRUPT_SIGNALS = {signal.SIGINT, signal.SIGTERM}


def sim_argv(ehctl, run, csv=None):
    """The `ehctl sim` command line of a run (--csv adds the 1 kHz trace)."""
    argv = [str(ehctl), "sim", run["scenario"], "--controller", run["controller"],
            "--friction-comp", run["friction_comp"], "--seed", str(run["seed"])]
    for key, text in run["sets"]:
        argv += ["--set", f"{key}={text}"]
    argv += ["--json", "-"]
    if csv is not None:
        argv += ["--csv", str(csv)]
    return argv


def _last_line(text):
    lines = [line for line in text.strip().splitlines() if line.strip()]
    return lines[-1].strip() if lines else ""


def parse_summary(stdout):
    """Metrics of the JSON summary `--json -` writes first on stdout (the human-readable
    lines follow it)."""
    summary, _ = json.JSONDecoder().raw_decode(stdout.lstrip())
    return {name: (math.nan if value is None else float(value))
            for name, value in summary["metrics"].items()}


def run_one(ehctl, run, timeout_s):
    result = dict(run, status=OK, exit_code=0, message="", metrics={})
    try:
        proc = subprocess.run(sim_argv(ehctl, run), capture_output=True, text=True,
                              timeout=timeout_s)
    except subprocess.TimeoutExpired:
        result.update(status=TIMEOUT, exit_code=-1, message=f"no result after {timeout_s} s")
        return result
    except OSError as e:
        result.update(status=FAILED, exit_code=127, message=f"cannot run {ehctl}: {e}")
        return result
    result["exit_code"] = proc.returncode
    if proc.returncode < 0:
        sig = -proc.returncode
        status = INTERRUPTED if sig in _INTERRUPT_SIGNALS else CRASHED
        result.update(status=status, message=f"killed by {signal.Signals(sig).name}")
        return result
    if proc.returncode != 0:
        result.update(status=INVALID if proc.returncode == 2 else FAILED,
                      message=_last_line(proc.stderr) or f"exit {proc.returncode}")
        return result
    try:
        result["metrics"] = parse_summary(proc.stdout)
    except (ValueError, KeyError, TypeError) as e:
        result.update(status=FAILED, message=f"unreadable summary on stdout: {e}")
    return result


def run_batch(ehctl, runs, timeout_s):
    """Run each of `runs` in turn; a list of results in the same order."""
    return [run_one(ehctl, run, timeout_s) for run in runs]
