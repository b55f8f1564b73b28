"""A campaign file (TOML) and its plan: one exact rtigen-sim command per run.

The file (schema: runtime/campaign/README.md):

  [campaign]
  name = "icy"                        # default: the file's name
  scenario = "../scenarios/icy_obstacles.toml"   # relative to the campaign file
  runs = 1000                         # random design; grid: a multiple of the grid size
  design = "random"                   # or "grid"
  seed = 1                            # the sampler's seed
  options = ["--no-timing"]           # rtigen-sim options for every run
  set = { "noise.dropout" = 0.05 }    # fixed overrides for every run

  [[vary]]                            # one entry per varied parameter
  name = "mu_before"
  key = "param_profile[0].value[0]"   # a --set KEY, or "seed" / "samples" (options)
  uniform = [0.2, 0.4]                # or normal = [mean, sd], integers = [lo, hi],
                                      # sequence = first (first + run index), values = [...],
                                      # linspace = [from, to, count]; or relative to the
                                      # base scenario's value: scale = [lo, hi], shift = [lo, hi]
  digits = 3                          # decimals kept (default 4)
  # instead of key: keys = [...] (one draw for each, scale / shift each from its base), or
  # set = { "obstacle[1].from" = "{x}", "obstacle[1].to" = "{x + 6}" } (x: the draw)

In a grid design, `values` and `linspace` entries are the grid's axes (every point runs
runs / points times), the others are drawn per run; in a random design every entry is
drawn per run (`values`, `linspace`: a random choice among them).
"""
import ast
import itertools
import json
import operator
import os
import random
import re
import shlex

try:
    import tomllib  # Python >= 3.11
except ImportError:  # pragma: no cover
    raise SystemExit("rtigen-campaign: needs Python 3.11 or newer (tomllib)")

OPTION_KEYS = {"seed": "--seed", "samples": "--samples"}
DRAWS = ("uniform", "normal", "integers", "sequence", "values", "linspace", "scale", "shift")


class CampaignError(Exception):
    pass


def load_toml(path):
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except OSError as e:
        raise CampaignError("%s: %s" % (path, e.strerror))
    except tomllib.TOMLDecodeError as e:
        raise CampaignError("%s: %s" % (path, e))


def lookup(table, key):
    """The value at a --set KEY ("obstacle[1].width") in a parsed scenario, or None."""
    node = table
    for part in key.split("."):
        m = re.fullmatch(r"([^\[\]]+)((?:\[\d+\])*)", part)
        if not m or not isinstance(node, dict) or m.group(1) not in node:
            return None
        node = node[m.group(1)]
        for i in re.findall(r"\[(\d+)\]", m.group(2)):
            if not isinstance(node, list) or int(i) >= len(node):
                return None
            node = node[int(i)]
    return node


_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
        ast.Div: operator.truediv, ast.Pow: operator.pow, ast.USub: operator.neg,
        ast.UAdd: operator.pos}


def evaluate(expr, x, where):
    """Arithmetic on x and numbers (a template field), nothing else."""
    def ev(n):
        if isinstance(n, ast.Expression):
            return ev(n.body)
        if isinstance(n, ast.Constant) and isinstance(n.value, (int, float)):
            return n.value
        if isinstance(n, ast.Name) and n.id == "x":
            return x
        if isinstance(n, ast.BinOp) and type(n.op) in _OPS:
            return _OPS[type(n.op)](ev(n.left), ev(n.right))
        if isinstance(n, ast.UnaryOp) and type(n.op) in _OPS:
            return _OPS[type(n.op)](ev(n.operand))
        raise CampaignError("%s: '%s': only numbers, x and + - * / ** allowed" % (where, expr))
    try:
        return ev(ast.parse(expr, mode="eval"))
    except SyntaxError:
        raise CampaignError("%s: '%s' is not an expression" % (where, expr))


def fmt(v, digits):
    """The value as a --set / option argument (exactly what the run gets)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        r = round(v, digits)
        return repr(int(r)) + ".0" if r == int(r) and abs(r) < 1e15 else repr(r)
    if isinstance(v, str):
        return json.dumps(v)
    raise CampaignError("cannot write %r as a scenario value" % (v,))


class Vary:
    """One [[vary]] entry: how to draw x, and the assignments it makes."""

    def __init__(self, entry, index, base):
        where = "[[vary]] %d" % index
        self.name = entry.get("name", "vary%d" % index)
        where = "[[vary]] '%s'" % self.name
        kinds = [k for k in DRAWS if k in entry]
        if len(kinds) != 1:
            raise CampaignError("%s: needs exactly one of %s" % (where, ", ".join(DRAWS)))
        self.kind, self.arg = kinds[0], entry[kinds[0]]
        self.digits = entry.get("digits", 4)
        targets = [k for k in ("key", "keys", "set") if k in entry]
        if len(targets) != 1:
            raise CampaignError("%s: needs exactly one of key, keys, set" % where)
        unknown = set(entry) - set(DRAWS) - {"name", "digits", "key", "keys", "set"}
        if unknown:
            raise CampaignError("%s: unknown key(s) %s" % (where, ", ".join(sorted(unknown))))
        self.keys = [entry["key"]] if "key" in entry else entry.get("keys", [])
        self.templates = entry.get("set", {})
        for k in self.keys:
            if k not in OPTION_KEYS and lookup(base, k) is None and self.kind in ("scale", "shift"):
                raise CampaignError("%s: %s: the base scenario has no value to %s" % (where, k, self.kind))
        self.base = {k: lookup(base, k) for k in self.keys}
        self._check(where)
        self.where = where

    def _check(self, where):
        a = self.arg
        pair = isinstance(a, list) and len(a) == 2 and all(isinstance(v, (int, float)) for v in a)
        if self.kind in ("uniform", "scale", "shift", "integers") and not (pair and a[0] <= a[1]):
            raise CampaignError("%s: %s = [lo, hi] with lo <= hi" % (where, self.kind))
        if self.kind == "normal" and not (pair and a[1] >= 0):
            raise CampaignError("%s: normal = [mean, sd] with sd >= 0" % where)
        if self.kind == "sequence" and not isinstance(a, int):
            raise CampaignError("%s: sequence = FIRST (an integer)" % where)
        if self.kind == "values" and not (isinstance(a, list) and a):
            raise CampaignError("%s: values = [...] (not empty)" % where)
        if self.kind == "linspace" and not (isinstance(a, list) and len(a) == 3 and int(a[2]) >= 1):
            raise CampaignError("%s: linspace = [from, to, count]" % where)

    def axis(self):
        """The grid axis (values, linspace), or None."""
        if self.kind == "values":
            return list(self.arg)
        if self.kind == "linspace":
            lo, hi, n = self.arg[0], self.arg[1], int(self.arg[2])
            return [lo + (hi - lo) * i / (n - 1) if n > 1 else lo for i in range(n)]
        return None

    def draw(self, rng, run):
        """x for one run, rounded to the digits kept (what the report shows is what ran)."""
        x = self._draw(rng, run)
        return round(x, self.digits) if isinstance(x, float) else x

    def _draw(self, rng, run):
        a = self.arg
        if self.kind in ("uniform", "scale", "shift"):
            return rng.uniform(a[0], a[1])
        if self.kind == "normal":
            return rng.gauss(a[0], a[1])
        if self.kind == "integers":
            return rng.randint(int(a[0]), int(a[1]))
        if self.kind == "sequence":
            return a + run
        return rng.choice(self.axis())

    def assignments(self, x):
        """[(KEY, text)] for a draw x."""
        out = []
        for k in self.keys:
            v = x
            if self.kind == "scale":
                v = self.base[k] * x
            elif self.kind == "shift":
                v = self.base[k] + x
            out.append((k, fmt(v, self.digits)))
        for k, template in self.templates.items():
            text = re.sub(r"\{([^{}]*)\}",
                          lambda m: fmt(evaluate(m.group(1), x, self.where), self.digits), template)
            out.append((k, text))
        return out


class Campaign:
    def __init__(self, path):
        self.path = os.path.abspath(path)
        doc = load_toml(path)
        c = doc.get("campaign")
        if not isinstance(c, dict):
            raise CampaignError("%s: [campaign]: missing (required table)" % path)
        unknown = set(doc) - {"campaign", "vary"}
        unknown |= {"campaign." + k for k in set(c) - {"name", "scenario", "runs", "design", "seed", "options", "set"}}
        if unknown:
            raise CampaignError("%s: unknown table(s) or key(s): %s" % (path, ", ".join(sorted(unknown))))
        self.name = c.get("name", os.path.splitext(os.path.basename(path))[0])
        if "scenario" not in c:
            raise CampaignError("%s: [campaign] scenario: missing (required)" % path)
        self.scenario = os.path.normpath(os.path.join(os.path.dirname(self.path), c["scenario"]))
        base = load_toml(self.scenario)
        self.design = c.get("design", "random")
        if self.design not in ("random", "grid"):
            raise CampaignError("%s: [campaign] design: \"random\" or \"grid\"" % path)
        self.seed = c.get("seed", 0)
        self.options = list(c.get("options", []))
        # fixed overrides: numbers as they are, arrays as TOML (JSON's syntax for numbers)
        self.fixed = [(k, json.dumps(v) if isinstance(v, list) else fmt(v, 12))
                      for k, v in c.get("set", {}).items()]
        self.vary = [Vary(e, i, base) for i, e in enumerate(doc.get("vary", []))]
        names = [v.name for v in self.vary]
        if len(set(names)) != len(names):
            raise CampaignError("%s: [[vary]] names must differ" % path)
        axes = [v.axis() for v in self.vary] if self.design == "grid" else []
        self.points = 1
        for a in axes:
            self.points *= len(a) if a is not None else 1
        self.runs = c.get("runs", self.points if self.design == "grid" else None)
        if not isinstance(self.runs, int) or self.runs < 1:
            raise CampaignError("%s: [campaign] runs: a positive integer" % path)
        if self.design == "grid" and self.runs % self.points:
            raise CampaignError("%s: [campaign] runs: %d is not a multiple of the grid's %d points"
                                % (path, self.runs, self.points))

    def draws(self):
        """Per run, the draw of every [[vary]] entry (by name), in a fixed order."""
        rng = random.Random(self.seed)
        grid_axes = [(i, v.axis()) for i, v in enumerate(self.vary)
                     if self.design == "grid" and v.axis() is not None]
        points = list(itertools.product(*[a for _, a in grid_axes])) or [()]
        repeat = self.runs // len(points) if self.design == "grid" else self.runs
        out = []
        for run in range(self.runs):
            point = points[run // repeat] if self.design == "grid" else ()
            fixed = {grid_axes[j][0]: point[j] for j in range(len(point))}
            out.append({v.name: fixed[i] if i in fixed else v.draw(rng, run)
                        for i, v in enumerate(self.vary)})
        return out

    def commands(self, sim, out_dir):
        """The plan: [(run id, {name: draw}, [(KEY, text)], command)]."""
        plan = []
        width = max(4, len(str(self.runs - 1)))
        for run, draw in enumerate(self.draws()):
            rid = "%0*d" % (width, run)
            args = [sim, self.scenario, "--out", os.path.join(out_dir, "runs", rid), "-q"]
            args += self.options
            assigns = list(self.fixed)
            for v in self.vary:
                assigns += v.assignments(draw[v.name])
            for k, text in assigns:
                args += [OPTION_KEYS[k], text] if k in OPTION_KEYS else ["--set", "%s=%s" % (k, text)]
            plan.append((rid, draw, assigns, " ".join(shlex.quote(a) for a in args)))
        return plan
