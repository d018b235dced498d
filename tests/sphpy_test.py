#!/usr/bin/env python3
"""scripts/sphpy.py, the module the validation and benchmark scripts share: the sph-render
argument vector (whose order docs/validation/commands.csv records) and the CSV reader
(which skips the '#' lines of a file's provenance and a table's citation)."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "scripts"))
import sphpy  # noqa: E402


class Command(unittest.TestCase):
    def test_validation_runs_keep_their_argument_order(self):
        cmd = sphpy.sph_render_command("bin/sph-render", "s.toml", "out", sets=["a.b=1", "c=2"],
                                       steps=5, t_end=0.5, dump_every=10, threads=1)
        self.assertEqual(cmd, ["bin/sph-render", "s.toml", "--out", "out", "--force",
                               "--no-render", "--no-plot", "--quiet", "--threads", "1",
                               "--set", "a.b=1", "--set", "c=2", "--t-end", "0.5",
                               "--dump-every", "10", "--steps", "5"])

    def test_frames_plot_progress_and_force_only_when_asked(self):
        cmd = sphpy.sph_render_command("x", "s.toml", "out", render=True, plot=True, quiet=False,
                                       force=False, extra=["--vtk-every", 1])
        self.assertEqual(cmd, ["x", "s.toml", "--out", "out", "--vtk-every", "1"])

    def test_a_failed_run_raises_with_its_exit_status(self):
        with self.assertRaisesRegex(RuntimeError, "exit 3"):
            sphpy.run_sph_render([sys.executable, "-c", "import sys; sys.exit(3)"])
        self.assertEqual(sphpy.run_sph_render([sys.executable, "-c", "pass"]).returncode, 0)


class ReadCsv(unittest.TestCase):
    def test_comment_lines_are_skipped_and_returned_when_asked(self):
        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
            f.write("# source: a table\nT,Z\n0.5,1.25\n# a note between rows\n1.0,2\n")
        try:
            self.assertEqual(sphpy.read_csv(f.name), [{"T": "0.5", "Z": "1.25"},
                                                      {"T": "1.0", "Z": "2"}])
            rows, comments = sphpy.read_csv(f.name, with_comments=True)
            self.assertEqual(len(rows), 2)
            self.assertEqual(comments, ["source: a table", "a note between rows"])
        finally:
            os.unlink(f.name)


if __name__ == "__main__":
    unittest.main()
