#!/usr/bin/python3
"""The final-hover section of REPORT.md (issue 26, "the limit cycle"), from the folder that
`y6sim compare scenarios/hover/*.yaml --out <results>/hover` writes.

One function, `hover_section(results_dir, claim=None) -> list of Markdown lines`. It reads, under
<results>/hover/:
  manifest.json   the batch's scenarios and controllers (order, display names, metric definitions)
  summary.csv     mean and 95 % t-interval over the completed seeds of every metric per segment
                  (the project's one interval: docs/outputs.md), and the rows of segment
                  `final_internals`: each controller's internal signals at the end of the run
  runs/<scenario>/*.json   the trajectory's segments (the final hover: the trajectory's last
                  segments, two by default, in scenarios/hover/ the paper's hover_end and its
                  continuation) and the runs' final_internals (the signals listed)
  scenarios/<scenario>.yaml   each scenario's `description:` (what the variant changes)
and writes a table per scenario of the final hover's mean_speed, ptp_x/y/z and period
(docs/metrics.md, "The motion of a hover") and of the learning rates at the end, the mechanism in
one paragraph (docs/ann.md, "The limit cycle in the final hover") and, from the numbers, which
variant removes the motion. No number, controller or scenario name is written here: the base is
the scenario that flies the most controllers, the variants the others; a controller whose mean
speed in the base is above every other controller's interval is the one that keeps moving.

`claim` (optional): the paper's claim about the final hover, as report.py has it from its data;
shown first when given. Without <results>/hover/ the section is empty ([]).
Standard library only.
"""

import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import manifest as manifest_mod  # noqa: E402

# The metrics of a hover (docs/metrics.md), in table order, and the prefix of the learning-rate
# signals among a controller's internals (the law's alpha per axis, docs/ann.md).
HOVER_METRICS = ["mean_speed", "ptp_x", "ptp_y", "ptp_z", "period"]
RATE_PREFIX = "alpha_"
INTERNALS_SEGMENT = "final_internals"  # summary.csv's segment of the final internals


def _num(text):
    try:
        x = float(text)
    except (TypeError, ValueError):
        return math.nan
    return x


def fmt(x):
    if x is None or not math.isfinite(x):
        return "n/a"
    return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"


def cell(stat, none="n/a"):
    """'mean [lo, hi] (n = k)' with the n only when it is not every completed run; `none` when
    no completed run has a value."""
    if stat is None:
        return "n/a"
    if stat["n"] == 0:
        return none if stat["completed"] else "n/a"
    text = fmt(stat["mean"])
    if stat["n"] > 1:
        text += f" [{fmt(stat['lo'])}, {fmt(stat['hi'])}]"
    if stat["n"] < stat["completed"]:
        text += f" (n = {stat['n']})"
    return text


def read_summary(path):
    """{(scenario, controller, segment, metric): {n, mean, lo, hi, runs, completed}}."""
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            out[(row["scenario"], row["controller"], row["segment"], row["metric"])] = {
                "n": int(row["n"]), "mean": _num(row["mean"]), "lo": _num(row["ci95_lo"]),
                "hi": _num(row["ci95_hi"]), "runs": int(row["runs"]), "completed": int(row["completed"])}
    return out


def final_segments(runs_dir, scenario, count):
    """The last `count` trajectory segments of the scenario's runs ((name, t_start, t_end), in
    order) and the internal signals their run JSONs list."""
    folder = os.path.join(runs_dir, scenario)
    names = sorted(n for n in os.listdir(folder) if n.endswith(".json")) if os.path.isdir(folder) else []
    segments, signals = [], []
    for n in names:
        with open(os.path.join(folder, n)) as f:
            run = json.load(f)
        segs = run.get("trajectory_segments") or []
        if segs and not segments:
            segments = [(g["name"], g.get("t_start_s"), g.get("t_end_s")) for g in segs[-count:]]
        for s in run.get("final_internals") or {}:
            if s not in signals:
                signals.append(s)
    return segments, signals


def description(results, scenario):
    """The `description:` line of the resolved scenario compare wrote, or ""."""
    path = os.path.join(results, "scenarios", scenario + ".yaml")
    if not os.path.isfile(path):
        return ""
    with open(path) as f:
        for line in f:
            if line.startswith("description:"):
                return line.split(":", 1)[1].strip().strip("'\"")
    return ""


def separated_below(a, b):
    """a's interval lies wholly below b's (both with n >= 2)."""
    return a and b and a["n"] > 1 and b["n"] > 1 and a["hi"] < b["lo"]


def hover_section(results_dir, claim=None, heading="## The final hover: the ANN's limit cycle", final_segments_count=2):
    results = os.path.join(results_dir, "hover")
    summary_path = os.path.join(results, "summary.csv")
    if not os.path.isfile(summary_path):
        return []
    mf = manifest_mod.load(os.path.join(results, manifest_mod.FILENAME))
    stats = read_summary(summary_path)
    scenarios = list(mf.batch.get("scenarios") or [])
    ctrls = {s: mf.ordered({c for (sc, c, _, _) in stats if sc == s}) for s in scenarios}
    scenarios = [s for s in scenarios if ctrls[s]]
    if not scenarios:
        return []
    base = max(scenarios, key=lambda s: len(ctrls[s]))  # the first of the most controllers
    variants = [s for s in scenarios if s != base]
    runs_dir = os.path.join(results, "runs")
    segments, signals = final_segments(runs_dir, base, final_segments_count)
    if not segments:
        return []
    segment = segments[-1][0]  # the last: what the verdicts read
    rates = [s for s in signals if s.startswith(RATE_PREFIX)]
    units = {m.get("name"): m.get("unit", "") for m in mf.data.get("metrics", [])}
    defs = {m.get("name"): m.get("definition", "") for m in mf.data.get("metrics", [])}

    def stat(s, c, metric, seg=segment):
        return stats.get((s, c, seg, metric))

    out = [heading, ""]
    if claim:
        out += [f"The paper: {claim}", ""]
    spans = ", ".join(f"`{n}` ({fmt(a)}-{fmt(b)} s)" if a is not None and b is not None else f"`{n}`"
                      for n, a, b in segments)
    out += [f"Measured over the trajectory's last {'segments' if len(segments) > 1 else 'segment'}, {spans}, "
            f"from `{os.path.relpath(results, results_dir)}/` (`y6sim compare` of scenarios/hover/); the "
            f"reading below is that of the last, `{segment}`. Cells: mean [95 % t-interval] over the completed "
            "seeds (summary.csv); `period` counts only the seeds whose error swings through two cycles beyond "
            "the hysteresis band (its n when not all; \"none\" when no seed does). "
            + (f"period: {defs['period']}." if defs.get("period") else ""),
            f"Learning rates ({', '.join('`' + r + '`' for r in rates)}): the controller's internal signals at "
            "the end of the run (run JSONs' `final_internals`); under `time_base: per_update` the law "
            "integrates with dt_s per update, so the slope it applies is alpha times dt_s times the update "
            "rate (docs/ann.md, \"Time base\").", ""]
    header = "| scenario | segment | controller | runs | " + " | ".join(
        f"{m} ({units.get(m, '')})" for m in HOVER_METRICS) + "".join(f" | {r} at the end" for r in rates) + " |"
    out += [header, "|---|---|---|---|" + "---|" * (len(HOVER_METRICS) + len(rates))]
    for s in [base] + variants:
        for c in ctrls[s]:
            for seg, _, _ in segments:
                first = stat(s, c, HOVER_METRICS[0], seg)
                runs = f"{first['completed']}/{first['runs']}" if first else "-"
                cells = [cell(stat(s, c, m, seg), none="none" if m == "period" else "n/a") for m in HOVER_METRICS]
                # The internals are those of the end of the run: shown on the last segment's row.
                cells += [cell(stat(s, c, r, INTERNALS_SEGMENT)) if seg == segment else "" for r in rates]
                out.append(f"| `{s}` | {seg} | {mf.display(c)} | {runs} | " + " | ".join(cells) + " |")
    out.append("")
    for s in variants:
        d = description(results, s)
        if d:
            out.append(f"- `{s}`: {d}")
    if variants:
        out.append("")

    # Who keeps moving: a controller whose mean speed lies above every other controller's interval.
    speed = {c: stat(base, c, "mean_speed") for c in ctrls[base]}
    movers = [c for c in ctrls[base] if speed[c] and all(separated_below(speed[o], speed[c])
                                                          for o in ctrls[base] if o != c and speed[o])]
    others = [o for o in ctrls[base] if o not in movers and speed[o] and speed[o]["n"] > 0]
    reading = []
    for c in movers:
        slowest, fastest = (min(others, key=lambda o: speed[o]["mean"]), max(others, key=lambda o: speed[o]["mean"])) \
            if others else (None, None)
        line = (f"In `{base}`, {mf.display(c)} keeps moving in the final hover: mean speed {cell(speed[c])} m/s"
                + (f", against {fmt(speed[slowest]['mean'])}-{fmt(speed[fastest]['mean'])} m/s for the others"
                   if others else "")
                + ".")
        swing = max(("ptp_x", "ptp_y", "ptp_z"), key=lambda m: (stat(base, c, m) or {"mean": -1})["mean"])
        per = stat(base, c, "period")
        line += (f" Its largest swing is {swing} {cell(stat(base, c, swing))} m"
                 + (f", with a period of {cell(per)} s in {per['n']} of {per['completed']} seeds" if per and per["n"]
                    else ", with no period measured") + ".")
        if rates:
            line += " At the end its learning rates are " + ", ".join(
                f"{r} {cell(stat(base, c, r, INTERNALS_SEGMENT))}" for r in rates) + "."
        reading.append(line)
        # What each variant of this controller does to the motion.
        ceiling = max((speed[o]["hi"] for o in others if speed[o]["n"] > 1), default=math.nan)
        removed, reduced, kept = [], [], []
        for s in variants:
            if c not in ctrls[s]:
                continue
            v = stat(s, c, "mean_speed")
            if not v or v["n"] == 0:
                continue
            text = f"`{s}` ({cell(v)} m/s)"
            if v["n"] > 1 and math.isfinite(ceiling) and v["hi"] <= ceiling:
                removed.append(text)
            elif separated_below(v, speed[c]):
                reduced.append(text)
            else:
                kept.append(text)
        if removed:
            reading.append(f"Removes the motion (mean speed interval within the other controllers' intervals in "
                           f"`{base}`): " + ", ".join(removed) + ".")
        if reduced:
            reading.append("Reduces it (interval below the base's, above the other controllers'): "
                           + ", ".join(reduced) + ".")
        if kept:
            reading.append("Does not reduce it (interval not below the base's): " + ", ".join(kept) + ".")
    if not movers:
        reading.append(f"In `{base}` no controller's final-hover mean speed is separated above all the others' "
                       "intervals: no controller keeps moving more than the rest.")
    out += reading + [""]
    out += ["**The mechanism** (docs/ann.md, \"The law as implemented\" and \"The limit cycle in the final "
            "hover\"). With the default hidden weights the ANN's output moves as du_ANN/dt = -alpha "
            "sign(u_PD): a relay integrator of slope alpha closed around the PD, the attitude loop and the "
            "vehicle, which settles into a limit cycle of amplitude about alpha T / 2 in u_ANN (T its period) "
            "instead of at rest. The learning rate follows d alpha/dt = gamma (k |u_PD| - nu alpha): with the "
            "paper's nu = 0 it can only grow, and it grows whenever |u_PD| > 0, which GPS noise, turbulence and "
            "the cycle itself keep true in a hover, so the slope of the relay, and with it the cycle, is "
            "what the whole flight has accumulated and never decays. The variants change that one law: no "
            "learning while the mapping saturates (`freeze_on_saturation`), none while |e| is inside a dead "
            "zone (`dead_zone_m`), a leakage nu > 0 that lets alpha decay toward |u_PD| / nu, or the authors' "
            "fixed step per update (`time_base: per_update`), whose effective rates are those of the continuous "
            "law times dt_s times the update rate (docs/ann.md, \"Time base\").", ""]
    return out


def main(argv):
    results = argv[1] if len(argv) > 1 else "results"
    print("\n".join(hover_section(results)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
