#!/usr/bin/python3
"""The report's rules for the spraying sections (scripts/figures_spray.py): a claim on the variance of
the setup phase is 'not testable here' when the setup work it rests on is below the timing noise, a
comparison whose mechanism did not act gives no verdict, and the matched-overlap interpolation
skips runs whose mechanism did not act."""
import os
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import figures_spray as fs  # noqa: E402
from report_common import NOT_TESTABLE, Report  # noqa: E402


def fig7_run(setup_us, mean_variance_s2, **row):
    """(run row, points, setup, solve, iterations): setup constant at setup_us over 0..459 points."""
    n = np.arange(460)
    r = {"timing.setup_cpu_mean_variance_s2": str(mean_variance_s2), **row}
    return (r, n, np.full(len(n), setup_us * 1e-6), np.full(len(n), 1e-3), np.full(len(n), 8.0))


MOD, CON = "modulation (constant beta, direct g_A)", "constraint (full, the paper's)"


def fig7_sel():
    """The paper's two runs of Fig. 7, labelled as figures_spray labels them."""
    mod = fig7_run(4.0, 1e-11, mode="modulation", method="modulation (constant beta)", **{"modulation.eval": "direct"})
    con = fig7_run(3.0, 9e-12, mode="constraint", method="constraint", **{"task.avoid_screening": "full"})
    return {fs.fig7_label(None, r[0]): r for r in (mod, con)}


class SetupVarianceRule(unittest.TestCase):
    def test_below_the_noise_is_not_testable(self):
        # 1 us more work in modulation's setup, noise sigma_0 = 3 us (variance 9e-12 s^2): not testable.
        runs = {"mod": fig7_run(4.0, 1e-11), "con": fig7_run(3.0, 9e-12)}
        ok, extra, sigma0 = fs.setup_variance_rule(runs, "mod", "con")
        self.assertFalse(ok)
        self.assertAlmostEqual(extra, 1e-6, places=12)
        self.assertAlmostEqual(sigma0, 3e-6, places=12)

    def test_above_the_noise_is_testable(self):
        # 100 us more work, the same noise: testable (and then the variances are compared).
        runs = {"mod": fig7_run(103.0, 1e-9), "con": fig7_run(3.0, 9e-12)}
        self.assertTrue(fs.setup_variance_rule(runs, "mod", "con")[0])
        # Exactly at NOISE_FACTOR sigma_0: testable; just below: not.
        at = fs.NOISE_FACTOR * 3.0
        self.assertTrue(fs.setup_variance_rule({"mod": fig7_run(3.0 + at + 1e-6, 0), "con": fig7_run(3.0, 9e-12)},
                                               "mod", "con")[0])
        self.assertFalse(fs.setup_variance_rule({"mod": fig7_run(3.0 + 0.99 * at, 0), "con": fig7_run(3.0, 9e-12)},
                                                "mod", "con")[0])

    def test_the_claim_says_not_testable(self):
        rep = Report("/nonexistent")
        sel = fig7_sel()
        sel[CON][0].update({"activity.constraint_active_cycles_fraction": "0.8",
                                                        "activity.acted_cycles_fraction": "0.8", "activity.has_mechanism": "1",
                                                        "timing.iterations_mean": "9", "timing.solve_cpu_mean_variance_s2": "1e-8"})
        sel[MOD][0].update({"timing.iterations_mean": "8", "timing.solve_cpu_mean_variance_s2": "1e-9"})
        fs.fig7_claims(rep, sel, "ipopt")
        verdicts = dict(rep.verdicts)
        var = [t for t in verdicts if t.startswith("Mean-variance: modulation's setup")]
        self.assertEqual(len(var), 1)
        self.assertIs(verdicts[var[0]], NOT_TESTABLE)
        self.assertTrue(any("**not testable here**" in line and "timing noise" in line for line in rep.lines))
        # The constraint bound, so the solve claims have verdicts.
        self.assertIs(verdicts["Mean-variance: the constraint mode's solve time varies more than modulation's [ipopt]"], True)

    def test_a_constraint_that_never_bound_gives_no_verdict(self):
        rep = Report("/nonexistent")
        sel = fig7_sel()
        for r in sel.values():
            r[0].update({"activity.constraint_active_cycles_fraction": "0", "activity.acted_cycles_fraction": "0",
                         "activity.has_mechanism": "1", "timing.iterations_mean": "8",
                         "timing.solve_cpu_mean_variance_s2": "1e-9"})
        fs.fig7_claims(rep, sel, "ipopt")
        verdicts = dict(rep.verdicts)
        self.assertIs(verdicts["Iterations are about the same in both modes (paper 12.73 vs 12.82) [ipopt]"], NOT_TESTABLE)


class NoModeNamed(unittest.TestCase):
    """A new arbiter appears in Fig. 7 and the fronts without a script naming it (issue 20)."""

    def test_labels_come_from_the_recorded_method_and_compute_axes(self):
        self.assertEqual(fs.fig7_label(None, {"mode": "hold", "method": "hold"}), "hold")
        self.assertEqual(fs.fig7_label(None, {"mode": "hold", "method": "hold (x)", "modulation.eval": "fast"}),
                         "hold (x, fast g_A)")
        self.assertEqual(fs.fig7_label(None, {"mode": "c", "method": "c", "task.avoid_screening": "reachable"}),
                         "c (reachable)")

    def test_the_strength_is_the_recorded_one(self):
        self.assertEqual(fs.strength({"mode": "hold", "strength": "0.25"}), 0.25)
        self.assertEqual(fs.strength({"mode": "direct", "strength": ""}), 0.0)

    def test_a_new_mode_beside_the_papers_two(self):
        rep = Report("/nonexistent")
        sel = fig7_sel()
        sel["hold"] = fig7_run(5.0, 1e-11, mode="hold", method="hold")
        for r in sel.values():
            r[0].update({"activity.constraint_active_cycles_fraction": "0.8", "timing.iterations_mean": "8",
                         "timing.solve_cpu_mean_variance_s2": "1e-9"})
        fs.fig7_claims(rep, sel, "ipopt")
        self.assertIn("Iterations are about the same in both modes (paper 12.73 vs 12.82) [ipopt]", dict(rep.verdicts))


class HistoryMedians(unittest.TestCase):
    """The History sizes table rebuilt from the reference (figure_data.json, its timing rows thinned to
    HISTORY_ROWS) prints the medians over every row, as the run's own files give them (issue 24)."""

    def test_the_kept_medians_are_every_rows(self):
        with tempfile.TemporaryDirectory() as tmp:
            sweep = os.path.join(tmp, "history")
            run = os.path.join(sweep, "runs", "0000")
            os.makedirs(run)
            with open(os.path.join(run, "metrics.json"), "w") as f:
                f.write('{"config": {}}')
            # Setup times skewed so that every other row has another median than all rows.
            n = 3 * fs.HISTORY_ROWS
            with open(os.path.join(run, "timing.csv"), "w") as f:
                f.write("n_points,setup_cpu_s,solve_cpu_s,iterations\n")
                for k in range(n):
                    f.write(f"{k},{(k % 3) * 1e-6 + k * 1e-9},{1e-3 + (k % 2) * 1e-4},5\n")
            full = fs.timing_medians(run)
            fs.write_figure_data(sweep, [{"run": "0000", "seed": "1"}])
            os.remove(os.path.join(run, "timing.csv"))
            os.remove(os.path.join(run, "metrics.json"))
            fs._data_cache.clear()
            _, su, so, _ = fs.timing_by_points(run)  # the reference's thinned rows
            self.assertLess(len(su), n)
            self.assertNotEqual(fs.timing_medians_of(su, so), full)  # thinning alone would move them
            self.assertEqual(fs.timing_medians(run), full)


class MatchedOverlap(unittest.TestCase):
    def run_(self, mode, overlap, overspray, acted=True):
        r = {"mode": mode, fs.OVERLAP: str(overlap), fs.OVERSPRAY: str(overspray),
             "activity.has_mechanism": "0" if mode == "direct" else "1"}
        if mode == "constraint":
            r["activity.constraint_active_cycles_fraction"] = r["activity.acted_cycles_fraction"] = "0.8" if acted else "0"
        return r

    def test_interpolates_between_acting_runs_only(self):
        front = [self.run_("direct", 0.4, 0.05), self.run_("constraint", 0.4, 0.05, acted=False),
                 self.run_("constraint", 0.3, 0.07), self.run_("constraint", 0.1, 0.11)]
        v, a, b = fs.at_overlap(front, 0.2, fs.OVERSPRAY)
        self.assertAlmostEqual(v, 0.09)
        self.assertIs(a, front[2])
        self.assertIsNone(fs.at_overlap(front, 0.35, fs.OVERSPRAY))  # only across the run that did not act
        self.assertIsNone(fs.at_overlap(front, 0.05, fs.OVERSPRAY))  # beyond the front


class ThicknessMap(unittest.TestCase):
    """Fig. 6's maps as figure_data.json keeps them: thickness.csv averaged into blocks of about
    MAP_CELL, to the micrometre, and read back."""

    def test_round_trip_is_the_block_mean(self):
        rng = np.random.default_rng(1)
        h = rng.uniform(0, 4, size=(7, 9))  # mm, 5 mm cells: blocks of 2 x 2, the last row and column dropped
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "thickness.csv")
            with open(path, "w") as f:
                f.write("# grid nu=9 nv=7 u0=-0.02 v0=0.01 du=0.005 dv=0.005\n"
                        "# target u_min=-0.01 u_max=0.01 v_min=0.015 v_max=0.03\n# thickness h in mm\n")
                for row in h:
                    f.write(",".join(f"{x:.4f}" for x in row) + "\n")
            got, extent, target = fs.map_of(fs.thickness_map(path))
        want = h[:6, :8].reshape(3, 2, 4, 2).mean(axis=(1, 3))
        self.assertEqual(got.shape, (3, 4))
        self.assertLess(np.abs(got - want).max(), 0.6e-3)  # rounded to 1 um
        self.assertEqual(extent, [-0.02, -0.02 + 4 * 0.01, 0.01, 0.01 + 3 * 0.01])
        self.assertEqual(target, [-0.01, 0.01, 0.015, 0.03])


if __name__ == "__main__":
    unittest.main()
