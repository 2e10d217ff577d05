"""y6sim from Python: flights in-process, a step API with Gymnasium's shape, vectorised environments.

docs/python.md describes the module; in short:

    import y6sim
    sc = y6sim.load("scenarios/circle.yaml", set={"integrator.method": "rk4"})
    r = y6sim.run(sc, controller="ann_pd", seed=1)       # r.metrics["whole"]["rmse"], r.series["p_x"]
    table = y6sim.compare(sc, controllers=["pid_pos", "ann_pd"], seeds=range(1, 11), jobs=2)
    sim = y6sim.Sim(sc, seed=1, action="acceleration")   # obs, info = sim.reset(); sim.step(a)
    vec = y6sim.VecSim(sc, 64, seed=1, action="acceleration", control_hz=250)

Flights run the library's code (the CLI's `run` and `compare` paths, the same closed loop) with
the GIL released.
"""
import json as _json

from ._core import ConfigError, ControllerInput, Scenario, Sim, VecSim, observation_names, build_id, __version__
from . import _core

__all__ = ["ConfigError", "ControllerInput", "Scenario", "Sim", "VecSim", "Result", "load", "run", "compare",
           "observation_names", "build_id", "__version__"]


def _yaml_value(v):
    """A Python value as the YAML text of a `--set KEY=VALUE` override."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml_value(x) for x in v) + "]"
    return str(v)


def load(path, set=None, include=None):
    """Loads and validates a scenario as `y6sim run` does (`set`: {key.path: value}, the CLI's
    --set; `include`: files merged as --include). Raises ConfigError with file:line:col."""
    sets = [(k, _yaml_value(v)) for k, v in (set or {}).items()]
    return _core._load(str(path), sets, [str(p) for p in (include or [])])


class Result:
    """One flight: status, message, metrics ({segment: {metric: value}}), final_internals (the
    controller's internal signals at the end, {name: value}; empty without), json (the metrics JSON
    `y6sim run` writes, byte for byte), and the time series: `array` (rows x columns, one copy of
    the C++ rows), `columns`, and `series` ({column: view into array})."""

    def __init__(self, d):
        self.json = d["json"]
        self.status = d["status"]
        self.message = d["message"]
        self.end_time_s = d["end_time_s"]
        self.metrics = d["metrics"]
        self.final_internals = d["final_internals"]
        self.controller_ms_per_update = d["controller_ms_per_update"]
        self.wall_s = d["wall_s"]
        self.columns = d.get("columns", [])
        self.array = d.get("series")
        self.series = {c: self.array[:, i] for i, c in enumerate(self.columns)} if self.array is not None else {}

    @property
    def record(self):
        """The metrics JSON parsed."""
        return _json.loads(self.json)

    def __repr__(self):
        return "<y6sim.Result %s at t = %.2f s>" % (self.status, self.end_time_s)


def _scenario(s):
    return s if isinstance(s, Scenario) else load(s)


def run(scenario, controller=None, seed=None, series=True):
    """Flies one scenario (a Scenario or a path) with one controller: a name of the scenario's
    set (default: its first) or an in-process Python controller object (docs/python.md)."""
    return Result(_core._run(_scenario(scenario), controller, seed, series))


def compare(scenarios, controllers=None, seeds=None, jobs=0, frame=None):
    """The CLI's batch in-process: every scenario x controller x seed on `jobs` C++ threads (0:
    all cores), the GIL released. Returns one row per run and segment (scenario, controller,
    seed, status, segment and every reported metric): a pandas DataFrame when pandas is
    importable (and `frame` is not False), else a list of dicts."""
    if isinstance(scenarios, (Scenario, str)) or hasattr(scenarios, "__fspath__"):
        scenarios = [scenarios]
    scs = [_scenario(s) for s in scenarios]
    if isinstance(controllers, str) or (controllers is not None and not isinstance(controllers, (list, tuple))):
        controllers = [controllers]
    records = [_json.loads(j) for j in _core._compare(scs, list(controllers or []), list(seeds or []), int(jobs))]
    rows = []
    for r in records:
        for seg in r["segments"]:
            row = {"scenario": r["scenario"], "controller": r["controller"], "seed": r["seed"], "status": r["status"]}
            row.update({k: (float("nan") if v is None else v) for k, v in seg.items()})
            rows.append(row)
    if frame is not False:
        try:
            import pandas
            return pandas.DataFrame(rows)
        except ImportError:
            pass
    return rows
