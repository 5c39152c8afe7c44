"""The synth Python module, run by ctest with PYTHONPATH=build/python (python/CMakeLists.txt).

SYNTH_BINARY is the synth executable (for runs written by the command line) and
SYNTH_SOURCE_DIR the source tree (for the shipped tasks)."""

import csv
import json
import os
import signal
import subprocess
import tempfile
import time
import unittest

import synth

SOURCE = os.environ.get("SYNTH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("SYNTH_BINARY", os.path.join(SOURCE, "build", "synth"))
FIVE_POINTS = os.path.join(SOURCE, "tasks", "fourbar-five-points.yaml")
SEVEN_POINTS = os.path.join(SOURCE, "tasks", "fourbar-seven-points.yaml")
QUADRATIC = os.path.join(SOURCE, "tasks", "quadratic.yaml")


def csv_rows(path):
    with open(path, newline="", encoding="utf-8") as file:
        return list(csv.DictReader(file))


def sorted_points(run):
    return sorted(tuple((z.real, z.imag) for z in map(complex, point)) for point in run.solutions)


class FourBarFivePoints(unittest.TestCase):
    """One in-process run of the shipped five-point task, without the solution cache so that
    it is solved by monodromy loops (Morgan & Wampler: 36 solutions)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "five")
        cls.loops = []
        cls.result = synth.fourbar(FIVE_POINTS, out=cls.out, no_cache=True, seed=3, quiet=True,
                                progress=cls.loops.append)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_finds_all_36_solutions_certified(self):
        self.assertEqual(self.result.exit_code, 0)
        self.assertEqual(self.result.summary["solutions"], 36)
        self.assertIs(self.result.certified, True)
        self.assertEqual(len(self.result.solutions), 36)
        self.assertEqual(len(self.result.solution_classes), 36)

    def test_linkages_are_the_rows_of_linkages_csv(self):
        rows = csv_rows(os.path.join(self.out, "linkages.csv"))
        self.assertGreater(len(rows), 0)
        self.assertEqual(len(self.result.linkages), len(rows))
        for linkage, row in zip(self.result.linkages, rows):
            self.assertEqual(linkage["candidate"], float(row["candidate"]))
            self.assertEqual(linkage["len_AC"], float(row["len_AC"]))
            self.assertIsInstance(linkage["grashof"], str)

    def test_draw_returns_the_pictures_it_wrote(self):
        drawings = synth.draw(self.out, top=1)
        self.assertEqual([os.path.basename(path) for path in drawings],
                         ["candidate-0-animated.svg", "candidate-0.svg"])
        for path in drawings:
            with open(path, encoding="utf-8") as file:
                self.assertIn("<svg", file.read(200))

    def test_rank_filters_and_sorts_the_finished_run(self):
        compact = [row for row in self.result.linkages if row["longest_link"] < 100]
        self.assertGreater(len(compact), 0)
        self.assertLess(len(compact), len(self.result.linkages))
        ranked = synth.rank(self.out, filter="longest_link<100", sort="-longest_link")
        self.assertEqual(sorted(row["candidate"] for row in ranked),
                         sorted(row["candidate"] for row in compact))
        lengths = [row["longest_link"] for row in ranked]
        self.assertEqual(lengths, sorted(lengths, reverse=True))
        self.assertEqual(len(csv_rows(os.path.join(self.out, "ranked", "linkages.csv"))),
                         len(ranked))

    def test_export_writes_the_candidates_joints(self):
        path = synth.export(self.out, candidate=0, format="json")
        self.assertEqual(os.path.dirname(path), os.path.join(self.out, "export"))
        with open(path, encoding="utf-8") as file:
            exported = json.load(file)
        joints = {name: xy for joint in exported["joints"] for name, xy in joint.items()}
        best = self.result.linkages[0]
        for name in "ABCD":
            self.assertEqual(joints[name], [best[name + "_x"], best[name + "_y"]], name)

    def test_the_run_wrote_its_report_and_report_writes_it_again(self):
        path = os.path.join(self.out, "report.html")
        self.assertTrue(os.path.exists(path))
        os.remove(path)
        self.assertEqual(synth.report(self.out, drawn=1), path)
        with open(path, encoding="utf-8") as file:
            self.assertIn("<html", file.read(2000).lower())

    def test_progress_reports_every_loop_once_in_order(self):
        logged = [int(row["loop"]) for row in csv_rows(os.path.join(self.out, "loops.csv"))]
        self.assertGreaterEqual(len(self.loops), 1)
        self.assertEqual([loop["loop"] for loop in self.loops], logged)
        # The same counts and likelihood-ratio estimates as loops.csv, loop by loop.
        for loop, row in zip(self.loops, csv_rows(os.path.join(self.out, "loops.csv"))):
            for column in ("started", "ended", "recaptured", "new", "failed", "known_after"):
                self.assertEqual(loop[column], int(row[column]), column)
            for column in ("likelihood", "likelihood_low", "likelihood_high",
                           "likelihood_dispersion"):
                self.assertEqual(loop[column], float(row[column]) if row[column] else None)
            self.assertEqual(loop["interval_note"], row["interval_note"])
        self.assertEqual(self.loops[-1]["likelihood"], 36)


class Burmester(unittest.TestCase):
    def test_five_poses_give_the_four_dyads(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "b")
            task = os.path.join(SOURCE, "tasks", "burmester-five-poses.yaml")
            run = synth.burmester(task, out=out, no_cache=True, quiet=True)
            self.assertEqual(run.exit_code, 0)
            self.assertEqual(run.summary["solutions"], 4)
            self.assertEqual(len(run.linkages), len(csv_rows(os.path.join(out, "linkages.csv"))))


class LoadRun(unittest.TestCase):
    def test_reads_back_a_run_of_the_executable(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "quadratic")
            subprocess.run([BINARY, "solve", QUADRATIC, "--out", out, "--quiet", "--seed", "2"],
                           check=True)
            run = synth.load_run(out)
            self.assertEqual(run.directory, os.path.abspath(out))
            with open(os.path.join(out, "summary.json"), encoding="utf-8") as file:
                self.assertEqual(run.summary, json.load(file))
            self.assertIsNone(run.exit_code)
            self.assertEqual(run.unknowns, ["x", "y"])
            rows = csv_rows(os.path.join(out, "solutions.csv"))
            self.assertEqual(len(run.solutions), run.summary["solutions"])
            self.assertEqual(len(run.solutions), len(rows))
            if synth.HAVE_NUMPY:
                self.assertEqual(run.solutions.dtype.kind, "c")
                self.assertEqual(run.solutions.shape, (len(rows), 2))
            for point, row in zip(run.solutions, rows):
                self.assertEqual(complex(point[0]), complex(float(row["x_re"]), float(row["x_im"])))
                self.assertEqual(complex(point[1]), complex(float(row["y_re"]), float(row["y_im"])))
            self.assertEqual(run.linkages, [])

    def test_in_process_solve_matches_the_executable(self):
        with tempfile.TemporaryDirectory() as tmp:
            by_cli = os.path.join(tmp, "cli")
            subprocess.run([BINARY, "solve", QUADRATIC, "--out", by_cli, "--quiet", "--seed", "5",
                            "--threads", "1"], check=True)
            run = synth.solve(QUADRATIC, out=os.path.join(tmp, "py"), quiet=True, seed=5,
                              threads=1)
            self.assertEqual(run.exit_code, 0)
            self.assertEqual(run.summary["solutions"], synth.load_run(by_cli).summary["solutions"])
            # Same seed, same thread count: the same points, bit for bit.
            self.assertEqual(sorted_points(run), sorted_points(synth.load_run(by_cli)))


class Options(unittest.TestCase):
    def test_an_unknown_option_raises_naming_it(self):
        with self.assertRaisesRegex(TypeError, "bogus_option"):
            synth.fourbar(FIVE_POINTS, out="/nonexistent/never", bogus_option=1)

    def test_a_refused_value_raises_with_the_command_line_message(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(synth.SynthError) as raised:
                synth.fourbar(FIVE_POINTS, out=os.path.join(tmp, "x"), seed=-1)
            self.assertEqual(raised.exception.exit_code, 2)
            self.assertIn("--seed", str(raised.exception))
            self.assertFalse(os.path.exists(os.path.join(tmp, "x")))

    def test_an_existing_directory_without_force_raises(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(synth.SynthError) as raised:
                synth.solve(QUADRATIC, out=tmp, quiet=True)
            self.assertEqual(raised.exception.exit_code, 2)
            self.assertIn("--force", str(raised.exception))

    def test_watt1_runs_the_watt1_command(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(synth.SynthError) as raised:
                synth.watt1(FIVE_POINTS, out=os.path.join(tmp, "w"))
            self.assertEqual(raised.exception.exit_code, 2)
            self.assertIn("the command is 'synth watt1'", str(raised.exception))

    def test_run_command_gives_the_exit_codes_of_the_executable(self):
        self.assertEqual(synth.run_command("--version"), 0)
        self.assertEqual(synth.run_command("no-such-command"), 2)


class Interrupts(unittest.TestCase):
    def setUp(self):
        # Python's usual Ctrl-C handler, even when started with SIGINT ignored (a shell's
        # background job), so that its return can be checked.
        self.before = signal.signal(signal.SIGINT, signal.default_int_handler)

    def tearDown(self):
        signal.signal(signal.SIGINT, self.before)

    def test_ctrl_c_stops_the_run_and_python_gets_its_handler_back(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "seven")
            # Ctrl-C at the first loop report, far from the 243 classes of the seven-point
            # task (without the trace test, so that the resumed run below takes a second).
            # The command's own stop (exit 130), not Python's handler inside the callback.
            # One Ctrl-C: loops reported together would otherwise send more, and one that
            # comes after the command has returned is Python's (a bare KeyboardInterrupt).
            sent = []

            def ctrl_c_once(loop):
                if not sent:
                    sent.append(loop["loop"])
                    os.kill(os.getpid(), signal.SIGINT)

            with self.assertRaisesRegex(KeyboardInterrupt, "exit code 130"):
                synth.fourbar(SEVEN_POINTS, out=out, no_cache=True, no_certify=True, quiet=True,
                              progress=ctrl_c_once)
            self.assertTrue(os.path.exists(os.path.join(out, "checkpoint.txt")))
            stopped = synth.load_run(out)
            self.assertEqual(stopped.summary["termination"], "interrupted")
            self.assertLess(stopped.summary["solution_classes"], 243)
            # Python's own handler is back: a second Ctrl-C interrupts the sleep here.
            with self.assertRaises(KeyboardInterrupt):
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(5)
            # resume reports only the loops it runs, and completes the set.
            resumed_loops = []
            resumed = synth.resume(out, quiet=True, progress=resumed_loops.append)
            self.assertEqual(resumed.exit_code, 0)
            self.assertEqual(resumed.summary["solutions"], 486)
            done_before = stopped.summary["loops"]
            self.assertEqual([loop["loop"] for loop in resumed_loops],
                             list(range(done_before + 1, resumed.summary["loops"] + 1)))

    def test_exit_3_returns_the_run_marked_not_certified(self):
        with tempfile.TemporaryDirectory() as tmp:
            # Stopped early, and too little time for the trace test: finished, not certified.
            # (With 0.2 s the test's further rounds complete and certify the five-point set.)
            run = synth.fourbar(FIVE_POINTS, out=os.path.join(tmp, "early"), no_cache=True,
                                quiet=True, time_limit=0.01, certify_budget=0.001)
            self.assertEqual(run.exit_code, 3)
            self.assertIs(run.certified, False)
            self.assertLess(run.summary["solutions"], 36)

    def test_an_exception_in_the_callback_stops_the_run_and_is_raised(self):
        class Stop(Exception):
            pass

        def stop(loop):
            raise Stop(loop["loop"])

        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(Stop):
                synth.fourbar(SEVEN_POINTS, out=os.path.join(tmp, "seven"), no_cache=True,
                              no_certify=True, quiet=True, progress=stop)
            # The process is free for the next command.
            self.assertEqual(synth.run_command("--version"), 0)


if __name__ == "__main__":
    unittest.main()
