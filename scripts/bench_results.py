#!/usr/bin/env python3
"""Writes benches/RESULTS.md and benches/scaling.svg from the last benchmark run.

Reads criterion's median point estimates (target/criterion/**/new/{benchmark,estimates}.json)
and the side files of the bench programs (target/graspforce-bench/*.json: iteration counts,
Example 3 per-step timings, the peers' accuracy, DAQP's figures from scripts/bench_daqp.py). The tables need the Python standard library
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
# benches/scaling.rs's pyramid_dual group: cold solves against m at n = 5 and n = 8.
MANY_FACES = [4, 8, 16, 32, 64, 128, 256, 512, 1024]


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
        self.scaling_gf = {(r["model"], int(r["n"]), r.get("method", "exact")): r for r in side("scaling_graspforce")}
        self.scaling_acc = {(r["model"], int(r["n"]), r["peer"]): r for r in side("scaling_accuracy")}
        self.daqp_runs = {r["case"]: r for r in side("daqp")}
        self.moving = {r["case"]: r for r in side("moving_contacts")}
        self.targets = []
        # The targets of issue 15 ("Pyramids at the cost of the cone"), in their own table.
        self.targets15 = []

    def get(self, key):
        return self.t.get(key)

    def target(self, what, measured, required, ok, note="", into=None):
        status = "—" if ok is None else ("met" if ok else "**missed**")
        (self.targets if into is None else into).append((what, measured, required, status, note))

    def step_ratio(self, what, num, den, required, ok, note=""):
        """A target on the ratio of two trajectory cases' median steps; returns the ratio."""
        s = num["step_ns_median"] / den["step_ns_median"]
        measured = f"{s:.3g}x ({fmt_time(num['step_ns_median'])} vs {fmt_time(den['step_ns_median'])})"
        self.target(what, measured, required, ok(s), note)
        return s

    def speedup_target(self, what, gf_key, peer_key, factor, into=None):
        gf, peer = self.get(gf_key), self.get(peer_key)
        s = ratio(peer, gf)
        measured = f"{fmt_ratio(s)}x ({fmt_time(gf)} vs {fmt_time(peer)})" if s else "not measured"
        note = "" if s is None or s >= factor else f"short by a factor {factor / s:.3g}"
        self.target(what, measured, f">= {factor}x", None if s is None else s >= factor, note, into)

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
                "below 5 contacts the default runs the active set itself (the fixed rule)",
            )
        cw, cc = self.get("trajectory_ex3/exact_warm"), self.get("trajectory_ex3/exact_cold")
        extra = f"\n\nCriterion's per-step estimate, exact: cold / warm = {fmt_ratio(ratio(cc, cw))}."
        return text + extra

    def moving_contacts(self):
        rows = []
        for model in ("pyramid", "cone"):
            for mode in ("fixed", "moving"):
                r = self.moving.get(f"{model}_{mode}", {})
                rows.append(
                    (
                        model,
                        mode,
                        fmt_time(self.get(f"moving_contacts/{model}_{mode}")),
                        fmt_time(r.get("tick_ns_p50")),
                        fmt_time(r.get("tick_ns_p99")),
                        fmt_num(r.get("iterations_mean"), ".2f"),
                    )
                )
            fixed, moving = self.moving.get(f"{model}_fixed"), self.moving.get(f"{model}_moving")
            for q, factor in (("p50", 2), ("p99", 3)):
                key = f"tick_ns_{q}"
                if fixed and moving:
                    x = moving[key] / fixed[key]
                    measured = f"{x:.3g}x ({fmt_time(moving[key])} vs {fmt_time(fixed[key])})"
                    note = "" if x <= factor else f"over by a factor {x / factor:.3g}"
                    self.target(f"moving contacts, {model}: tick {q} vs fixed contacts", measured, f"<= {factor}x", x <= factor, note, self.targets15)
                else:
                    self.target(f"moving contacts, {model}: tick {q}", "not measured", f"<= {factor}x", None, into=self.targets15)
        return table(
            ["model", "contacts", "criterion median per tick", "tick p50", "tick p99", "iterations per tick"],
            rows,
        )

    def scaling(self):
        out = []
        for method, prefix, models in (("exact", "gf", MODELS), ("active_set", "gf_active_set", MODELS[:-1])):
            rows = []
            for n in CONTACTS:
                cells = []
                for m in models:
                    r = self.scaling_gf.get((m, n, method), {})
                    cells.append(f"{fmt_time(self.get(f'scaling/{prefix}_{m}/{n}'))} ({fmt_num(r.get('iterations'), '.0f')})")
                rows.append([str(n)] + cells)
            out.append(f"graspforce, method {method}, cold solves, median (iterations in parentheses):\n")
            out.append(table(["n"] + models, rows))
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

    def estimate_time(self, full_id):
        """When criterion wrote `full_id`'s estimate (None if it has none)."""
        path = os.path.join(CRITERION, full_id, "new", "estimates.json")
        return os.path.getmtime(path) if os.path.exists(path) else None

    def daqp(self):
        """DAQP on the reduced problems of Examples 1 and 2 (scripts/bench_daqp.py's side file)
        beside graspforce's criterion medians, and graspforce's Python package in DAQP's process."""
        rows, speedups = [], []
        for case in ("ex1", "ex2"):
            r = self.daqp_runs.get(case, {})
            gf = self.get(f"report_{case}/gf_exact")
            solve = r.get("daqp_solve_ns")
            speedups.append((ratio(solve, gf), gf, solve))
            changes = self.report_gf.get((case, "gf_exact"), {}).get("iterations")
            rows.append(
                (
                    f"Example {case[-1]}",
                    f"{fmt_time(solve)} ({fmt_num(r.get('daqp_iterations'), '.0f')})",
                    fmt_time(r.get("daqp_setup_ns")),
                    f"{fmt_time(gf)} ({fmt_num(changes, '.0f')})",
                    fmt_ratio(ratio(solve, gf)),
                    fmt_time(r.get("daqp_call_ns")),
                    fmt_time(r.get("gf_python_ns")),
                    fmt_ratio(ratio(r.get("daqp_call_ns"), r.get("gf_python_ns"))),
                    f"{fmt_num(r.get('norm_diff_optimum'), '+.1e')} / {fmt_num(r.get('forces_max_diff'), '.1e')}",
                )
            )
        measured = all(s is not None for s, _, _ in speedups)
        worst = min(s for s, _, _ in speedups) if measured else None
        self.target(
            "Ex. 1/2, exact vs DAQP (solve phase)",
            " / ".join(f"{fmt_ratio(s)}x ({fmt_time(g)} vs {fmt_time(d)})" for s, g, d in speedups) if measured else "not measured",
            ">= 2x",
            None if worst is None else worst >= 2,
            "" if worst is None or worst >= 2 else f"short by a factor {2 / worst:.3g}",
            into=self.targets15,
        )
        text = table(
            [
                "case",
                "DAQP solve phase (iterations)",
                "DAQP setup",
                "graspforce exact, criterion (changes)",
                "speed-up",
                "`daqp.solve` call",
                "graspforce through Python",
                "speed-up, same process",
                "DAQP's `‖f‖` − optimum / forces − graspforce's",
            ],
            rows,
        )
        run = self.daqp_runs.get("ex1")
        if not run:
            return text
        criterion = self.estimate_time("report_ex1/gf_exact")
        when = "no criterion estimate" if criterion is None else time.strftime("%Y-%m-%d %H:%M", time.localtime(criterion))
        return text + (
            f"\n\nDAQP {run['daqp_version']}, graspforce {run['graspforce_version']}; {run['calls']} calls of each per "
            f"case, in alternating rounds, at load average {run['load_average']:.2f} "
            f"({time.strftime('%Y-%m-%d %H:%M', time.localtime(run['timed_at']))}; graspforce's criterion estimate: {when})."
        )

    def m_independence(self):
        """The pyramid_dual group against m: each time with its ratio to m = 8, same method and n."""
        rows = []
        for m in MANY_FACES:
            cells = [str(m)]
            for n in (5, 8):
                for method in ("exact", "active_set"):
                    t = self.get(f"pyramid_dual/n{n}_m{m}/{method}")
                    cells.append(f"{fmt_time(t)} ({fmt_ratio(ratio(t, self.get(f'pyramid_dual/n{n}_m8/{method}')))}x)")
            rows.append(cells)
        t256, t8 = self.get("pyramid_dual/n5_m256/exact"), self.get("pyramid_dual/n5_m8/exact")
        r = ratio(t256, t8)
        self.target(
            "m-independence: n = 5, m = 256 vs m = 8 (default)",
            "not measured" if r is None else f"{fmt_ratio(r)}x ({fmt_time(t256)} vs {fmt_time(t8)})",
            "<= 1.3x",
            None if r is None else r <= 1.3,
            "" if r is None or r <= 1.3 else f"over by a factor {r / 1.3:.3g}",
            into=self.targets15,
        )
        return table(
            ["m", "n = 5, default (exact)", "n = 5, active set", "n = 8, default (exact)", "n = 8, active set"], rows
        )

    def dual_targets(self):
        """Issue 15's targets on the pyramid_dual group's large grasps."""
        self.speedup_target(
            "n = 20, m = 64: default vs the active set (method = 3)",
            "pyramid_dual/n20_m64/exact", "pyramid_dual/n20_m64/active_set", 20, self.targets15,
        )
        for m in (8, 16, 32):
            self.speedup_target(
                f"n = 100, m = {m}: default vs Clarabel QP (solve phase)",
                f"pyramid_dual/n100_m{m}/exact", f"pyramid_dual/n100_m{m}/clarabel_solve", 10, self.targets15,
            )

    def soft_models(self):
        """The pyramid_dual group's soft fingers and mixed grasps: the default (the dual Newton
        method from 5 contacts) against the active set alone, the elliptic model and Clarabel."""
        rows = []
        for kind in ("soft", "mixed"):
            for n in (8, 20):
                elliptic = self.get(f"pyramid_dual/{kind}_n{n}_elliptic/exact")
                for m in (8, 64):
                    case = f"pyramid_dual/{kind}_n{n}_m{m}"
                    exact, alone = self.get(f"{case}/exact"), self.get(f"{case}/active_set")
                    clarabel = self.get(f"{case}/clarabel_solve")
                    rows.append([
                        kind, str(n), str(m), fmt_time(exact), fmt_time(alone),
                        f"{fmt_ratio(ratio(alone, exact))}x", fmt_time(elliptic),
                        "" if clarabel is None else f"{fmt_time(clarabel)} ({fmt_ratio(ratio(clarabel, exact))}x)",
                    ])
        return table(
            ["contacts", "n", "m", "default (exact)", "active set", "active set / default", "elliptic model (exact)",
             "Clarabel QP, solve phase (/ default)"],
            rows,
        )

    def write(self):
        if not self.t:
            sys.exit(f"no criterion estimates under {CRITERION}: run scripts/bench first")
        examples, capi, traj, scaling = self.examples(), self.capi(), self.trajectory(), self.scaling()
        daqp, many, moving, soft = self.daqp(), self.m_independence(), self.moving_contacts(), self.soft_models()
        self.dual_targets()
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
            "## Targets (issue 15, \"Pyramids at the cost of the cone\")",
            "",
            table(["target", "measured", "required", "status", "note"], self.targets15),
            "",
            "## Report Examples 1 and 2",
            "",
            examples,
            "## C ABI overhead (Example 1 and 2, exact, cold)",
            "",
            capi,
            "",
            "## DAQP on the report's Examples 1 and 2 (the reduced problem, cold)",
            "",
            "`scripts/bench_daqp.py`: DAQP (PyPI `daqp`, `daqp.solve`, a new workspace each call) on the reduced "
            "problem `min ‖h‖²` s.t. `R h + b <= 0` (outer pyramid, m = 12) built with numpy, untimed. DAQP's solve "
            "phase is its own `solve_time` (info of each call); the `daqp.solve` call and graspforce through its "
            "Python package (`reset_warm_start` + `set_wrench` + `solve`) are timed with `time.perf_counter_ns` in the "
            "same process. Medians; counts in parentheses: DAQP's iterations, graspforce's active-set changes.",
            "",
            daqp,
            "",
            "## Example 3 trajectory (100 steps, exact method = outer pyramid m=12)",
            "",
            "Criterion median per step: one criterion iteration is the next step of the trajectory. "
            "Per-step medians: each of the 100 steps timed on its own over many laps (side file).",
            "",
            traj,
            "",
            "## A control loop whose contacts move (benches/moving_contacts.rs)",
            "",
            "Four fingertips on a box the hand turns back and forth (0.6 rad, 1 s period, 1 kHz ticks), each "
            "sliding about 5 mm on its face, the weight and a small inertial wrench, minimum normal force 0.5 N, "
            "mu = 0.8; outer pyramid (m = 12) and exact cone, default method, warm-started tick to tick. A tick: "
            "`set_contacts` (moving only) + `set_wrench` + `solve` + reading the forces. p50 and p99 over every "
            "tick of many laps of the 2000-tick scene, each tick timed on its own, the four cases' laps "
            "alternating.",
            "",
            moving,
            "",
            "## Scaling: random grasps (fixed seed), n contacts, m pyramid faces",
            "",
            scaling,
            "![time vs n](scaling.svg)",
            "",
            "## m-independence: cold solves against m (pyramid_dual group)",
            "",
            "Seeded random grasps of n = 5 and n = 8 contacts (one grasp per n), outer pyramid, m = 4 to 1024 faces; "
            "in parentheses the ratio to m = 8 for the same n and method. From 5 contacts the default runs the "
            "pyramids' dual Newton method (docs/design.md §6).",
            "",
            many,
            "",
            "## Soft fingers and mixed contacts on the pyramids (pyramid_dual group)",
            "",
            "Seeded random grasps of n = 8 and n = 20 contacts: all soft fingers (torsion 0.05), or soft, hard and "
            "frictionless contacts in turn; outer pyramid of m faces (a soft finger's pyramid of m = 8 has 26 faces, "
            "of m = 64 1026), cold solves. From 5 contacts the default runs the dual Newton method, each soft "
            "finger's set projected row by row (docs/design.md §6); the same grasps on the elliptic model for scale, "
            "and Clarabel's QP (solve phase) for the soft fingers at m = 8.",
            "",
            soft,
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
    ("graspforce active set m=64", "scaling/gf_active_set_m64", "#9467bd", False),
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
