#!/usr/bin/env python3
"""Writes benches/RESULTS.md and benches/scaling.svg from the last benchmark run.

Reads criterion's median point estimates (target/criterion/**/new/{benchmark,estimates}.json)
and the side files of the bench programs (target/graspforce-bench/*.json: iteration counts,
Example 3 per-step timings, the peers' accuracy). The tables need the Python standard library
only; the plot needs matplotlib (scripts/bench runs this script in a virtual environment that
has it).

Usage: python3 scripts/bench_results.py   (run by scripts/bench after the benchmarks)
"""

import glob
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
if not os.path.isabs(TARGET):
    TARGET = os.path.join(ROOT, TARGET)
CRITERION = os.path.join(TARGET, "criterion")
SIDE = os.path.join(TARGET, "graspforce-bench")
RESULTS = os.path.join(ROOT, "benches", "RESULTS.md")
SVG = os.path.join(ROOT, "benches", "scaling.svg")

CONTACTS = [3, 5, 10, 20]
FACES = [4, 8, 16, 32, 64]
MODELS = [f"m{m}" for m in FACES] + ["cone"]


# ----------------------------------------------------------------------------------------------
# Inputs
# ----------------------------------------------------------------------------------------------


def load_medians():
    """full_id -> median time in ns."""
    out = {}
    for bench in glob.glob(os.path.join(CRITERION, "**", "new", "benchmark.json"), recursive=True):
        est = os.path.join(os.path.dirname(bench), "estimates.json")
        if not os.path.exists(est):
            continue
        with open(bench) as f:
            full_id = json.load(f)["full_id"]
        with open(est) as f:
            out[full_id] = json.load(f)["median"]["point_estimate"]
    return out


def side(name):
    path = os.path.join(SIDE, name + ".json")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return json.load(f)


def command(args):
    try:
        return subprocess.run(args, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def machine():
    model = ""
    for line in command(["lscpu"]).splitlines():
        if line.startswith("Model name:"):
            model = line.split(":", 1)[1].strip()
    return [
        ("CPU (lscpu model name)", model or "unknown"),
        ("cores (nproc)", command(["nproc"]) or str(os.cpu_count())),
        ("kernel", command(["uname", "-sr"])),
        ("rustc", command(["rustc", "-V"])),
        ("load average when the report was written", " ".join(f"{x:.2f}" for x in os.getloadavg())),
    ]


# ----------------------------------------------------------------------------------------------
# Formatting
# ----------------------------------------------------------------------------------------------


def fmt_time(ns):
    if ns is None:
        return "—"
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        # Three significant digits: 999.6 ns prints as 1 µs, not as 1e+03 ns.
        if ns >= 0.9995 * scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def fmt_ratio(x):
    if x is None:
        return "—"
    return f"{x:.3g}"


def fmt_num(x, spec=".2g"):
    return "—" if x is None else format(x, spec)


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------------
# Sections
# ----------------------------------------------------------------------------------------------


class Report:
    def __init__(self):
        self.t = load_medians()
        self.report_gf = {(r["case"], r["solver"]): r for r in side("report_graspforce")}
        self.report_acc = {(r["case"], r["peer"]): r for r in side("report_accuracy")}
        self.traj = {(r["method"], r["mode"]): r for r in side("trajectory")}
        self.scaling_gf = {(r["model"], int(r["n"])): r for r in side("scaling_graspforce")}
        self.scaling_acc = {(r["model"], int(r["n"]), r["peer"]): r for r in side("scaling_accuracy")}
        self.targets = []

    def get(self, key):
        return self.t.get(key)

    def target(self, what, measured, required, ok, note=""):
        status = "—" if ok is None else ("met" if ok else "**missed**")
        self.targets.append((what, measured, required, status, note))

    def step_ratio(self, what, num, den, required, ok, note=""):
        """A target on the ratio of two trajectory cases' median steps; returns the ratio."""
        s = num["step_ns_median"] / den["step_ns_median"]
        measured = f"{s:.3g}x ({fmt_time(num['step_ns_median'])} vs {fmt_time(den['step_ns_median'])})"
        self.target(what, measured, required, ok(s), note)
        return s

    def speedup_target(self, what, gf_key, peer_key, factor):
        gf, peer = self.get(gf_key), self.get(peer_key)
        s = ratio(peer, gf)
        measured = f"{fmt_ratio(s)}x ({fmt_time(gf)} vs {fmt_time(peer)})" if s else "not measured"
        note = "" if s is None or s >= factor else f"short by a factor {factor / s:.3g}"
        self.target(what, measured, f">= {factor}x", None if s is None else s >= factor, note)

    def examples(self):
        out = []
        for case in ("ex1", "ex2"):
            g = f"report_{case}"
            rows = []
            gf_rows = [
                ("gf_exact", "graspforce exact, outer pyramid m=12"),
                ("gf_exact_capi", "graspforce exact through the C ABI"),
                ("gf_dual_report", "graspforce dual gradient, report's alpha 0.7 eps 1e-4"),
                ("gf_dual_auto", "graspforce dual gradient, automatic step"),
                ("gf_cone", "graspforce exact, exact cone"),
            ]
            for key, label in gf_rows:
                r = self.report_gf.get((case, key.replace("_capi", "")), {})
                rows.append(
                    (label, fmt_time(self.get(f"{g}/{key}")), "", "", fmt_num(r.get("iterations"), ".0f"), "", "")
                )
            peers = [
                ("clarabel_qp", "gf_exact", "Clarabel QP, setup + solve"),
                ("clarabel_qp_solve", "gf_exact", "Clarabel QP, solve phase (update_b)"),
                ("osqp_qp", "gf_exact", "OSQP QP, setup + solve"),
                ("osqp_qp_solve", "gf_exact", "OSQP QP, solve phase (update_bounds)"),
                ("clarabel_socp", "gf_cone", "Clarabel SOCP, setup + solve"),
                ("clarabel_socp_solve", "gf_cone", "Clarabel SOCP, solve phase (update_b)"),
            ]
            for key, ref, label in peers:
                peer = key.replace("_solve", "")
                acc = self.report_acc.get((case, peer), {})
                pt, gt = self.get(f"{g}/{key}"), self.get(f"{g}/{ref}")
                rows.append(
                    (
                        label,
                        fmt_time(pt),
                        f"{fmt_ratio(ratio(gt, pt))} ({ref})",
                        fmt_ratio(ratio(pt, gt)),
                        fmt_num(acc.get("iterations"), ".0f"),
                        fmt_num(acc.get("objective_rel_diff"), "+.1e"),
                        f"{fmt_num(acc.get('equilibrium_residual'), '.0e')} / {fmt_num(acc.get('model_violation'), '.0e')}",
                    )
                )
            out.append(f"### Example {case[-1]} (cold solves)\n")
            out.append(
                table(
                    [
                        "solver",
                        "median",
                        "graspforce / peer",
                        "speed-up",
                        "iterations",
                        "objective rel. diff",
                        "equilibrium res. / model viol.",
                    ],
                    rows,
                )
            )
            out.append("")
        self.speedup_target("Ex. 1, exact vs Clarabel QP (setup + solve)", "report_ex1/gf_exact", "report_ex1/clarabel_qp", 50)
        self.speedup_target("Ex. 1, exact vs OSQP (setup + solve)", "report_ex1/gf_exact", "report_ex1/osqp_qp", 10)
        self.speedup_target(
            "Ex. 1, exact cone vs Clarabel SOCP (setup + solve)", "report_ex1/gf_cone", "report_ex1/clarabel_socp", 50
        )
        return "\n".join(out)

    def capi(self):
        rows = []
        for case in ("ex1", "ex2"):
            rust, c = self.get(f"report_{case}/gf_exact"), self.get(f"report_{case}/gf_exact_capi")
            over = None if rust is None or c is None else c - rust
            rows.append((f"Example {case[-1]}", fmt_time(rust), fmt_time(c), fmt_ratio(ratio(c, rust)), fmt_num(over, "+.0f") + " ns"))
        return table(["case", "Rust API", "C ABI", "C / Rust", "overhead"], rows)

    def trajectory(self):
        rows = []
        for method in ("exact", "active_set", "dual_report"):
            for mode in ("warm", "cold"):
                r = self.traj.get((method, mode), {})
                rows.append(
                    (
                        method,
                        mode,
                        fmt_time(self.get(f"trajectory_ex3/{method}_{mode}")),
                        fmt_time(r.get("step_ns_median")),
                        f"{fmt_time(r.get('step_ns_worst'))} (step {fmt_num(r.get('worst_step'), '.0f')})",
                        fmt_num(r.get("iterations_median"), ".0f"),
                        fmt_num(r.get("iterations_max"), ".0f"),
                        fmt_num(r.get("iterations_mean"), ".1f"),
                    )
                )
        text = table(
            [
                "method",
                "mode",
                "criterion median per step",
                "median of the per-step medians",
                "worst per-step median",
                "iterations median",
                "max",
                "mean",
            ],
            rows,
        )
        w, c = self.traj.get(("exact", "warm")), self.traj.get(("exact", "cold"))
        if w and c:
            s = self.step_ratio("Ex. 3, exact: warm median step vs cold", c, w, ">= 3x", lambda s: s >= 3)
            ok = w["step_ns_worst"] <= c["step_ns_worst"] and w["step_ns_worst"] < c["step_ns_median"]
            self.target(
                "Ex. 3, exact: worst warm step vs worst and median cold steps",
                f"{fmt_time(w['step_ns_worst'])} vs {fmt_time(c['step_ns_worst'])} and {fmt_time(c['step_ns_median'])}",
                "warm worst <= cold worst, < cold median",
                ok,
            )
        else:
            self.target("Ex. 3 warm vs cold", "not measured", ">= 3x; worst warm <= cold", None)
        a = self.traj.get(("active_set", "warm"))
        if w and a:
            self.step_ratio(
                "Ex. 3: default's warm step vs the active set's (method = 3)",
                w,
                a,
                "<= 1x",
                lambda s: s <= 1,
                "below 8 contacts the default runs the active set itself (the fixed rule)",
            )
        cw, cc = self.get("trajectory_ex3/exact_warm"), self.get("trajectory_ex3/exact_cold")
        extra = f"\n\nCriterion's per-step estimate, exact: cold / warm = {fmt_ratio(ratio(cc, cw))}."
        return text + extra

    def scaling(self):
        out = []
        rows = []
        for n in CONTACTS:
            cells = []
            for m in MODELS:
                r = self.scaling_gf.get((m, n), {})
                cells.append(f"{fmt_time(self.get(f'scaling/gf_{m}/{n}'))} ({fmt_num(r.get('iterations'), '.0f')})")
            rows.append([str(n)] + cells)
        out.append("graspforce, cold solves, median (iterations in parentheses):\n")
        out.append(table(["n"] + MODELS, rows))
        out.append("")
        peers = [("clarabel_qp", MODELS[:-1]), ("osqp_qp", MODELS[:-1]), ("clarabel_socp", ["cone"])]
        for peer, models in peers:
            rows = []
            for n in CONTACTS:
                cells = []
                for m in models:
                    full = self.get(f"scaling_peers/{peer}_{m}/{n}")
                    phase = self.get(f"scaling_peers/{peer}_solve_{m}/{n}")
                    gf = self.get(f"scaling/gf_{m}/{n}")
                    cells.append(f"{fmt_time(full)} / {fmt_time(phase)} ({fmt_ratio(ratio(full, gf))}x)")
                rows.append([str(n)] + cells)
            out.append(f"{peer}: setup + solve / solve phase (speed-up of graspforce over setup + solve):\n")
            out.append(table(["n"] + models, rows))
            out.append("")
        for peer in ("clarabel_qp", "osqp_qp"):
            self.speedup_target(
                f"n = 20, m = 64, exact vs {peer} (setup + solve)",
                "scaling/gf_m64/20",
                f"scaling_peers/{peer}_m64/20",
                5,
            )
        return "\n".join(out)

    def accuracy(self):
        rows = []
        for (model, n, peer), r in sorted(self.scaling_acc.items(), key=lambda kv: (kv[0][2], MODELS.index(kv[0][0]), kv[0][1])):
            rows.append(
                (
                    peer,
                    model,
                    n,
                    f"{r['objective_rel_diff']:+.1e}",
                    f"{r['equilibrium_residual']:.0e}",
                    f"{r['model_violation']:.0e}",
                    r["status"],
                    f"{r['iterations']:.0f}",
                )
            )
        return table(
            ["peer", "model", "n", "objective rel. diff", "equilibrium res.", "model viol.", "status", "iterations"],
            rows,
        )

    def write(self):
        if not self.t:
            sys.exit(f"no criterion estimates under {CRITERION}: run scripts/bench first")
        examples, capi, traj, scaling = self.examples(), self.capi(), self.trajectory(), self.scaling()
        newest = max(
            os.path.getmtime(p) for p in glob.glob(os.path.join(CRITERION, "**", "new", "estimates.json"), recursive=True)
        )
        parts = [
            "# graspforce benchmarks",
            "",
            "Written by `scripts/bench` (`scripts/bench_results.py`) from criterion's median point estimates "
            f"(newest estimate {time.strftime('%Y-%m-%d %H:%M', time.localtime(newest))}). "
            "All solves are cold unless marked warm: graspforce's solver is built once and each measured call is "
            "`reset_warm_start` + `set_wrench` + `solve`; peers are measured through setup + solve (as a user calls "
            "them: Clarabel `DefaultSolver::new` + `solve`, OSQP `Problem::new` + `solve`, CSC matrices assembled "
            "beforehand) and through the solve phase alone (wrench updated in place, then `solve`). "
            "Speed-up = peer time / graspforce time. Peers' accuracy is measured by graspforce's `evaluate` on the "
            "peer's forces against the same grasp, wrench and friction model.",
            "",
            "## Machine",
            "",
            table(["", ""], machine()),
            "",
            "## Targets (issue \"Real-time speed, measured against general solvers\")",
            "",
            table(["target", "measured", "required", "status", "note"], self.targets),
            "",
            "## Report Examples 1 and 2",
            "",
            examples,
            "## C ABI overhead (Example 1 and 2, exact, cold)",
            "",
            capi,
            "",
            "## Example 3 trajectory (100 steps, exact method = outer pyramid m=12)",
            "",
            "Criterion median per step: one criterion iteration is the next step of the trajectory. "
            "Per-step medians: each of the 100 steps timed on its own over many laps (side file).",
            "",
            traj,
            "",
            "## Scaling: random grasps (fixed seed), n contacts, m pyramid faces",
            "",
            scaling,
            "![time vs n](scaling.svg)",
            "",
            "## Peers' accuracy on the scaling problems",
            "",
            self.accuracy(),
            "",
        ]
        with open(RESULTS, "w") as f:
            f.write("\n".join(parts))
        print(f"wrote {RESULTS}")
        plot(self)


# ----------------------------------------------------------------------------------------------
# Plot: time vs n per solver, log-log
# ----------------------------------------------------------------------------------------------

# label, benchmark id prefix, colour, dashed (the solve phase alone)
SERIES = [
    ("graspforce exact m=4", "scaling/gf_m4", "#1f77b4", False),
    ("graspforce exact m=64", "scaling/gf_m64", "#0b3d91", False),
    ("graspforce exact cone", "scaling/gf_cone", "#17becf", False),
    ("Clarabel QP m=64", "scaling_peers/clarabel_qp_m64", "#d62728", False),
    ("Clarabel QP m=64, solve phase", "scaling_peers/clarabel_qp_solve_m64", "#d62728", True),
    ("Clarabel SOCP", "scaling_peers/clarabel_socp_cone", "#ff7f0e", False),
    ("OSQP QP m=64", "scaling_peers/osqp_qp_m64", "#2ca02c", False),
    ("OSQP QP m=64, solve phase", "scaling_peers/osqp_qp_solve_m64", "#2ca02c", True),
]


def series_points(rep):
    out = []
    for label, prefix, color, dashed in SERIES:
        pts = [(n, rep.get(f"{prefix}/{n}")) for n in CONTACTS]
        pts = [(n, t / 1e3) for n, t in pts if t]
        if pts:
            out.append((label, pts, color, dashed))
    return out


def plot(rep, path=SVG):
    """Time against n, log-log, one line per series, as SVG at `path` (nothing without data)."""
    data = series_points(rep)
    if not data:
        return
    try:
        import matplotlib
    except ImportError:
        sys.exit("bench_results.py: the plot needs matplotlib (scripts/bench installs it in a virtual environment)")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    # Reproducible SVG: fixed element ids and no date, so the same results give the same file.
    matplotlib.rcParams["svg.hashsalt"] = "graspforce-bench"
    fig, ax = plt.subplots(figsize=(8, 5))
    for label, pts, color, dashed in data:
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker="o", color=color, label=label,
                  linestyle="--" if dashed else "-")
    ax.set_xlabel("contacts n")
    ax.set_ylabel("median time per cold solve (µs)")
    ax.set_xticks(CONTACTS, [str(n) for n in CONTACTS])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.savefig(path, metadata={"Date": None}, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


if __name__ == "__main__":
    Report().write()
