"""The campaign's outputs from its journal rows: the table (runs.parquet, runs.csv), the
summary (summary.json, summary.md) and the plots (plots/*.png).

The table is a function of the rows only (sorted by run, no timings), so two campaigns
with the same spec and seed write the same table whatever ran them and in what order.
"""
import csv
import json
import math
import shlex
import subprocess

import numpy as np

import campaign_runs

QUANTILES = (0.05, 0.5, 0.95)
BASE = ("run", "sample", "scenario", "controller", "friction_comp", "seed")
TAIL = ("status", "exit_code", "message")


def case_name(row):
    return f"{row['scenario']} {row['controller']} {row['friction_comp']}"


def metric_names(campaign, rows):
    names = set()
    for case in campaign.cases:
        names |= set(case["nominal"])
    for row in rows:
        names |= set(row["metrics"])
    return sorted(names)


def columns(campaign, rows):
    """[(name, kind)] with kind int, str or float, and the values of each column."""
    metrics = metric_names(campaign, rows)
    cols = [("run", "int"), ("sample", "int"), ("scenario", "str"), ("controller", "str"),
            ("friction_comp", "str"), ("seed", "int")]
    cols += [(p.key, "float" if p.is_numeric() else "str") for p in campaign.parameters]
    cols += [(m, "float") for m in metrics]
    cols += [("status", "str"), ("exit_code", "int"), ("message", "str")]
    data = {name: [] for name, _ in cols}
    for row in rows:
        for name, kind in cols:
            if name in row and name not in ("metrics", "values"):
                value = row[name]
            elif name in row["values"]:
                value = row["values"][name]
            else:
                value = row["metrics"].get(name, math.nan)
            data[name].append(float(value) if kind == "float" else value)
    return cols, data


def write_table(campaign, rows, out):
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols, data = columns(campaign, rows)
    types = {"int": pa.int64(), "str": pa.string(), "float": pa.float64()}
    # A metric the scenario does not define (JSON null, NaN here) is a Parquet null.
    table = pa.table({name: pa.array(data[name], type=types[kind],
                                     mask=[v != v for v in data[name]] if kind == "float" else None)
                      for name, kind in cols})
    pq.write_table(table, out / "runs.parquet")
    with open(out / "runs.csv", "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow([name for name, _ in cols])
        for k in range(len(rows)):
            line = []
            for name, kind in cols:
                v = data[name][k]
                line.append(("" if math.isnan(v) else repr(v)) if kind == "float" else v)
            w.writerow(line)
    return cols, data


def ranks(x):
    """Ranks 1..n, ties at their mean rank (for Spearman's correlation)."""
    order = np.argsort(x, kind="mergesort")
    r = np.empty(len(x))
    r[order] = np.arange(1, len(x) + 1)
    values, inverse = np.unique(x, return_inverse=True)
    if len(values) < len(x):
        sums = np.bincount(inverse, weights=r)
        counts = np.bincount(inverse)
        r = (sums / counts)[inverse]
    return r


def spearman(x, y):
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 3:
        return None
    rx, ry = ranks(x[ok]), ranks(y[ok])
    if rx.std() == 0 or ry.std() == 0:
        return None
    return float(np.corrcoef(rx, ry)[0, 1])


def reproduce(ehctl, row, csv_path):
    """Rerun a row with --csv; (metrics equal to the row's, argv without --csv)."""
    run = {k: row[k] for k in ("scenario", "controller", "friction_comp", "seed")}
    run["sets"] = [[k, _text(v)] for k, v in row["values"].items()]
    argv = campaign_runs.sim_argv(ehctl, run)
    proc = subprocess.run(campaign_runs.sim_argv(ehctl, run, csv=csv_path), capture_output=True,
                          text=True, timeout=600)
    same = False
    if proc.returncode == 0:
        again = campaign_runs.parse_summary(proc.stdout)
        same = all((math.isnan(a) and math.isnan(row["metrics"].get(k, math.nan))) or
                   a == row["metrics"].get(k) for k, a in again.items())
    return same, argv


def _text(value):
    import campaign_spec
    return campaign_spec.set_text(value)


def _finite(v):
    return v if v is not None and math.isfinite(v) else None


def summarise(campaign, rows, ehctl, out, info):
    metrics = metric_names(campaign, rows)
    ok = [r for r in rows if r["status"] == campaign_runs.OK]
    status = {}
    for r in rows:
        status[r["status"]] = status.get(r["status"], 0) + 1
    cases = []
    numeric = [p.key for p in campaign.parameters if p.is_numeric()]
    for case in campaign.cases:
        name = f"{case['scenario']} {case['controller']} {case['friction_comp']}"
        mine = [r for r in rows if case_name(r) == name]
        good = [r for r in mine if r["status"] == campaign_runs.OK]
        entry = {"case": name, "runs": len(mine), "ok": len(good), "metrics": {},
                 "sensitivity": {}}
        for m in metrics:
            v = np.array([r["metrics"].get(m, math.nan) for r in good], dtype=float)
            v = v[np.isfinite(v)]
            if len(v) == 0:
                continue
            q = np.quantile(v, QUANTILES)
            worst = max((r for r in good if _finite(r["metrics"].get(m)) is not None),
                        key=lambda r: (r["metrics"][m], -r["run"]))
            entry["metrics"][m] = {
                "n": int(len(v)), "mean": float(v.mean()), "p05": float(q[0]),
                "p50": float(q[1]), "p95": float(q[2]), "max": float(v.max()),
                "nominal": _finite(case["nominal"].get(m)), "worst_run": worst["run"]}
            sens = {}
            for key in numeric:
                x = np.array([r["values"][key] for r in good], dtype=float)
                y = np.array([r["metrics"].get(m, math.nan) for r in good], dtype=float)
                sens[key] = spearman(x, y)
            entry["sensitivity"][m] = sens
        cases.append(entry)

    worst = {}
    reruns = {}  # run -> (reproduced, argv, trace): one rerun per run, however many metrics
    (out / "worst").mkdir(exist_ok=True)
    for m in metrics:
        candidates = [r for r in ok if _finite(r["metrics"].get(m)) is not None]
        if not candidates:
            continue
        row = max(candidates, key=lambda r: (r["metrics"][m], -r["run"]))
        if row["run"] not in reruns:
            csv_path = out / "worst" / f"run{row['run']}.csv"
            reruns[row["run"]] = (*reproduce(ehctl, row, csv_path), csv_path)
        same, argv, csv_path = reruns[row["run"]]
        worst[m] = {"run": row["run"], "value": row["metrics"][m], "case": case_name(row),
                    "parameters": row["values"], "seed": row["seed"],
                    "command": shlex.join(argv), "argv": argv, "reproduced": same,
                    "trace": str(csv_path.relative_to(out))}
    failures = [{"run": r["run"], "case": case_name(r), "status": r["status"],
                 "message": r["message"]} for r in rows if r["status"] != campaign_runs.OK]
    summary = {"campaign": campaign.name, "spec": str(campaign.path),
               "fingerprint": campaign.fingerprint(), "seed": campaign.seed,
               "runs": len(rows), "samples": campaign.samples, "status": status,
               "parameters": {p.key: p.describe() for p in campaign.parameters},
               "cases": cases, "worst": worst, "not_ok": failures[:50],
               "not_ok_count": len(failures), "execution": info}
    with open(out / "summary.json", "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=2, allow_nan=False, default=str)
        f.write("\n")
    write_markdown(summary, out / "summary.md")
    return summary


def _g(v):
    return "n/a" if v is None else f"{v:.4g}"


def write_markdown(s, path):
    lines = [f"# Campaign {s['campaign'] or s['spec']}", "",
             f"{s['runs']} runs ({s['samples']} samples x {len(s['cases'])} cases), seed "
             f"{s['seed']}, spec fingerprint {s['fingerprint']}. Status: "
             + ", ".join(f"{k} {v}" for k, v in sorted(s["status"].items())) + ".", ""]
    ex = s["execution"]
    if ex.get("runs_per_s"):
        lines += [f"This session ran {ex['ran_this_session']} runs in {ex['elapsed_s']:.1f} s "
                  f"({ex['runs_per_s']:.1f} runs/s) on the {ex['executor']}.", ""]
    lines += ["Parameters:", ""] + [f"- `{k}`: {v}" for k, v in s["parameters"].items()] + [""]
    for case in s["cases"]:
        lines += [f"## {case['case']} ({case['ok']} of {case['runs']} ok)", "",
                  "| metric | nominal | mean | p05 | p50 | p95 | max | worst run |",
                  "|---|---|---|---|---|---|---|---|"]
        for m, q in case["metrics"].items():
            lines.append(f"| {m} | {_g(q['nominal'])} | {_g(q['mean'])} | {_g(q['p05'])} | "
                         f"{_g(q['p50'])} | {_g(q['p95'])} | {_g(q['max'])} | {q['worst_run']} |")
        sens = case["sensitivity"]
        keys = list(next(iter(sens.values()), {}))  # spec order
        if keys:
            lines += ["", "Sensitivity (Spearman rank correlation of metric with parameter):", "",
                      "| metric | " + " | ".join(f"`{k}`" for k in keys) + " |",
                      "|---|" + "---|" * len(keys)]
            for m, v in sens.items():
                lines.append(f"| {m} | " + " | ".join(_g(v.get(k)) for k in keys) + " |")
        lines.append("")
    lines += ["## Worst run of each metric", "",
              "Each command line reproduces its run exactly (checked when this summary was "
              "written: `reproduced`).", ""]
    for m, w in s["worst"].items():
        lines += [f"- **{m}** = {w['value']:.6g} in run {w['run']} ({w['case']}), reproduced: "
                  f"{'yes' if w['reproduced'] else 'NO'}, trace `{w['trace']}`:", "",
                  f"  ```sh\n  {w['command']}\n  ```", ""]
    if s["not_ok_count"]:
        lines += [f"## Runs not ok ({s['not_ok_count']})", ""]
        lines += [f"- run {f['run']} ({f['case']}): {f['status']}: {f['message']}"
                  for f in s["not_ok"]]
        lines.append("")
    path.write_text("\n".join(lines), encoding="utf-8")


def plot(campaign, rows, summary, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    ok = [r for r in rows if r["status"] == campaign_runs.OK]
    metrics = [m for m in metric_names(campaign, rows)
               if any(_finite(r["metrics"].get(m)) is not None for r in ok)]
    names = [f"{c['scenario']} {c['controller']} {c['friction_comp']}" for c in campaign.cases]
    if not metrics or not ok:
        return
    by_case = {n: [r for r in ok if case_name(r) == n] for n in names}

    fig, axes = plt.subplots(len(metrics), 1, figsize=(8, 2.2 * len(metrics)), squeeze=False)
    for ax, m in zip(axes[:, 0], metrics):
        for n in names:
            v = np.array([r["metrics"].get(m, math.nan) for r in by_case[n]], dtype=float)
            v = v[np.isfinite(v)]
            if len(v):
                ax.hist(v, bins=40, histtype="step", label=n)
        ax.set_xlabel(m)
        ax.set_ylabel("runs")
    axes[0, 0].legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(plots / "distributions.png", dpi=90)
    plt.close(fig)

    numeric = [p.key for p in campaign.parameters if p.is_numeric() and
               len({r["values"][p.key] for r in ok}) > 1]
    if numeric:
        fig, axes = plt.subplots(len(metrics), len(numeric),
                                 figsize=(3.2 * len(numeric), 2.4 * len(metrics)), squeeze=False)
        for i, m in enumerate(metrics):
            for k, key in enumerate(numeric):
                ax = axes[i, k]
                for n in names:
                    x = [r["values"][key] for r in by_case[n]]
                    y = [r["metrics"].get(m, math.nan) for r in by_case[n]]
                    ax.scatter(x, y, s=3, alpha=0.5, label=n)
                if i == len(metrics) - 1:
                    ax.set_xlabel(key, fontsize="small")
                if k == 0:
                    ax.set_ylabel(m, fontsize="small")
        axes[0, 0].legend(fontsize="x-small", markerscale=3)
        fig.tight_layout()
        fig.savefig(plots / "sensitivity.png", dpi=80)
        plt.close(fig)

    worst = summary["worst"]
    if worst:
        fig, axes = plt.subplots(len(worst), 1, figsize=(8, 2.4 * len(worst)), squeeze=False)
        for ax, (m, w) in zip(axes[:, 0], worst.items()):
            path = out / w["trace"]
            if not path.exists():
                continue
            with open(path, encoding="utf-8") as f:
                header = f.readline().strip().split(",")
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
            t = data[:, header.index("t_s")]
            pairs = [("p_des_mpa", "p_m_mpa", "MPa"), ("force_command_n", "load_cell_n", "N")]
            for want, got, unit in pairs:
                if want in header and got in header:
                    ax.plot(t, data[:, header.index(want)], label=want)
                    ax.plot(t, data[:, header.index(got)], label=got)
                    ax.set_ylabel(unit)
            ax.set_title(f"worst {m} = {w['value']:.4g}: run {w['run']} ({w['case']})",
                         fontsize="small")
            ax.legend(fontsize="x-small")
        axes[-1, 0].set_xlabel("t [s]")
        fig.tight_layout()
        fig.savefig(plots / "worst_traces.png", dpi=90)
        plt.close(fig)


def write_all(campaign, journal_rows, out, ehctl, info, plots=True):
    rows = [journal_rows[i] for i in sorted(journal_rows)]
    write_table(campaign, rows, out)
    summary = summarise(campaign, rows, ehctl, out, info)
    if plots:
        plot(campaign, rows, summary, out)
    return summary
