#!/usr/bin/env python3
"""Friction demo: one velocity trajectory through `ehctl friction` for several models.

Writes into OUT (default out/demo):
  velocity.csv            the trajectory (t [s], v [m/s]; v_k holds over [t_k, t_k+1))
  friction_<model>.csv    what `ehctl friction --model <model>` wrote (t, v, F[, z])
  summary.csv             the table printed on stdout
  friction_demo.png       velocity, force over time, and force against velocity

The trajectory (1 kHz, 8 s) visits what separates the models: a stick phase at rest,
slow creep through the Stribeck region, fast motion, reversals, and a stop.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

MODELS = ["lugre", "lugre-steady", "tustin", "four-line"]
REFERENCE = "lugre"


def velocity_profile(dt=1e-3, duration=8.0):
    """Piecewise profile [m/s]: each entry (until_s, function of t)."""
    def ramp(t0, t1, v0, v1):
        return lambda t: v0 + (v1 - v0) * (t - t0) / (t1 - t0)

    pieces = [
        (0.5, lambda t: 0.0),                     # at rest (stick)
        (1.5, ramp(0.5, 1.5, 0.0, 0.02)),         # slow start through the Stribeck dip
        (2.5, lambda t: 0.02),                    # constant creep
        (3.0, ramp(2.5, 3.0, 0.02, 0.0)),         # slow down to rest
        (3.5, lambda t: 0.0),                     # stick phase
        (5.5, lambda t: -0.08 * math.sin(math.pi * (t - 3.5) / 2.0)),   # negative stroke
        (6.0, lambda t: 0.0),                     # stick phase
        (8.0, lambda t: 0.05 * math.sin(2 * math.pi * 1.0 * (t - 6.0))),  # reversals
    ]
    n = int(round(duration / dt))
    rows = []
    for k in range(n):
        t = k * dt
        for until, f in pieces:
            if t < until - 1e-12:
                rows.append((t, f(t)))
                break
        else:
            rows.append((t, 0.0))
    return rows


def write_velocity(path, rows):
    with open(path, "w", newline="") as fh:
        fh.write("t,v\n")
        for t, v in rows:
            fh.write(f"{t:.6f},{v:.9g}\n")


def read_csv(path):
    """Columns by header name; '#' lines are comments."""
    with open(path, newline="") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    reader = csv.reader(lines)
    header = [h.strip() for h in next(reader)]
    cols = {h: [] for h in header}
    for row in reader:
        for h, x in zip(header, row):
            cols[h].append(float(x))
    return cols


def run_ehctl(ehctl, model, velocity_csv, out_csv):
    cmd = [ehctl, "friction", "--model", model, "--velocity", velocity_csv, "--out", out_csv]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.stderr.write(f"error: {' '.join(cmd)} exited {proc.returncode}\n{proc.stdout}{proc.stderr}")
        sys.exit(1)
    cols = read_csv(out_csv)
    for name in ("t", "v", "F"):
        if name not in cols:
            sys.exit(f"error: {out_csv} has no column '{name}' (header: {', '.join(cols)})")
    return cols


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ehctl", default=os.environ.get("EHCTL_BIN", "build/src/ehctl"),
                    help="path of the ehctl binary (default $EHCTL_BIN or build/src/ehctl)")
    ap.add_argument("--out", default="out/demo", help="output directory (default out/demo)")
    ap.add_argument("--no-plot", action="store_true", help="skip the PNG")
    args = ap.parse_args()

    os.makedirs(args.out, exist_ok=True)
    profile = velocity_profile()
    velocity_csv = os.path.join(args.out, "velocity.csv")
    write_velocity(velocity_csv, profile)

    results = {}
    for model in MODELS:
        out_csv = os.path.join(args.out, f"friction_{model}.csv")
        results[model] = run_ehctl(args.ehctl, model, velocity_csv, out_csv)
        if len(results[model]["F"]) != len(profile):
            sys.exit(f"error: {out_csv} has {len(results[model]['F'])} rows, expected {len(profile)}")

    ref = results[REFERENCE]["F"]
    header = ["model", "F_max_N", "F_min_N", "F_at_rest_max_abs_N", "rms_diff_vs_lugre_N",
              "max_abs_diff_vs_lugre_N"]
    table = []
    for model in MODELS:
        f = results[model]["F"]
        v = results[model]["v"]
        at_rest = [abs(fk) for fk, vk in zip(f, v) if vk == 0.0]
        diff = [a - b for a, b in zip(f, ref)]
        table.append([model, max(f), min(f), max(at_rest) if at_rest else 0.0, rms(diff),
                      max(abs(d) for d in diff)])

    with open(os.path.join(args.out, "summary.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for row in table:
            w.writerow([row[0]] + [f"{x:.3f}" for x in row[1:]])

    print(f"velocity trajectory: {len(profile)} samples at 1 kHz ({len(profile) / 1000:.1f} s), "
          f"|v| <= {max(abs(v) for _, v in profile):.3f} m/s -> {velocity_csv}")
    widths = [14, 10, 10, 20, 20, 24]
    print("".join(h.ljust(wd) if i == 0 else h.rjust(wd) for i, (h, wd) in enumerate(zip(header, widths))))
    for row in table:
        print(row[0].ljust(widths[0]) + "".join(f"{x:.1f}".rjust(wd) for x, wd in zip(row[1:], widths[1:])))
    print("F_max/F_min: peak (breakaway) forces over the run; F_at_rest: largest |F| while v = 0 "
          "(only LuGre carries force at rest).")

    if not args.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t = [row[0] for row in profile]
        fig, axes = plt.subplots(3, 1, figsize=(10, 10))
        axes[0].plot(t, [row[1] * 1e3 for row in profile], color="k")
        axes[0].set_ylabel("v [mm/s]")
        axes[0].set_title("ehctl friction: velocity trajectory and friction per model")
        for model in MODELS:
            axes[1].plot(t, results[model]["F"], label=model, linewidth=1)
            axes[2].plot([x * 1e3 for x in results[model]["v"]], results[model]["F"], ".",
                         markersize=1.5, label=model)
        axes[1].set_xlabel("t [s]")
        axes[1].set_ylabel("F [N]")
        axes[1].legend(loc="upper right")
        axes[2].set_xlabel("v [mm/s]")
        axes[2].set_ylabel("F [N]")
        axes[2].legend(loc="lower right", markerscale=8)
        for ax in axes:
            ax.grid(True, alpha=0.3)
        fig.tight_layout()
        png = os.path.join(args.out, "friction_demo.png")
        fig.savefig(png, dpi=110)
        print(f"plot: {png}")
    print(f"CSVs and summary.csv: {args.out}/")


if __name__ == "__main__":
    main()
