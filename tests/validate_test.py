#!/usr/bin/env python3
"""scripts/validation/validate.py: a validation run (scripts/validate.sh, --quick included)
fails when a run of an experiment that charts accurate, stable settings did not complete,
and accepts the divergence the stability map and the failure modes are there to show."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "scripts", "validation"))
import validate  # noqa: E402


class Runner:
    def __init__(self, statuses):
        self.statuses = statuses


class MustComplete(unittest.TestCase):
    def test_a_diverged_run_of_an_accurate_experiment_is_a_failure(self):
        for experiment in ("taylor_green", "tg_variants", "tg_shifting", "tg_viscous",
                           "standing_wave", "probe"):
            runner = Runner([(experiment, "n25", "completed", "a"),
                             (experiment, "n50", "diverged", "b")])
            self.assertEqual(validate.unexpected_failures(runner),
                             [(experiment, "n50", "diverged", "b")], experiment)

    def test_any_status_but_completed_is_a_failure(self):
        runner = Runner([("standing_wave", "w", "output_error", "c"),
                         ("standing_wave", "v", "bad_input", "d")])
        self.assertEqual(len(validate.unexpected_failures(runner)), 2)

    def test_the_experiments_that_show_failures_may_diverge(self):
        runner = Runner([("stability", "euler_cfl2", "diverged", "a"),
                         ("failures", "tait", "diverged", "b"),
                         ("conservation", "euler", "diverged", "c"),
                         ("work_precision", "euler", "diverged", "d"),
                         ("convergence_dt", "euler", "diverged", "e")])
        self.assertEqual(validate.unexpected_failures(runner), [])


if __name__ == "__main__":
    unittest.main()
