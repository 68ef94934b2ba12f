#!/usr/bin/env python3
"""Plots of `ehctl reproduce`: reads the 1 kHz traces DIR/ehb-*.csv and DIR/ehs-*.csv and
writes the counterparts of paper A's Figs. 16-18 and paper B's Figs. 5, 15-18 as PNGs
next to them.

usage: plot_reproduce.py DIR
"""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def pressure_figure(trace, title, out, zoom=None):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(trace["t_s"], trace["p_des_mpa"], "k--", lw=1.2, label="desired $p_{des}$")
    ax.plot(trace["t_s"], trace["p_m_mpa"], "C0", lw=1.4, label="master cylinder $p_m$")
    ax.plot(trace["t_s"], trace["p_w_mpa"], "C1", lw=0.9, alpha=0.8, label="wheel $p_w$")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("pressure [MPa]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    if zoom:
        ax.set_xlim(*zoom)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def pedal_figure(trace, title, out):
    t = trace["t_s"]
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    a, b, c, d = axes
    a.plot(t, trace["p_des_mpa"], "k--", lw=1.2, label="desired")
    a.plot(t, trace["p_m_mpa"], "C0", lw=1.2, label="actual")
    a.set_ylabel("pressure [MPa]")
    a.set_title(title)
    a.legend(loc="upper right")
    b.plot(t, trace["error_mpa"], "C3", lw=1.0)
    b.set_ylabel("error $p_m - p_{des}$ [MPa]")
    c.plot(t, trace["motor_torque_nm"], "C0", lw=1.0, label="motor torque $T_m$")
    c.plot(t, trace["friction_compensation_nm"], "C2", lw=1.0, label="compensation $\\hat T_f$")
    c.plot(t, trace["friction_torque_nm"], "C1", lw=0.8, alpha=0.8, label="true friction $T_f$")
    c.set_ylabel("torque [N·m]")
    c.legend(loc="upper right", fontsize=8)
    d.plot(t, trace["motor_speed_rad_s"], "C4", lw=1.0)
    d.set_ylabel("motor speed [rad/s]")
    d.set_xlabel("time [s]")
    for ax, tag in zip(axes, "abcd"):
        ax.grid(alpha=0.3)
        ax.text(0.005, 0.92, f"({tag})", transform=ax.transAxes, fontweight="bold")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def ehs_figure(traces, title, out):
    """Paper B Figs. 15-18: (a) command and load-cell force, (b) error against the load
    cell, (c) true friction and its estimate, (d) valve command; one line per trace."""
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    a, b, c, d = axes
    first = next(iter(traces.values()))
    a.plot(first["t_s"], first["force_command_n"], "k--", lw=1.2, label="command")
    for i, (name, tr) in enumerate(traces.items()):
        t = tr["t_s"]
        a.plot(t, tr["load_cell_n"], f"C{i}", lw=1.0, label=f"load cell, {name}")
        b.plot(t, tr["error_n"], f"C{i}", lw=0.9, label=name)
        c.plot(t, tr["friction_estimate_n"], f"C{i}", lw=0.8, label=f"estimate, {name}")
        d.plot(t, tr["valve_command"], f"C{i}", lw=0.8, label=name)
    c.plot(first["t_s"], first["friction_n"], "k", lw=0.8, alpha=0.6, label="true friction")
    a.set_ylabel("force [N]")
    a.set_title(title)
    b.set_ylabel("command − load cell [N]")
    c.set_ylabel("friction [N]")
    d.set_ylabel("valve command [-]")
    d.set_xlabel("time [s]")
    for ax, tag in zip(axes, "abcd"):
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7)
        ax.text(0.005, 0.9, f"({tag})", transform=ax.transAxes, fontweight="bold")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def ehs_identification_figure(trace, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    v = [x * 1e3 for x in trace["v_m_s"]]
    damped = trace.get("damped", [0.0] * len(v))  # re-run with the damping loop on
    kinds = (
        ((1.0, 0.0), "o", "steady run (fitted)"),
        ((1.0, 1.0), "s", "steady with the damping loop (fitted)"),
        ((0.0, 0.0), "x", "limit cycle (left out)"),
        ((0.0, 1.0), "x", "limit cycle, damped too (left out)"),
    )
    for (used, damp), style, label in kinds:
        pick = [i for i in range(len(v)) if trace["used"][i] == used and damped[i] == damp]
        if pick:
            ax.plot([v[i] for i in pick], [trace["friction_n"][i] for i in pick], style,
                    label=label, mfc="none" if damp else None)
    ax.set_xlabel("velocity [mm/s]")
    ax.set_ylabel("friction (p1 − p2)·A − m·a [N]")
    ax.set_title("Constant-velocity friction (cf. paper B Fig. 5)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def ehs_figures(out, made):
    figs = [("fig15_pid_sine.png", "sine", "pid", "PID on the sine (cf. paper B Fig. 15)"),
            ("fig16_pid_square.png", "square", "pid", "PID on the square (cf. paper B Fig. 16)"),
            ("fig17_fuzzy_sine.png", "sine", "fuzzy", "Fuzzy on the sine (cf. paper B Fig. 17)"),
            ("fig18_fuzzy_square.png", "square", "fuzzy",
             "Fuzzy on the square (cf. paper B Fig. 18)")]
    for name, cmd, ctl, title in figs:
        traces = {}
        for comp in ("steady", "dynamic"):
            path = out / f"ehs-{cmd}-{ctl}-{comp}.csv"
            if path.exists():
                traces[comp] = read(path)
        if traces:
            ehs_figure(traces, title, out / name)
            made.append(name)
    if (out / "ehs-identification.csv").exists():
        ehs_identification_figure(read(out / "ehs-identification.csv"),
                                  out / "ehs_identification.png")
        made.append("ehs_identification.png")


def regen_figure(trace, out):
    """ehb-regen: demanded against achieved deceleration, the machine's and the
    brakes' shares, the speed."""
    t = trace["t_s"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 8.5), sharex=True)
    a, b, c = axes
    a.plot(t, trace["demand_decel_m_s2"], "k--", lw=1.2, label="demanded (pedal)")
    a.plot(t, trace["decel_m_s2"], "C0", lw=1.2, label="vehicle")
    a.set_ylabel("deceleration [m/s²]")
    a.set_title("Regenerative blending, brake-by-wire (paper A §2, mode 4)")
    a.legend(loc="upper right")
    b.plot(t, trace["regen_torque_nm"], "C2", lw=1.2, label="regenerative torque")
    b.set_ylabel("wheel torque [N·m]")
    b2 = b.twinx()
    b2.plot(t, trace["p_w_mpa"], "C1", lw=1.0, label="friction: wheel pressure")
    b2.plot(t, trace["p_des_mpa"], "C1", ls=":", lw=1.0, label="requested pressure")
    b2.set_ylabel("pressure [MPa]")
    lines = b.get_legend_handles_labels()[0] + b2.get_legend_handles_labels()[0]
    labels = b.get_legend_handles_labels()[1] + b2.get_legend_handles_labels()[1]
    b.legend(lines, labels, loc="upper right", fontsize=8)
    c.plot(t, [v * 3.6 for v in trace["speed_m_s"]], "C4", lw=1.2)
    c.set_ylabel("speed [km/h]")
    c.set_xlabel("time [s]")
    for ax, tag in zip(axes, "abc"):
        ax.grid(alpha=0.3)
        ax.text(0.01, 0.92, f"({tag})", transform=ax.transAxes)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def failsafe_figure(trace, out):
    """ehb-failsafe: pressure against the backup relation at the driver's force, and
    the plant's mode."""
    t = trace["t_s"]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    a, b = axes
    a.plot(t, trace["p_m_mpa"], "C0", lw=1.3, label="master $p_m$")
    a.plot(t, trace["p_des_mpa"], "k--", lw=1.0, label="controller's $p_{des}$")
    a.plot(t, trace["backup_pressure_mpa"], "C3", ls=":", lw=1.4,
           label="backup relation at the driver's force")
    a.set_ylabel("pressure [MPa]")
    a.set_title("Fail-safe: the controller dies mid-pedal, the driver brakes on")
    a.legend(loc="upper right", fontsize=8)
    b.plot(t, trace["mode"], "C2", lw=1.2, label="plant mode (1 brake-by-wire, 3 backup)")
    b.plot(t, trace["unhealthy"], "C3", lw=0.8, label="command unhealthy")
    b.plot(t, [f / 1000 for f in trace["push_rod_force_n"]], "C1", lw=1.0,
           label="push-rod force [kN]")
    b.set_xlabel("time [s]")
    b.legend(loc="upper right", fontsize=8)
    for ax, tag in zip(axes, "ab"):
        ax.grid(alpha=0.3)
        ax.text(0.01, 0.92, f"({tag})", transform=ax.transAxes)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = pathlib.Path(argv[1])
    made = []
    if (out / "ehb-rect.csv").exists():
        pressure_figure(read(out / "ehb-rect.csv"),
                        "0 → 10 MPa rectangular request (cf. paper A Fig. 16)",
                        out / "fig16_rect.png")
        made.append("fig16_rect.png")
    if (out / "ehb-step.csv").exists():
        pressure_figure(read(out / "ehb-step.csv"), "1 MPa steps (cf. paper A Fig. 17)",
                        out / "fig17_step.png")
        made.append("fig17_step.png")
    if (out / "ehb-pedal.csv").exists():
        pedal_figure(read(out / "ehb-pedal.csv"),
                     "Driver pedal test, friction compensation on (cf. paper A Fig. 18)",
                     out / "fig18_pedal.png")
        made.append("fig18_pedal.png")
    if (out / "ehb-pedal-nocomp.csv").exists():
        pedal_figure(read(out / "ehb-pedal-nocomp.csv"),
                     "Driver pedal test, friction compensation off",
                     out / "fig18_pedal_nocomp.png")
        made.append("fig18_pedal_nocomp.png")
    if (out / "ehb-regen.csv").exists():
        regen_figure(read(out / "ehb-regen.csv"), out / "modes_regen.png")
        made.append("modes_regen.png")
    if (out / "ehb-failsafe.csv").exists():
        failsafe_figure(read(out / "ehb-failsafe.csv"), out / "modes_failsafe.png")
        made.append("modes_failsafe.png")
    ehs_figures(out, made)
    print("plots:", ", ".join(made))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
