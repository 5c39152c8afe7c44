"""synth from Python: run the synth commands in-process and read their run directories.

    import synth
    run = synth.fourbar("tasks/fourbar-five-points.yaml", out="/tmp/five", force=True)
    run.summary["solutions"], len(run.linkages), run.solutions.shape

Keyword options are the command line's options: ``out="/tmp/x"`` is ``--out=/tmp/x``,
``force=True`` is ``--force``, ``no_certify=True`` is ``--no-certify`` (underscores become
dashes; False and None leave an option out; a list repeats it). An option the command does not
have raises TypeError before anything runs.

Exit codes become Python outcomes: 0 and 3 (finished, completeness not certified) return a
Run (``run.exit_code``, ``run.certified``); 1 and 2 raise SynthError with the command's
message; Ctrl-C stops the command as on the command line (it saves its checkpoint, exit 130)
and raises KeyboardInterrupt. Only one command runs at a time in a process.

``run.solutions`` is a complex numpy array when numpy can be imported (``synth.HAVE_NUMPY``)
and otherwise a list of lists of Python complex numbers, one list per solution.
"""

import csv
import json
import os
import sys
import threading

from . import _synth

try:
    import numpy
except ImportError:  # the module works without it: solutions are then lists of complex
    numpy = None

HAVE_NUMPY = numpy is not None
EXIT_CODES = dict(_synth.exit_codes)

__all__ = [
    "HAVE_NUMPY", "EXIT_CODES", "Run", "SynthError", "load_run", "run_command", "solve",
    "fourbar", "watt1", "burmester", "resume", "certify", "draw", "rank", "export", "report",
]

# synth's interrupt flag is one per process (src/cli/run_support.h), so two commands at once
# would stop each other; a second one is refused instead.
_one_command = threading.Lock()
_POLL_SECONDS = 0.2


class SynthError(RuntimeError):
    """A synth command that ended with exit code 1 (runtime failure) or 2 (bad input)."""

    def __init__(self, message, exit_code, stderr=""):
        super().__init__(message)
        self.exit_code = exit_code
        self.stderr = stderr


class Run:
    """A run directory: its summary, linkages and solutions, read when the Run is made.

    directory        -- the run's directory
    summary          -- summary.json as a dict
    linkages         -- linkages.csv as a list of dicts (numbers as float, true/false as bool);
                        empty for a run without linkages (synth solve)
    solutions        -- solutions.csv's points: complex, one row per solution
    unknowns         -- the unknowns' names, the columns of solutions
    solution_classes -- the class (orbit) of each solution, as ints
    exit_code        -- the command's exit code; None for load_run
    certified        -- False when the command exited 3 or the summary says the trace test
                        failed; True when the trace test passed; None when it was not run
    """

    def __init__(self, directory, exit_code=None):
        self.directory = os.path.abspath(os.fspath(directory))
        self.exit_code = exit_code
        self.summary = _read_json(os.path.join(self.directory, "summary.json"))
        linkages_path = os.path.join(self.directory, "linkages.csv")
        self.linkages = _read_table(linkages_path) if os.path.exists(linkages_path) else []
        self.unknowns, self.solution_classes, self.solutions = _read_solutions(
            os.path.join(self.directory, "solutions.csv"))
        self.certified = _certified(self.summary, exit_code)

    def __repr__(self):
        return (f"<synth.Run {self.directory}: {self.summary.get('solutions')} solutions, "
                f"{len(self.linkages)} linkages, certified={self.certified}>")


def load_run(directory):
    """Reads a run directory written by synth solve, fourbar, watt1 or resume."""
    return Run(directory)


def run_command(*args, progress=None):
    """Runs ``synth ARGS...`` in-process and returns its exit code, as the executable would
    (its output goes to stderr and stdout as usual). Ctrl-C raises KeyboardInterrupt after the
    command has stopped and saved. progress: as for solve(), with the run directory found from
    --out, or from the input's name, or for resume from its DIR."""
    args = [os.fspath(a) if isinstance(a, os.PathLike) else str(a) for a in args]
    code, _ = _run(args, progress)
    return code


def solve(system_yaml, progress=None, **options):
    """synth solve SYSTEM.yaml with the command line's options; returns the Run."""
    return _run_to_directory("solve", system_yaml, options, progress)


def fourbar(task_yaml, progress=None, **options):
    """synth fourbar TASKS.yaml with the command line's options; returns the Run.

    progress: a callable given one dict per finished monodromy loop, with loops.csv's names:
    loop, started, ended, recaptured, new, failed, known_after, seconds, the loop's
    likelihood-ratio estimate of the number of classes (likelihood, likelihood_low,
    likelihood_high, likelihood_dispersion: None where loops.csv leaves them empty) and
    interval_note, plus jumps.
    It is called from this thread while the command works (a loop is seen within
    0.2 s of its checkpoint), and for any loops not yet reported when it returns; a run that
    starts warm from the solution cache has no loops. An exception it raises stops the command
    (which saves, as on Ctrl-C) and is raised again here."""
    return _run_to_directory("fourbar", task_yaml, options, progress)


def watt1(task_yaml, progress=None, **options):
    """synth watt1 TASKS.yaml with the command line's options; returns the Run (progress: as
    for fourbar)."""
    return _run_to_directory("watt1", task_yaml, options, progress)


def burmester(task_yaml, progress=None, **options):
    """synth burmester TASKS.yaml (four-bars through five task poses) with the command line's
    options; returns the Run (progress: as for fourbar)."""
    return _run_to_directory("burmester", task_yaml, options, progress)


def resume(directory, progress=None, **options):
    """synth resume DIR: continues an interrupted run; returns the Run (progress: as for
    fourbar, only the loops run now)."""
    args = ["resume", os.fspath(directory)] + _flags("resume", options)
    return _finish(args, os.fspath(directory), progress)


def certify(directory, **options):
    """synth certify DIR; returns the Run, whose exit_code and certified say the outcome."""
    args = ["certify", os.fspath(directory)] + _flags("certify", options)
    return _finish(args, os.fspath(directory), None)


def rank(directory, **options):
    """synth rank DIR: the candidates of a finished run filtered and re-ordered without solving
    again, e.g. ``filter=["longest_link<100", "grashof=crank_rocker"]``,
    ``sort="-transmission_min_deg"``. Returns the kept rows of linkages.csv as Run.linkages
    has them; the tables are written to ``out`` (default DIR/ranked) as on the command line."""
    args = ["rank", os.fspath(directory)] + _flags("rank", options)
    code, stderr = _run(args, None)
    _raise_for(args, code, stderr)
    out = options.get("out") or os.path.join(os.fspath(directory), "ranked")
    return _read_table(os.path.join(os.fspath(out), "linkages.csv"))


def draw(directory, **options):
    """synth draw DIR; returns the paths of the drawings it wrote (or rewrote)."""
    args = ["draw", os.fspath(directory)] + _flags("draw", options)
    out = options.get("out")
    # Where the pictures go: beside --out FILE, or DIR/drawings.
    where = (os.path.dirname(os.path.abspath(os.fspath(out))) if out
             else os.path.join(os.fspath(directory), "drawings"))
    before = _files_in(where)
    code, stderr = _run(args, None)
    _raise_for(args, code, stderr)
    return sorted(path for path, identity in _files_in(where).items()
                  if before.get(path) != identity)


def report(directory, **options):
    """synth report DIR (drawn=N): writes the run's self-contained report.html again; returns
    its path. Mechanism runs also write it at their end."""
    args = ["report", os.fspath(directory)] + _flags("report", options)
    code, stderr = _run(args, None)
    _raise_for(args, code, stderr)
    return os.path.join(os.path.abspath(os.fspath(directory)), "report.html")


def export(directory, **options):
    """synth export DIR (candidate=K, format='json'|'dxf'|'csv', out=FILE, frames=N); returns
    the path of the file it wrote (None for out='-', which writes to standard output)."""
    args = ["export", os.fspath(directory)] + _flags("export", options)
    out = options.get("out")
    if out == "-":
        code, stderr = _run(args, None)
        _raise_for(args, code, stderr)
        return None
    where = (os.path.dirname(os.path.abspath(os.fspath(out))) if out
             else os.path.join(os.fspath(directory), "export"))
    before = _files_in(where)
    code, stderr = _run(args, None)
    _raise_for(args, code, stderr)
    written = sorted(path for path, identity in _files_in(where).items()
                     if before.get(path) != identity)
    return written[0] if written else None


def _files_in(directory):
    """{path: (inode, mtime, size)} of the files in a directory (none when it is missing)."""
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return {}
    files = {}
    for entry in entries:
        if entry.is_file():
            stat = entry.stat()
            files[entry.path] = (stat.st_ino, stat.st_mtime_ns, stat.st_size)
    return files


def _run_to_directory(command, input_path, options, progress):
    input_path = os.fspath(input_path)
    args = [command, input_path] + _flags(command, options)
    out = options.get("out")
    # The command line's default: synth-out/<input name without its extension>.
    directory = os.fspath(out) if out else os.path.join(
        "synth-out", os.path.splitext(os.path.basename(input_path))[0])
    return _finish(args, directory, progress)


def _finish(args, directory, progress):
    code, stderr = _run(args, progress, directory)
    _raise_for(args, code, stderr)
    return Run(directory, exit_code=code)


def _flags(command, options):
    """The command line flags for keyword options, checked against the command's own."""
    known = dict(_synth.command_options(command))
    unknown = sorted(name for name in options if name.replace("_", "-") not in known)
    if unknown:
        raise TypeError(f"synth {command} has no option{'s' if len(unknown) > 1 else ''} "
                        f"{', '.join(unknown)} (it has: "
                        f"{', '.join(n.replace('-', '_') for n in sorted(known))})")
    flags = []
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        takes_value = known[name.replace("_", "-")]
        if value is None or value is False:
            continue
        if value is True and not takes_value:
            flags.append(flag)
        elif not takes_value:
            raise TypeError(f"synth {command} --{name.replace('_', '-')} is a flag: "
                            f"pass True or False, not {value!r}")
        # --name=value: a value that starts with a dash stays a value.
        elif isinstance(value, (list, tuple)):
            flags += [f"{flag}={_text(item)}" for item in value]
        else:
            flags.append(f"{flag}={_text(value)}")
    return flags


def _text(value):
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return str(value)


def _raise_for(args, code, stderr):
    if code in (EXIT_CODES["ok"], EXIT_CODES["not_certified"]):
        return
    lines = [line for line in stderr.strip().splitlines() if line.strip()]
    message = "\n".join(lines[-20:]) or "(no message)"
    raise SynthError(f"synth {' '.join(args)} exited with code {code}:\n{message}", code, stderr)


def _run(args, progress, directory=None):
    """Runs one command line in-process: (exit code, stderr text)."""
    if directory is None and progress is not None:
        directory = _directory_of(args)
    if not _one_command.acquire(blocking=False):
        raise SynthError("another synth command is running in this process", 1)
    try:
        sys.stdout.flush()
        sys.stderr.flush()
        watcher = _LoopWatcher(directory, args[0] == "resume") if progress else None
        job = _synth.CommandJob(args)
        try:
            while not job.wait(_POLL_SECONDS):
                if watcher:
                    watcher.report(progress)
            if watcher:
                watcher.report(progress)
        except BaseException:
            # Ctrl-C reached Python before the command's own handler, or the callback
            # raised: stop the command as Ctrl-C would, let it save, then pass it on.
            job.interrupt()
            while not job.wait(_POLL_SECONDS):
                pass
            raise
    finally:
        _one_command.release()
    if job.exit_code == EXIT_CODES["interrupted"] or job.interrupted:
        saved = f"; what it had is saved in {directory}" if directory else ""
        raise KeyboardInterrupt(f"synth {' '.join(args)} was interrupted (exit code "
                                f"{job.exit_code}){saved}")
    return job.exit_code, job.stderr


def _directory_of(args):
    """The run directory of a command line, for run_command's progress."""
    if args[0] == "resume" and len(args) > 1:
        return args[1]
    for k, arg in enumerate(args):
        if arg == "--out" and k + 1 < len(args):
            return args[k + 1]
        if arg.startswith("--out="):
            return arg[len("--out="):]
    if len(args) > 1:
        return os.path.join("synth-out", os.path.splitext(os.path.basename(args[1]))[0])
    return None


class _LoopWatcher:
    """Reports each loop of a run once, from the checkpoint the run rewrites at every loop end.

    A checkpoint that was there before the command started belongs to an earlier run (--force
    removes it) or, for resume, holds the loops already done: those are not reported."""

    def __init__(self, directory, resuming):
        self.path = os.path.join(directory, _synth.checkpoint_file) if directory else None
        self.initial = self._identity()
        self.reported = 0
        if resuming and self.initial is not None:
            self.reported = len(_synth.checkpoint_loops(self.path) or [])

    def _identity(self):
        try:
            stat = os.stat(self.path) if self.path else None
        except OSError:
            return None
        return stat and (stat.st_ino, stat.st_mtime_ns, stat.st_size)

    def report(self, progress):
        identity = self._identity()
        if identity is None or identity == self.initial:
            return
        loops = _synth.checkpoint_loops(self.path) or []
        for loop in loops[self.reported:]:
            progress(loop)
        self.reported = max(self.reported, len(loops))


def _read_json(path):
    with open(path, encoding="utf-8") as file:
        return json.load(file)


def _cell(text):
    if text == "true":
        return True
    if text == "false":
        return False
    try:
        return float(text)
    except ValueError:
        return text


def _read_table(path):
    with open(path, newline="", encoding="utf-8") as file:
        return [{key: _cell(value) for key, value in row.items()} for row in csv.DictReader(file)]


def _read_solutions(path):
    """(unknown names, classes, points) of solutions.csv: class,<v>_re,<v>_im,... and
    possibly certified / certificate_note columns after them."""
    with open(path, newline="", encoding="utf-8") as file:
        rows = list(csv.reader(file))
    header, body = rows[0], rows[1:]
    unknowns = [header[k][:-3] for k in range(1, len(header) - 1, 2)
                if header[k].endswith("_re") and header[k + 1] == header[k][:-3] + "_im"]
    width = 2 * len(unknowns)
    classes = [int(row[0]) for row in body]
    points = [[complex(float(row[1 + 2 * j]), float(row[2 + 2 * j]))
               for j in range(len(unknowns))] for row in body if len(row) > width]
    if numpy is not None:
        points = numpy.array(points, dtype=complex).reshape(len(points), len(unknowns))
    return unknowns, classes, points


def _certified(summary, exit_code):
    if exit_code == EXIT_CODES["not_certified"]:
        return False
    trace = summary.get("trace_test")
    if isinstance(trace, dict) and "passed" in trace:
        return bool(trace["passed"])
    return None
