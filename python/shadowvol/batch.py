"""shadowvol batch: one shadowvol command over a part library, on this machine or a Dask cluster.

    python3 -m shadowvol.batch COMMAND INPUTS... --out DIR [command options]
                               [--workers N | --scheduler tcp://HOST:PORT] [--timeout S] [--force]

COMMAND is access, silhouettes, volume or render; INPUTS are STEP files, folders (searched
recursively for *.step / *.stp, any case) and list files (*.txt, *.lst, *.list: one path per line,
relative to the list's folder, '#' comments). Each input gets a folder DIR/<its path below the input
folder, or its name>/ with the command's outputs (the report as report.json, shapes as BREP text,
images as PNG: what the module's function returns, see OUTPUTS) and batch.json (input, content
hash, options, status, exit code, message, key figures, time, worker); DIR/summary.json and
DIR/summary.csv list every input. See docs/batch.md.

Scheduling is Dask's (distributed): by default an embedded local cluster of --workers processes
(one per core), or an existing cluster with --scheduler; the same tasks either way. A task runs one
input in a child process of the worker thread (`python3 -m shadowvol.batch --serve`, which imports
the module once and takes one input after another), so that --timeout can end it and a crash of
the command ends only that child; the child calls the module's function on the file (compute()).
Outputs are written to temporary names and renamed; batch.json is written
last, so a folder without it is redone. A worker that dies has its tasks run again elsewhere by
the scheduler (at most --retries more times: distributed.scheduler.allowed-failures, set for the
local cluster; an external scheduler keeps its own setting); a file whose task killed that many
workers is recorded as failed with the scheduler's message.

Exit codes: 0 every input done, 4 some failed or partial (see summary.json), 2 bad command line,
3 no input found or an input names nothing, 130 interrupted (Ctrl-C; the summary lists what was
recorded).
"""
import argparse
import csv
import ctypes
import hashlib
import io
import json
import os
import select
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import warnings

EXIT_OK, EXIT_USAGE, EXIT_INPUT, EXIT_PARTIAL, EXIT_TIMEOUT, EXIT_INTERRUPTED = 0, 2, 3, 4, 6, 130
STEP_SUFFIXES = (".step", ".stp")
LIST_SUFFIXES = (".txt", ".lst", ".list")
RECORD = "batch.json"
RECORD_VERSION = 1


# ---------------------------------------------------------------------------------------------
# The command on one file (the only place that knows the module's API: swap it here).

def compute(command, path, options):
    """Run `command` of the shadowvol module on the STEP file `path` with keyword `options`.
    Returns (outputs, report, partial, warnings): outputs maps file names to bytes."""
    import shadowvol
    result = getattr(shadowvol, command)(path, **options)
    report = result["report"]
    outputs = {"report.json": (json.dumps(report, indent=2, sort_keys=True) + "\n").encode()}
    if command == "access":
        outputs["part.brep"] = result["part"]["brep"].encode()
        outputs["part_faces.json"] = json_bytes({k: result["part"][k] for k in ("faces", "classes", "face_colors")})
        for i, line in enumerate(result["parting_lines"], 1):
            outputs["parting_lines_%d.brep" % i] = line["brep"].encode()
    elif command in ("silhouettes", "volume"):
        for i, light in enumerate(result["lights"], 1):
            outputs["light_%d.brep" % i] = light["brep"].encode()
            names = light.get("curves", light.get("faces"))
            outputs["light_%d.json" % i] = json_bytes({"name": light["name"], "names": names})
        if result.get("model"):
            outputs["model.brep"] = result["model"]["brep"].encode()
    elif command == "render":
        outputs["render.png"] = result["png"]
        if result.get("shadow_mask"):
            outputs["shadow_mask.png"] = result["shadow_mask"]
    return outputs, report, result["partial"], list(result["warnings"])


def figures(command, report):
    """The key figures of a report for the summary: faces, and what the command counts."""
    faces = report.get("faces")
    f = {"faces": len(faces) if isinstance(faces, list) else faces}
    if command == "access":
        f["pieces"] = report.get("stats", {}).get("pieces")
        f["accessible_area"], f["total_area"] = report.get("accessible_area"), report.get("total_area")
        if f["accessible_area"] is not None and f["total_area"]:
            f["accessible_percent"] = round(100.0 * f["accessible_area"] / f["total_area"], 2)
    elif command in ("silhouettes", "volume"):
        key = "curves" if command == "silhouettes" else "surfaces"
        f[key] = sum(len(light.get(key, [])) for light in report.get("lights", []))
    elif command == "render":
        f["size"] = "x".join(str(v) for v in report.get("camera", {}).get("size", []))
    return {k: v for k, v in f.items() if v is not None}


def json_bytes(value):
    return (json.dumps(value, indent=2, sort_keys=True) + "\n").encode()


# ---------------------------------------------------------------------------------------------
# Command line.

def parser():
    p = argparse.ArgumentParser(prog="shadowvol batch", description="One shadowvol command over many STEP files "
                                "(docs/batch.md).")
    p.add_argument("command", choices=("access", "silhouettes", "volume", "render"))
    p.add_argument("inputs", nargs="+", metavar="INPUT", help="STEP files, folders (recursive *.step, *.stp) or list files (*.txt, *.lst, *.list)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (one folder per input, summary.json, summary.csv)")
    g = p.add_argument_group("cluster")
    g.add_argument("--workers", type=int, default=os.cpu_count() or 1, metavar="N", help="local worker processes (default: one per core)")
    g.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler (tcp://host:port) instead of the local cluster")
    g.add_argument("--timeout", type=float, metavar="S", help="seconds for one input (its child process is killed; status failed, exit code 6)")
    g.add_argument("--retries", type=int, default=2, metavar="K", help="times a task is run again after the worker running it died (default 2)")
    g.add_argument("--force", action="store_true", help="redo inputs that already have a matching batch.json")
    g.add_argument("--retry-failed", action="store_true", help="redo the inputs recorded as failed")
    g.add_argument("--quiet", action="store_true", help="no progress line")
    c = p.add_argument_group("command options (as the shadowvol command's)")
    c.add_argument("--dir", action="append", dest="dirs", metavar="X,Y,Z", help="access: direction of access (repeatable)")
    c.add_argument("--mould", action="store_true", help="access: two-part mould")
    c.add_argument("--search", action="store_true", help="access: search the direction")
    c.add_argument("--light", action="append", dest="lights", metavar="SPEC", help="dir:X,Y,Z or point:X,Y,Z (repeatable)")
    c.add_argument("--scene", metavar="FILE")
    c.add_argument("--clip-box", metavar="X0,Y0,Z0,X1,Y1,Z1")
    c.add_argument("--with-model", action="store_true")
    c.add_argument("--size", metavar="WxH")
    c.add_argument("--eye", metavar="X,Y,Z")
    c.add_argument("--target", metavar="X,Y,Z")
    c.add_argument("--up", metavar="X,Y,Z")
    c.add_argument("--fov", type=float)
    c.add_argument("--volumes", metavar="MODE")
    c.add_argument("--shadow-mask", action="store_true")
    c.add_argument("--no-shadows", action="store_true")
    c.add_argument("--tol", type=float)
    c.add_argument("--threads", type=int, default=1, help="threads of one input (default 1: the workers are the parallelism)")
    c.add_argument("--face-timeout", type=float)
    return p


# Which command takes which option (the module's keyword names).
COMMAND_OPTIONS = {
    "access": ("dirs", "mould", "search"),
    "silhouettes": ("lights", "scene"),
    "volume": ("lights", "scene", "clip_box", "with_model"),
    "render": ("lights", "scene", "size", "eye", "target", "up", "fov", "volumes", "shadow_mask", "no_shadows"),
}
COMMON_OPTIONS = ("tol", "threads", "face_timeout")
DEFAULTS = {"mould": False, "search": False, "with_model": False, "shadow_mask": False, "no_shadows": False}


def command_options(args):
    """The module keywords of args; an option the command does not take is a usage error."""
    allowed = COMMAND_OPTIONS[args.command] + COMMON_OPTIONS
    options = {}
    for name in set(sum(COMMAND_OPTIONS.values(), ())) | set(COMMON_OPTIONS):
        value = getattr(args, name)
        if value is None or value == DEFAULTS.get(name):
            continue
        if name not in allowed:
            flag = {"dirs": "dir", "lights": "light"}.get(name, name).replace("_", "-")
            raise UsageError("--%s is not an option of %s" % (flag, args.command))
        options[name] = value
    return options


class UsageError(Exception):
    pass


class InputError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# Inputs: (absolute path, output folder relative to --out).

def is_step_name(name):
    return name.lower().endswith(STEP_SUFFIXES)


def folder_inputs(root):
    found = []
    for here, dirs, files in os.walk(root, onerror=None, followlinks=False):
        dirs.sort()
        for name in sorted(files):
            if is_step_name(name):
                path = os.path.join(here, name)
                found.append((os.path.abspath(path), os.path.relpath(path, root)))
    return found


def list_inputs(list_file):
    base = os.path.dirname(os.path.abspath(list_file))
    try:
        with open(list_file, encoding="utf-8") as f:
            lines = [ln.strip() for ln in f]
    except OSError as e:
        raise InputError("%s: cannot read the list: %s" % (list_file, e.strerror))
    found = []
    for line in lines:
        if line and not line.startswith("#"):
            found += expand(os.path.join(base, line), from_list=True)
    return found


def expand(arg, from_list=False):
    if os.path.isdir(arg):
        return folder_inputs(arg)
    if not from_list and arg.lower().endswith(LIST_SUFFIXES) and os.path.isfile(arg):
        return list_inputs(arg)
    if not os.path.lexists(arg):
        raise InputError("%s: no such file or folder" % arg)
    return [(os.path.abspath(arg), os.path.basename(arg))]


def collect_inputs(args):
    """Every input once, in order; two inputs that would share an output folder are an error."""
    seen, by_out, out = set(), {}, []
    for arg in args:
        for path, rel in expand(arg):
            if path in seen:
                continue
            seen.add(path)
            if rel in ("summary.json", "summary.csv"):
                raise InputError("%s: its output folder would be the summary %s (rename it or give its folder)" % (path, rel))
            if rel in by_out:
                raise InputError("%s and %s would both write %s (give their common folder instead)" % (by_out[rel], path, rel))
            by_out[rel] = path
            out.append((path, rel))
    return out


def file_hash(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return "sha256:" + h.hexdigest()


def options_key(command, options):
    """What an output depends on besides the input: the command, its options, the module's version."""
    from . import __version__
    return {"command": command, "options": options, "version": __version__}


# ---------------------------------------------------------------------------------------------
# One input on a worker: a child process runs compute(); the worker writes batch.json.

def write_atomic(path, data):
    tmp = "%s.tmp-%d" % (path, os.getpid())
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def remove_outputs(folder, keep=()):
    """Remove the files of an earlier run (and temporary files of a killed one) except `keep`."""
    for name in os.listdir(folder):
        if name not in keep:
            try:
                os.remove(os.path.join(folder, name))
            except OSError:
                pass


def worker_name():
    try:
        from distributed import get_worker
        return get_worker().address
    except (ImportError, ValueError):
        return "%s:%d" % (socket.gethostname(), os.getpid())


RUNNING = ".running"  # while an input runs: the worker's host, pid and address (removed with the run)


def run_task(spec):
    """Run one input (spec: path, rel, out, command, options, timeout, retries) and record it."""
    start = time.time()
    folder = os.path.join(spec["out"], spec["rel"])
    record = {"record_version": RECORD_VERSION, "input": spec["path"], "output": spec["rel"], "hash": None,
              "key": spec["key"], "status": "failed", "exit_code": None, "message": "", "warnings": [],
              "figures": {}, "outputs": {}, "worker": worker_name(), "attempts": 0}
    os.makedirs(folder, exist_ok=True)
    remove_outputs(folder)  # batch.json first of all: a folder without it is redone
    write_atomic(os.path.join(folder, RUNNING), ("%s %d %s\n" % (socket.gethostname(), os.getpid(), record["worker"])).encode())
    try:
        record["hash"] = file_hash(spec["path"])
    except OSError as e:
        record.update(exit_code=EXIT_INPUT, message="shadowvol: %s: cannot read the file: %s" % (spec["path"], e.strerror))
    else:
        run_child(spec, folder, record)
    record["seconds"] = round(time.time() - start, 3)
    write_atomic(os.path.join(folder, RECORD), json_bytes(record))
    remove_outputs(folder, keep=set(record["outputs"]) | {RECORD})
    return record


class Runner:
    """The child process of one worker thread (`python3 -m shadowvol.batch --serve`): it imports the
    module once, then runs one input per request (a JSON line on its stdin) and answers on a pipe of
    its own (a JSON line; the command may print on stdout). A child that timed out is killed; one
    that died is started again for the next request. It ends with its worker (die_with_parent)."""

    def __init__(self):
        self.proc = None

    def start(self):
        package_parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [package_parent, os.environ.get("PYTHONPATH")])))
        read_fd, write_fd = os.pipe()
        self.errors = tempfile.TemporaryFile()
        self.proc = subprocess.Popen([sys.executable, "-m", "shadowvol.batch", "--serve", str(write_fd), str(os.getpid())],
                                     stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self.errors,
                                     pass_fds=(write_fd,), env=env)
        os.close(write_fd)
        self.answers = os.fdopen(read_fd, "rb")
        return self.answer(120) == {"ready": True}  # the module imported (outside any --timeout)

    def stop(self):
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.answers.close()
            self.errors.close()
            self.proc = None

    def answer(self, timeout):
        """The child's next line as a dict; 'timeout'; None when the child ended."""
        ready, _, _ = select.select([self.answers], [], [], timeout)
        if not ready:
            return "timeout"
        line = self.answers.readline()
        return json.loads(line) if line.endswith(b"\n") else None

    def run(self, request, timeout):
        if (self.proc is None or self.proc.poll() is not None) and not (self.stop() or self.start()):
            return None
        try:
            self.proc.stdin.write((json.dumps(request) + "\n").encode())
            self.proc.stdin.flush()
        except OSError:
            return None
        result = self.answer(timeout)
        if result == "timeout":
            self.stop()
        return result

    def death(self):
        """How the child ended: its signal or exit code and its last line on stderr; then it is gone."""
        if self.proc is None:
            return None, "not started"
        if self.proc.poll() is None:  # alive but not answering (e.g. a broken pipe): ended here
            self.proc.kill()
        code = self.proc.wait()
        self.errors.seek(0)
        last = (self.errors.read().decode(errors="replace").strip().splitlines() or [""])[-1]
        self.stop()
        how = "signal %d" % -code if code is not None and code < 0 else "exit code %s" % code
        return code, how + (": " + last if last else "")


THREAD = threading.local()  # the worker thread's Runner


def run_child(spec, folder, record):
    """compute() in the worker thread's Runner (killed after spec['timeout'] seconds); a child that
    dies without an answer is started and asked again up to spec['retries'] times."""
    runner = getattr(THREAD, "runner", None) or Runner()
    THREAD.runner = runner
    request = {"path": spec["path"], "command": spec["command"], "options": spec["options"], "folder": folder}
    for attempt in range(1, spec["retries"] + 2):
        record["attempts"] = attempt
        result = runner.run(request, spec["timeout"])
        if result == "timeout":
            remove_outputs(folder, keep=(RUNNING,))
            record.update(exit_code=EXIT_TIMEOUT, message="shadowvol: %s: timed out after %g s (--timeout)" % (spec["path"], spec["timeout"]))
            return
        if isinstance(result, dict):
            record.update(result)
            return
        remove_outputs(folder, keep=(RUNNING,))
        code, how = runner.death()
        record.update(exit_code=code, message="shadowvol: %s: the command's process ended (%s), %d time(s)" % (spec["path"], how, attempt))


def die_with_parent(parent):
    """The child ends when the worker that started it does (Linux prctl PR_SET_PDEATHSIG)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:
        sys.exit(1)


def run_one(request):
    """One input in the child: outputs into its folder; the result for batch.json."""
    import shadowvol
    folder = request["folder"]
    result = {"status": "failed", "exit_code": 1, "message": "", "warnings": [], "figures": {}, "outputs": {}}
    try:
        try:
            outputs, report, partial, lines = compute(request["command"], request["path"], request["options"])
        except shadowvol.Error as e:
            result.update(exit_code=getattr(e, "exit_code", 1), message=str(e))
        else:
            for name, data in outputs.items():
                write_atomic(os.path.join(folder, name), data)
            result.update(status="partial" if partial else "done", exit_code=EXIT_PARTIAL if partial else EXIT_OK,
                          message="\n".join(lines), warnings=lines, figures=figures(request["command"], report),
                          outputs={n: {"bytes": len(d), "sha256": hashlib.sha256(d).hexdigest()} for n, d in outputs.items()})
    except Exception as e:  # a failure of the call itself (e.g. a bad option value): the input's failure
        result.update(exit_code=1, message="shadowvol: %s: %s: %s" % (request["path"], type(e).__name__, e))
    if result["status"] == "failed":
        remove_outputs(folder, keep=(RUNNING,))
    return result


def serve_main(answer_fd, parent):
    """--serve FD PARENT: requests on stdin, one JSON answer line each on FD."""
    die_with_parent(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C on the terminal is the client's; this child ends with its worker
    answers = os.fdopen(answer_fd, "wb")

    def say(value):
        answers.write((json.dumps(value) + "\n").encode())
        answers.flush()

    import shadowvol  # noqa: F401 (once, before the first request)
    say({"ready": True})
    for line in sys.stdin:
        say(run_one(json.loads(line)))
    return 0


# ---------------------------------------------------------------------------------------------
# The client: what to run, the cluster, progress, summary.

def recorded(folder, digest, key):
    """The batch.json of an earlier run when it matches the input's hash and the options and its
    outputs are all there with their sizes; else None."""
    try:
        with open(os.path.join(folder, RECORD)) as f:
            record = json.load(f)
    except (OSError, ValueError):
        return None
    if record.get("record_version") != RECORD_VERSION or record.get("hash") != digest or record.get("key") != key:
        return None
    for name, info in record.get("outputs", {}).items():
        try:
            if os.path.getsize(os.path.join(folder, name)) != info["bytes"]:
                return None
        except OSError:
            return None
    return record


def plan(inputs, out, key, args, options):
    """(specs to run, records kept from an earlier run by output folder)."""
    todo, kept = [], {}
    for path, rel in inputs:
        try:
            digest = file_hash(path)
        except OSError:
            digest = None
        # (an input still unreadable matches a record made when it was unreadable: hash None)
        record = None if args.force else recorded(os.path.join(out, rel), digest, key)
        if record is not None and not (args.retry_failed and record["status"] == "failed"):
            kept[rel] = record
            continue
        todo.append({"path": path, "rel": rel, "out": out, "command": args.command, "options": options,
                     "key": key, "timeout": args.timeout, "retries": args.retries})
    return todo, kept


def start_client(args):
    """A Dask client on --scheduler, or on a local cluster of --workers processes (loopback)."""
    import logging
    import dask
    from distributed import Client, LocalCluster
    if args.scheduler:
        return Client(args.scheduler, timeout="20s"), None
    dask.config.set({"distributed.scheduler.allowed-failures": args.retries})
    # Its HTTP server (no dashboard) listens on 127.0.0.1, port 8787 or any free one: no warning.
    warnings.filterwarnings("ignore", message="Port 8787 is already in use")
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=logging.ERROR)
    return Client(cluster), cluster


def lost_record(spec, error):
    """The record of a task the cluster gave up on (KilledWorker: it killed --retries + 1 workers)."""
    name = type(error).__name__
    if name == "KilledWorker":  # the scheduler's allowed-failures (ours for the local cluster), exceeded
        allowed = error.allowed_failures if isinstance(getattr(error, "allowed_failures", None), int) else spec["retries"]
        last = getattr(getattr(error, "last_worker", None), "address", None)
        what = "its task killed %d worker processes (KilledWorker%s)" % (allowed + 1, ", the last " + last if last else "")
    else:
        what = "the task failed: %s: %s" % (name, error)
    record = {"record_version": RECORD_VERSION, "input": spec["path"], "output": spec["rel"], "hash": None,
              "key": spec["key"], "status": "failed", "exit_code": None, "message": "shadowvol: %s: %s" % (spec["path"], what),
              "warnings": [], "figures": {}, "outputs": {}, "worker": None, "attempts": spec["retries"] + 1}
    try:
        record["hash"] = file_hash(spec["path"])
    except OSError:
        pass
    folder = os.path.join(spec["out"], spec["rel"])
    os.makedirs(folder, exist_ok=True)
    remove_outputs(folder)
    write_atomic(os.path.join(folder, RECORD), json_bytes(record))
    return record


class Progress:
    """done / failed / running, files per minute and the estimate, on one terminal line."""

    def __init__(self, total, quiet):
        self.total, self.start, self.done, self.failed = total, time.time(), 0, 0
        self.interrupted = False
        self.tty = not quiet and sys.stderr.isatty()

    def count(self, record):
        if record["status"] == "failed":
            self.failed += 1
        else:
            self.done += 1

    def line(self, running):
        finished = self.done + self.failed
        minutes = max(time.time() - self.start, 1e-6) / 60
        rate = finished / minutes
        eta = (self.total - finished) / rate * 60 if rate > 0 else None
        return "batch: %d/%d done %d failed %d running %d  %.1f files/min  ETA %s" % (
            finished, self.total, self.done, self.failed, running, rate, "%.0f s" % eta if eta is not None else "-")

    def show(self, running):
        if self.tty:
            sys.stderr.write("\r\033[K" + self.line(running))
            sys.stderr.flush()


def run_all(client, todo, args):
    """Submit every spec, collect the records as they finish (by output folder)."""
    from distributed import wait
    from shadowvol import batch  # not __main__ (python3 -m): the workers import the task by name
    futures = {client.submit(batch.run_task, spec, key="shadowvol-batch-%d-%s" % (i, hashlib.sha1(spec["rel"].encode()).hexdigest()[:12]),
                             pure=False): spec for i, spec in enumerate(todo)}
    progress, records, pending = Progress(len(todo), args.quiet), {}, set(futures)
    nthreads = sum(client.nthreads().values()) or 1
    while pending:
        try:
            finished, pending = wait(pending, timeout=1, return_when="FIRST_COMPLETED")
        except TimeoutError:  # nothing finished within the second: refresh the line
            finished = ()
        except KeyboardInterrupt:  # Ctrl-C: the summary of what is recorded so far, exit 130
            progress.interrupted = True
            break
        for fut in finished:
            spec = futures[fut]
            try:
                record = fut.result()
            except Exception as e:  # KilledWorker, or the task itself failed
                record = lost_record(spec, e)
            records[spec["rel"]] = record
            progress.count(record)
        progress.show(min(len(pending), nthreads))
    if progress.tty:
        sys.stderr.write("\n")
    return records, progress


SUMMARY_FIELDS = ("input", "output", "hash", "status", "exit_code", "message", "figures", "seconds", "worker", "run")


def write_summary(out, inputs, records, kept):
    rows = []
    for path, rel in inputs:
        record = records.get(rel) or kept.get(rel)
        if record is None:
            continue
        row = {k: record.get(k) for k in SUMMARY_FIELDS if k != "run"}
        row["run"] = "ran" if rel in records else "skipped"
        rows.append(row)
    write_atomic(os.path.join(out, "summary.json"), json_bytes(rows))
    text = io.StringIO()
    w = csv.writer(text, lineterminator="\n")
    w.writerow(SUMMARY_FIELDS)
    for row in rows:
        w.writerow([";".join("%s=%s" % kv for kv in sorted(row["figures"].items())) if k == "figures"
                    else ("" if row[k] is None else row[k]) for k in SUMMARY_FIELDS])
    write_atomic(os.path.join(out, "summary.csv"), text.getvalue().encode())
    return rows


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--serve"]:
        return serve_main(int(argv[1]), int(argv[2]))
    try:
        args = parser().parse_args(argv)
        options = command_options(args)
        if args.workers < 1 or args.retries < 0 or (args.timeout is not None and args.timeout <= 0):
            raise UsageError("--workers must be at least 1, --retries not negative, --timeout positive")
    except UsageError as e:
        print("shadowvol batch: %s" % e, file=sys.stderr)
        return EXIT_USAGE
    try:
        inputs = collect_inputs(args.inputs)
    except InputError as e:
        print("shadowvol batch: %s" % e, file=sys.stderr)
        return EXIT_INPUT
    if not inputs:
        print("shadowvol batch: no STEP file (*.step, *.stp) in %s" % " ".join(args.inputs), file=sys.stderr)
        return EXIT_INPUT
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    todo, kept = plan(inputs, out, options_key(args.command, options), args, options)
    records, progress = {}, Progress(0, True)
    if todo:
        client, cluster = start_client(args)
        try:
            records, progress = run_all(client, todo, args)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    rows = write_summary(out, inputs, records, kept)
    failed = sum(1 for r in rows if r["status"] != "done")
    print("shadowvol batch: %d inputs: %d ran, %d skipped (done before), %d failed or partial%s; %s"
          % (len(inputs), len(records), len(kept), failed, ", interrupted: %d not run" % (len(inputs) - len(rows))
             if progress.interrupted else "", os.path.join(out, "summary.json")), file=sys.stderr)
    if progress.interrupted:
        return EXIT_INTERRUPTED
    return EXIT_PARTIAL if failed else EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
