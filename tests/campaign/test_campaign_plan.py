"""The campaign planner's rules (runtime/campaign/campaign_plan.py) and the report's
statistics, without running anything: python3 -m unittest test_campaign_plan."""
import math
import os
import shlex
import tempfile
import unittest

from campaign_plan import Campaign, CampaignError, fmt, lookup
from campaign_report import quantiles, wilson

SCENARIO = """
[scenario]
name = "x"
seed = 1
[[obstacle]]
from = 10.0
to = 16.0
width = 2.0
[[param_profile]]
value = [0.3, 0.5]
"""


class Plan(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        with open(os.path.join(self.dir.name, "base.toml"), "w") as f:
            f.write(SCENARIO)

    def tearDown(self):
        self.dir.cleanup()

    def campaign(self, text):
        path = os.path.join(self.dir.name, "c.toml")
        with open(path, "w") as f:
            f.write('[campaign]\nscenario = "base.toml"\n' + text)
        return Campaign(path)

    def sets(self, c):
        """Per run, {KEY: value text} from the exact commands."""
        out = []
        for _, _, _, cmd in c.commands("sim", "/out"):
            a = shlex.split(cmd)
            d = dict(x.split("=", 1) for x in a[a.index("-q") + 1:][1::2] if "=" in x)
            if "--seed" in a:
                d["seed"] = a[a.index("--seed") + 1]
            out.append(d)
        return out

    def test_same_seed_same_plan_other_seed_other_plan(self):
        text = 'runs = 5\nseed = %d\n[[vary]]\nkey = "param_profile[0].value[0]"\nuniform = [0.2, 0.4]\n'
        a, b, c = self.campaign(text % 1), self.campaign(text % 1), self.campaign(text % 2)
        self.assertEqual(a.commands("sim", "/o"), b.commands("sim", "/o"))
        self.assertNotEqual(a.commands("sim", "/o"), c.commands("sim", "/o"))
        vals = [float(s["param_profile[0].value[0]"]) for s in self.sets(a)]
        self.assertEqual(len(set(vals)), 5)
        self.assertTrue(all(0.2 <= v <= 0.4 for v in vals))
        self.assertTrue(all(v == round(v, 4) for v in vals))  # digits = 4 by default

    def test_grid_axes_repeat_and_draws_per_run(self):
        c = self.campaign('runs = 12\ndesign = "grid"\n'
                          '[[vary]]\nname = "a"\nkey = "param_profile[0].value[0]"\nvalues = [0.2, 0.3]\n'
                          '[[vary]]\nname = "b"\nkey = "param_profile[0].value[1]"\nlinspace = [0.4, 0.8, 3]\n'
                          '[[vary]]\nname = "s"\nkey = "seed"\nsequence = 10\n')
        self.assertEqual(c.points, 6)
        runs = self.sets(c)
        pairs = [(r["param_profile[0].value[0]"], r["param_profile[0].value[1]"]) for r in runs]
        self.assertEqual(sorted(set(pairs)), [(a, b) for a in ("0.2", "0.3") for b in ("0.4", "0.6", "0.8")])
        self.assertTrue(all(pairs.count(p) == 2 for p in pairs))
        self.assertEqual([r["seed"] for r in runs], [str(10 + i) for i in range(12)])
        with self.assertRaisesRegex(CampaignError, "not a multiple of the grid's 6 points"):
            self.campaign('runs = 7\ndesign = "grid"\n[[vary]]\nkey = "seed"\nvalues = [1, 2]\n'
                          '[[vary]]\nkey = "noise.dropout"\nvalues = [0, 0.1, 0.2]\n')

    def test_relative_draws_and_templates(self):
        c = self.campaign('runs = 20\n[campaign.set]\n"scenario.duration" = 5\n'
                          '[[vary]]\nname = "w"\nkeys = ["obstacle[0].width"]\nscale = [0.8, 1.2]\n'
                          '[[vary]]\nname = "p"\nset = { "obstacle[0].from" = "{x}", "obstacle[0].to" = "{x + 6}" }\n'
                          'uniform = [1, 2]\n')
        for (rid, draw, _, _), s in zip(c.commands("sim", "/o"), self.sets(c)):
            self.assertAlmostEqual(float(s["obstacle[0].width"]), 2.0 * draw["w"], places=9)
            self.assertTrue(1.6 <= float(s["obstacle[0].width"]) <= 2.4)
            self.assertAlmostEqual(float(s["obstacle[0].to"]) - float(s["obstacle[0].from"]), 6.0, places=9)
            self.assertEqual(float(s["obstacle[0].from"]), draw["p"])
            self.assertEqual(s["scenario.duration"], "5")
        c = self.campaign('runs = 3\n[[vary]]\nkeys = ["obstacle[0].from", "obstacle[0].to"]\nshift = [-5, 5]\n')
        for s in self.sets(c):
            self.assertAlmostEqual(float(s["obstacle[0].to"]) - float(s["obstacle[0].from"]), 6.0, places=9)

    def test_bad_files_say_what_is_wrong(self):
        cases = [('runs = 2\n[[vary]]\nkey = "seed"\n', "needs exactly one of"),
                 ('runs = 2\n[[vary]]\nkey = "seed"\nuniform = [1, 2]\nnormal = [0, 1]\n', "exactly one of"),
                 ('runs = 2\n[[vary]]\nuniform = [1, 2]\n', "one of key, keys, set"),
                 ('runs = 2\n[[vary]]\nkey = "a.b"\nuniform = [2, 1]\n', "lo <= hi"),
                 ('runs = 2\n[[vary]]\nkey = "a.b"\nscale = [1, 2]\n', "no value to scale"),
                 ('runs = 2\n[[vary]]\nkey = "a"\nuniform = [1, 2]\nwhat = 1\n', "unknown key"),
                 ('runs = 0\n', "positive integer"),
                 ('runs = 2\nrnus = 3\n', "campaign.rnus"),
                 ('runs = 2\n[[vary]]\nset = { "a" = "{__import__(1)}" }\nuniform = [1, 2]\n', "only numbers, x"),
                 ('runs = 2\n[[vary]]\nkey = "a"\nnormal = [0, -1]\n', "sd >= 0")]
        for text, msg in cases:
            with self.assertRaisesRegex(CampaignError, msg, msg=text):
                self.campaign(text).commands("sim", "/o")
        with self.assertRaisesRegex(CampaignError, "nothere.toml"):
            path = os.path.join(self.dir.name, "c2.toml")
            open(path, "w").write('[campaign]\nscenario = "nothere.toml"\nruns = 1\n')
            Campaign(path)

    def test_values_as_written(self):
        self.assertEqual(fmt(0.1 + 0.2, 4), "0.3")
        self.assertEqual(fmt(2.0, 4), "2.0")
        self.assertEqual(fmt(7, 4), "7")
        self.assertEqual(fmt(True, 4), "true")
        self.assertEqual(fmt("a b", 4), '"a b"')
        self.assertEqual(lookup({"o": [{"w": 2}]}, "o[0].w"), 2)
        self.assertIsNone(lookup({"o": [{"w": 2}]}, "o[1].w"))


class Statistics(unittest.TestCase):
    def test_wilson_bounds_solve_the_score_equation(self):
        z = 1.959963984540054
        for k, n in ((55, 64), (1, 1000), (999, 1000), (5, 10)):
            p = k / n
            for b in wilson(k, n):
                # (p - b)^2 = z^2 b (1 - b) / n: the Wilson interval's definition
                self.assertAlmostEqual((p - b) ** 2, z * z * b * (1 - b) / n, places=12)
        self.assertEqual(wilson(0, 10)[0], 0.0)
        self.assertEqual(wilson(10, 10)[1], 1.0)
        self.assertLess(wilson(10, 10)[0], 1.0)

    def test_quantiles(self):
        q = quantiles([5, 1, 4, 2, 3, None, math.inf])
        self.assertEqual((q["count"], q["min"], q["median"], q["p25"], q["max"]), (5, 1, 3, 2, 5))
        self.assertEqual(quantiles([]), {"count": 0})


if __name__ == "__main__":
    unittest.main()
