"""The run manifest of y6sim: which controllers exist, their names, and the paper's numbers.

`y6sim run`, `compare` and `sweep` write `manifest.json` into their --out folder. It lists every
registered controller in registry order (name, display_name, summary, level, rate,
flies_reference), the batch that wrote it, the sweep (or null) and, under "paper", the whole of
scenarios/paper/paper_tables.yaml (tables[], sweeps[], max_deviation). scripts/plot.py and
scripts/report.py take every controller name, display name and paper number from it: the
scripts name no controller of their own, so a controller added to the registry appears in every
figure and table without a change here.

Colours are assigned from one fixed palette by the controller's index in registry order, so a
new controller never changes the colour of another. Needs only the standard library. Run as a
script, it prints the paper's sweeps for scripts/run_paper.sh (see main).
"""

import json
import os
import sys

FILENAME = "manifest.json"

# Matplotlib's tab10, reordered so that the first three registry entries keep the colours the
# figures have always given them (red, blue, green).
PALETTE = ("#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#17becf", "#bcbd22", "#7f7f7f")
# Past the palette's length colours repeat with the next line style.
LINESTYLES = ("-", "--", "-.", ":")


class ManifestError(Exception):
    """A missing or malformed manifest; the message names the file and what is wrong."""


class Manifest:
    """One manifest.json: the controller registry and the paper's numbers."""

    def __init__(self, path, data):
        self.path = path
        self.data = data
        controllers = data.get("controllers")
        if not isinstance(controllers, list) or not controllers:
            raise ManifestError(f"{path}: controllers: expected a non-empty list, "
                                f"got {controllers!r}")
        self.controllers = []  # registry order
        self.info = {}
        for i, c in enumerate(controllers):
            if not isinstance(c, dict) or not isinstance(c.get("name"), str):
                raise ManifestError(f"{path}: controllers[{i}]: expected an object with a "
                                    f"name, got {c!r}")
            self.controllers.append(c["name"])
            self.info[c["name"]] = c
        paper = data.get("paper")
        if not isinstance(paper, dict):
            raise ManifestError(f"{path}: paper: expected an object (the paper's tables), "
                                f"got {paper!r}")
        self.paper = paper
        self.batch = data.get("batch") or {}
        self.sweep = data.get("sweep")

    def knows(self, name):
        return name in self.info

    def index(self, name):
        return self.controllers.index(name)

    def display(self, name):
        """The controller's display name (e.g. "PID_FCU"); the name itself if it has none."""
        return self.info[name].get("display_name") or name

    def label(self, name):
        """Display name with the registry name, for legends: "PID_FCU (pid_fcu)"."""
        shown = self.display(name)
        return shown if shown == name else f"{shown} ({name})"

    def colour(self, name):
        return PALETTE[self.index(name) % len(PALETTE)]

    def linestyle(self, name):
        return LINESTYLES[(self.index(name) // len(PALETTE)) % len(LINESTYLES)]

    def ordered(self, names):
        """names in registry order; names the registry does not know are dropped."""
        present = set(names)
        return [c for c in self.controllers if c in present]

    def unknown(self, names):
        return sorted(set(names) - set(self.controllers))

    # The paper's numbers (scenarios/paper/paper_tables.yaml as JSON).

    @property
    def tables(self):
        return self.paper.get("tables", [])

    @property
    def paper_scenarios(self):
        """The scenarios of the paper's tables (paper.tables[].scenario): only figures of these
        carry the paper's figure numbers and words."""
        return {t.get("scenario") for t in self.tables if isinstance(t, dict)} - {None}

    @property
    def sweeps(self):
        return self.paper.get("sweeps", [])

    @property
    def max_deviation(self):
        return self.paper.get("max_deviation") or {}

    @property
    def claims(self):
        """The paper's central claims (paper.claims[]: id, kind, text and the kind's keys)."""
        return self.paper.get("claims") or []

    def table(self, table_id):
        """The paper table of that id, or None."""
        for t in self.tables:
            if t.get("id") == table_id:
                return t
        return None

    def paper_sweep(self, key):
        """The paper's sweep of the swept key (e.g. ann_pd.ann.hidden_neurons), or None."""
        for s in self.sweeps:
            if s.get("key") == key:
                return s
        return None


def load(path):
    """The manifest at path; ManifestError when it is missing or not a y6sim manifest."""
    if not os.path.isfile(path):
        raise ManifestError(f"{path}: not found (y6sim run, compare and sweep write "
                            f"{FILENAME} into their --out folder)")
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        raise ManifestError(f"{path}: not readable as JSON: {e}") from None
    if not isinstance(data, dict):
        raise ManifestError(f"{path}: expected a JSON object, got {type(data).__name__}")
    return Manifest(path, data)


def find(folders):
    """The manifest of the first folder in folders that has one; ManifestError naming every
    folder looked in when none has."""
    tried = []
    for folder in folders:
        path = os.path.join(folder, FILENAME)
        if os.path.isfile(path):
            return load(path)
        tried.append(path)
    raise ManifestError("no " + FILENAME + " found (looked for " + ", ".join(tried) + "); "
                        "the scripts read the controllers and the paper's numbers from the "
                        "manifest that y6sim run, compare and sweep write into their --out folder")


def main(argv):
    """`manifest.py sweeps MANIFEST`: one line per paper sweep, "scenario key controller
    v1,v2,...", for scripts/run_paper.sh."""
    if len(argv) != 3 or argv[1] != "sweeps":
        print("usage: manifest.py sweeps MANIFEST", file=sys.stderr)
        return 2
    try:
        mf = load(argv[2])
    except ManifestError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    for s in mf.sweeps:
        values = ",".join(str(r["value"]) for r in s.get("rows", []))
        print(s["scenario"], s["key"], s["controller"], values)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
