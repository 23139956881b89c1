# shadowvol.batch (ctest label "batch"): a local Dask cluster of 2 worker processes (loopback) over
# the samples and the real parts (SV_SHARED_STEP_DIR), against the module's function called on each
# file alone in this process (the serial run, saved by the fixture `serial`); a rerun that does
# nothing; a worker killed mid-run, a worker killed each time it runs an input, the child of a
# worker killed mid-run; a folder of unreadable and non-STEP files, list files,
# --timeout and usage errors; access, volume and render over one sample; --scheduler to a
# dask-scheduler and dask-worker started by the test.
# Usage: batch_test.py serial|cluster|kill|killer|crash|commands|external|inputs SAMPLES_DIR WORK_DIR SHARED_STEP_DEFAULT SHADOWVOL_EXE
#        (PYTHONPATH: the folder holding the package shadowvol)
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import shadowvol

MODE, SAMPLES, WORK, SHARED_DEFAULT, EXE = sys.argv[1:2] + [os.path.abspath(a) for a in sys.argv[2:6]]
SHARED = os.path.abspath(os.environ.get("SV_SHARED_STEP_DIR") or SHARED_DEFAULT)
LIGHT = "dir:0.3,0.4,-1"  # silhouettes of one fixed light: the cheapest command (about 30 s for every file, serial)
SERIAL = os.path.join(WORK, "serial")
SKIPPED = 77  # ctest SKIP_RETURN_CODE
BATCH = [sys.executable, "-m", "shadowvol.batch", "silhouettes", "--light", LIGHT]


def step_files(folder):
    return sorted(os.path.join(folder, n) for n in os.listdir(folder) if n.lower().endswith((".step", ".stp")))


def inputs():
    """(folders given to the batch, files they hold): the samples, and the real parts when present."""
    folders = [SAMPLES]
    if os.path.isdir(SHARED):
        folders.append(SHARED)
    else:
        print("batch_test: %s is absent: the real parts are skipped (set SV_SHARED_STEP_DIR)" % SHARED)
    return folders, [f for d in folders for f in step_files(d)]


def comparable_report(report):
    """The report without what differs between two runs of the same file: timings, and the command
    line and access's parting_lines_file (the module names its temporary files there)."""
    if isinstance(report, dict):
        return {k: comparable_report(v) for k, v in report.items() if k not in ("timing_ms", "command_line", "parting_lines_file")}
    if isinstance(report, list):
        return [comparable_report(v) for v in report]
    return report


def serial():
    """The oracle: shadowvol.silhouettes on each file alone, its shapes and report saved."""
    shutil.rmtree(SERIAL, ignore_errors=True)
    _, files = inputs()
    for path in files:
        folder = os.path.join(SERIAL, os.path.basename(path))
        os.makedirs(folder)
        try:
            r = shadowvol.silhouettes(path, LIGHT, threads=1)
            expected = {"status": "partial" if r["partial"] else "done",
                        "report": comparable_report(r["report"]), "shapes": len(r["lights"])}
            for i, light in enumerate(r["lights"], 1):
                with open(os.path.join(folder, "light_%d.brep" % i), "w") as f:
                    f.write(light["brep"])
        except shadowvol.Error as e:
            expected = {"status": "failed", "exit_code": e.exit_code, "message": str(e)}
        with open(os.path.join(folder, "expected.json"), "w") as f:
            json.dump(expected, f)
        print("serial: %s: %s" % (path, expected["status"]))
    if any(os.path.basename(p) == "bug29241.stp" for p in files):
        with open(os.path.join(SERIAL, "bug29241.stp", "expected.json")) as f:
            check(json.load(f)["status"] == "failed", "bug29241.stp fails when run alone")


def check(ok, what):
    if not ok:
        raise AssertionError(what)
    print("ok: " + what)


def summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        rows = json.load(f)
    with open(os.path.join(out, "summary.csv")) as f:
        csv_rows = list(csv.DictReader(f))
    check([r["input"] for r in csv_rows] == [r["input"] for r in rows] and
          [r["status"] for r in csv_rows] == [r["status"] for r in rows], "summary.csv lists what summary.json does")
    return {os.path.basename(r["input"]): r for r in rows}


def summary_rows(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def same_as_serial(out, files):
    """Every input's outputs in `out` against the serial run of that file alone."""
    rows = summary(out)
    check(sorted(rows) == sorted(os.path.basename(p) for p in files), "one summary row per input (%d)" % len(files))
    for path in files:
        name = os.path.basename(path)
        with open(os.path.join(SERIAL, name, "expected.json")) as f:
            want = json.load(f)
        row, folder = rows[name], os.path.join(out, name)
        check(row["status"] == want["status"], "%s: status %s (serial: %s)" % (name, row["status"], want["status"]))
        if want["status"] == "failed":
            check(row["exit_code"] == want["exit_code"] and row["message"] == want["message"],
                  "%s: the recorded failure is the serial run's: exit %s, %s" % (name, row["exit_code"], row["message"]))
            check(sorted(os.listdir(folder)) == ["batch.json"], "%s: no output beside batch.json" % name)
            continue
        with open(os.path.join(folder, "report.json")) as f:
            check(comparable_report(json.load(f)) == want["report"], "%s: report.json is the serial run's (timings aside)" % name)
        for i in range(1, want["shapes"] + 1):
            with open(os.path.join(folder, "light_%d.brep" % i), "rb") as a, open(os.path.join(SERIAL, name, "light_%d.brep" % i), "rb") as b:
                check(a.read() == b.read(), "%s: light_%d.brep is byte-identical to the serial run's" % (name, i))


def tree_state(out):
    """Every file of `out` but the summary, with its size and modification time."""
    state = {}
    for here, _, names in os.walk(out):
        for n in names:
            p = os.path.join(here, n)
            if not n.startswith("summary."):
                st = os.stat(p)
                state[os.path.relpath(p, out)] = (st.st_size, st.st_mtime_ns)
    return state


def run_batch(args, timeout=110):
    start = time.time()
    p = subprocess.run(BATCH + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    print("batch %s: exit %d in %.1f s: %s" % (" ".join(args), p.returncode, time.time() - start, p.stderr.strip()[-300:]))
    return p


def cluster():
    folders, files = inputs()
    out = os.path.join(WORK, "cluster")
    shutil.rmtree(out, ignore_errors=True)
    p = run_batch(folders + ["--out", out, "--workers", "2"])
    failing = any(json.load(open(os.path.join(SERIAL, os.path.basename(f), "expected.json")))["status"] != "done" for f in files)
    check(p.returncode == (4 if failing else 0), "exit code %d (4 when an input failed)" % p.returncode)
    same_as_serial(out, files)
    workers = {r["worker"] for r in summary(out).values()}
    check(len(workers) == 2, "both workers ran inputs (%s)" % sorted(workers))
    before = tree_state(out)
    p = run_batch(folders + ["--out", out, "--workers", "2"])
    rows = summary(out)
    check(all(r["run"] == "skipped" for r in rows.values()), "a rerun skips every input")
    check(tree_state(out) == before, "a rerun touches no output (%d files)" % len(before))
    same_as_serial(out, files)


def children(pid):
    """The processes whose parent is `pid`: {pid: command line}."""
    found = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open("/proc/%s/stat" % entry) as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
                with open("/proc/%s/cmdline" % entry, "rb") as f:
                    cmdline = f.read().replace(b"\0", b" ").decode(errors="replace")
            except (OSError, ValueError, IndexError):
                continue
            if ppid == pid:
                found[int(entry)] = cmdline
    return found


def running(out):
    """{worker pid: input} from the .running files of the inputs being run (host pid address)."""
    found = {}
    for here, _, names in os.walk(out):
        if ".running" in names:
            try:
                with open(os.path.join(here, ".running")) as f:
                    found[int(f.read().split()[1])] = os.path.relpath(here, out)
            except (OSError, ValueError, IndexError):
                pass
    return found


def kill():
    """SIGKILL one worker process while it runs an input; every input still ends as the serial run."""
    folders, files = inputs()
    out = os.path.join(WORK, "kill")
    shutil.rmtree(out, ignore_errors=True)
    batch = subprocess.Popen(BATCH + folders + ["--out", out, "--workers", "2"], stderr=subprocess.PIPE, text=True)
    killed, deadline = None, time.time() + 60
    while killed is None and time.time() < deadline and batch.poll() is None:
        time.sleep(0.2)
        done = sum(1 for n in os.listdir(out) if os.path.exists(os.path.join(out, n, "batch.json"))) if os.path.isdir(out) else 0
        if done < 1:
            continue
        workers = [pid for pid, cmd in children(batch.pid).items() if "spawn_main" in cmd]
        for pid, name in running(out).items():
            if pid in workers:
                os.kill(pid, signal.SIGKILL)
                killed = pid
                print("killed worker %d while it ran %s (%d inputs recorded)" % (pid, name, done))
                break
    check(killed is not None, "a worker process was killed while running an input")
    _, err = batch.communicate(timeout=110)
    print(err.strip()[-300:])
    check(batch.returncode in (0, 4), "the batch ends normally after the kill (exit %d)" % batch.returncode)
    rows = summary(out)
    for r in rows.values():
        check(r["status"] in ("done", "failed") and (r["status"] == "done" or r["message"]),
              "%s: %s %s" % (os.path.basename(r["input"]), r["status"], r["message"]))
    same_as_serial(out, files)


def start_slow_and_torus(test, extra):
    """The batch over linkrods.step (about 15 s) and torus_sphere.step, 2 workers, started into
    WORK/test: (linkrods' path, the output folder, the batch process); the test is skipped (exit
    SKIPPED, ctest's SKIP_RETURN_CODE) when the real parts are absent."""
    slow = os.path.join(SHARED, "linkrods.step")
    out = os.path.join(WORK, test)
    if not os.path.isfile(slow):
        print("batch_test: %s is absent: the %s test is skipped (set SV_SHARED_STEP_DIR)" % (slow, test))
        sys.exit(SKIPPED)
    shutil.rmtree(out, ignore_errors=True)
    torus = os.path.join(SAMPLES, "torus_sphere.step")
    return slow, out, subprocess.Popen(BATCH + [slow, torus, "--out", out, "--workers", "2"] + extra, stderr=subprocess.PIPE, text=True)


def killer():
    """An input whose task kills its worker every time (this test kills whichever worker runs
    linkrods.step, the slowest part): after --retries 1, that is twice, it is recorded as failed with
    the scheduler's reason, and the other input is done."""
    slow, out, batch = start_slow_and_torus("killer", ["--retries", "1"])
    kills, deadline = set(), time.time() + 90
    while batch.poll() is None and time.time() < deadline:
        time.sleep(0.2)
        workers = [pid for pid, cmd in children(batch.pid).items() if "spawn_main" in cmd]
        for pid, name in running(out).items():
            if name == "linkrods.step" and pid in workers and pid not in kills:
                os.kill(pid, signal.SIGKILL)
                kills.add(pid)
                print("killed worker %d while it ran %s" % (pid, slow))
    _, err = batch.communicate(timeout=60)
    print(err.strip()[-300:])
    rows = summary(out)
    check(len(kills) == 2, "the workers running linkrods.step were killed twice (%d)" % len(kills))
    r = rows["linkrods.step"]
    check(r["status"] == "failed" and "killed 2 worker processes" in r["message"], "linkrods.step: %s" % r["message"])
    check(sorted(os.listdir(os.path.join(out, "linkrods.step"))) == ["batch.json"], "linkrods.step: no output but batch.json")
    check(rows["torus_sphere.step"]["status"] == "done", "torus_sphere.step: done")
    check(batch.returncode == 4, "exit 4: an input failed")


def crash():
    """The child running linkrods.step dies (SIGKILL, as a crash of the command would end it): the
    worker starts another and runs the input again (attempt 2), with the serial run's result."""
    slow, out, batch = start_slow_and_torus("crash", [])
    killed, deadline = None, time.time() + 60
    while killed is None and batch.poll() is None and time.time() < deadline:
        time.sleep(0.5)
        for pid, name in running(out).items():
            serving = [c for c, cmd in children(pid).items() if "shadowvol.batch --serve" in cmd]
            if name == "linkrods.step" and serving:
                time.sleep(1)  # into the solving (linkrods.step takes about 15 s)
                os.kill(serving[0], signal.SIGKILL)
                killed = serving[0]
                print("killed the child %d of worker %d while it ran linkrods.step" % (killed, pid))
    check(killed is not None, "the child running linkrods.step was killed")
    _, err = batch.communicate(timeout=110)
    print(err.strip()[-300:])
    with open(os.path.join(out, "linkrods.step", "batch.json")) as f:
        record = json.load(f)
    check(record["status"] == "done" and record["attempts"] == 2, "linkrods.step: done at attempt %d" % record["attempts"])
    with open(os.path.join(out, "linkrods.step", "light_1.brep"), "rb") as a, open(os.path.join(SERIAL, "linkrods.step", "light_1.brep"), "rb") as b:
        check(a.read() == b.read(), "linkrods.step: light_1.brep is byte-identical to the serial run's")
    check(batch.returncode == 0, "exit 0: both inputs done")


def commands():
    """access, volume and render over one sample (1 worker): each output the module's function
    returns for that file, called here alone, byte for byte (the report: timings aside)."""
    torus = os.path.join(SAMPLES, "torus_sphere.step")
    cases = (("access", ["--dir", "0,0,1"], lambda: shadowvol.access(torus, "0,0,1", threads=1)),
             ("volume", ["--light", LIGHT, "--with-model"], lambda: shadowvol.volume(torus, LIGHT, with_model=True, threads=1)),
             ("render", ["--light", LIGHT, "--size", "64x48"], lambda: shadowvol.render(torus, LIGHT, size="64x48", threads=1)))
    for command, options, call in cases:
        out = os.path.join(WORK, "command_" + command)
        shutil.rmtree(out, ignore_errors=True)
        p = subprocess.run([sys.executable, "-m", "shadowvol.batch", command, torus, "--out", out, "--workers", "1"] + options,
                           stderr=subprocess.PIPE, text=True, timeout=100)
        check(p.returncode == 0, "%s: exit 0 (%s)" % (command, p.stderr.strip()[-200:]))
        r, folder = call(), os.path.join(out, "torus_sphere.step")
        expected = {"access": lambda: [("part.brep", r["part"]["brep"].encode())] +
                    [("parting_lines_%d.brep" % i, l["brep"].encode()) for i, l in enumerate(r["parting_lines"], 1)],
                    "volume": lambda: [("light_%d.brep" % i, l["brep"].encode()) for i, l in enumerate(r["lights"], 1)] +
                    [("model.brep", r["model"]["brep"].encode())],
                    "render": lambda: [("render.png", r["png"])]}[command]()
        for name, data in expected:
            with open(os.path.join(folder, name), "rb") as f:
                check(f.read() == data, "%s: %s is the module's output for the file alone" % (command, name))
        with open(os.path.join(folder, "report.json")) as f:
            check(comparable_report(json.load(f)) == comparable_report(r["report"]), "%s: report.json (timings aside)" % command)
        row = summary(out)["torus_sphere.step"]
        check(row["status"] == "done" and row["figures"].get("faces") == 8, "%s: done, 8 faces in the figures (%s)" % (command, row["figures"]))


def external():
    """--scheduler: a dask-scheduler and a dask-worker of 2 processes started here on loopback (as
    a cluster runs them), over the samples: the serial run's outputs, from both workers."""
    work = os.path.join(WORK, "external")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    address_file = os.path.join(work, "scheduler.json")
    logs = open(os.path.join(work, "cluster.log"), "w")
    procs = [subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", address_file], stdout=logs, stderr=logs)]
    try:
        procs.append(subprocess.Popen(["dask-worker", "--scheduler-file", address_file, "--nworkers", "2", "--nthreads", "1",
                                       "--no-dashboard", "--host", "127.0.0.1", "--local-directory", work], stdout=logs, stderr=logs))
        deadline = time.time() + 60
        while not os.path.exists(address_file) and time.time() < deadline:
            time.sleep(0.2)
        with open(address_file) as f:
            address = json.load(f)["address"]
        check(address.startswith("tcp://127.0.0.1:"), "the scheduler listens on loopback (%s)" % address)
        from distributed import Client
        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        out = os.path.join(work, "out")
        p = run_batch([SAMPLES, "--out", out, "--scheduler", address])
        check(p.returncode == 0, "exit 0 through --scheduler")
        same_as_serial(out, step_files(SAMPLES))
        workers = {r["worker"] for r in summary(out).values()}
        check(len(workers) == 2, "both dask-worker processes ran inputs (%s)" % sorted(workers))
    finally:
        for proc in reversed(procs):
            proc.terminate()
            proc.wait(timeout=30)


def inputs_folder():
    """A folder tree with copies of samples, a garbage .step, an empty .stp, a dangling link, an
    unreadable copy and files that are not STEP."""
    root = os.path.join(WORK, "inputs_in")
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(os.path.join(root, "sub", "deeper"))
    os.makedirs(os.path.join(root, "folder.step"))  # a folder with a STEP name: searched, not an input
    shutil.copy(os.path.join(SAMPLES, "pawn.step"), os.path.join(root, "sub", "deeper", "pawn.step"))
    shutil.copy(os.path.join(SAMPLES, "torus_sphere.step"), os.path.join(root, "TORUS.STP"))
    shutil.copy(os.path.join(SAMPLES, "part_undercut.step"), os.path.join(root, "sub", "locked.step"))
    os.chmod(os.path.join(root, "sub", "locked.step"), 0)
    with open(os.path.join(root, "garbage.step"), "w") as f:
        f.write("this is not a STEP file\n")
    open(os.path.join(root, "sub", "empty.stp"), "w").close()
    os.symlink(os.path.join(root, "nowhere.step"), os.path.join(root, "dangling.step"))
    for name in ("notes.txt", "model.iges", "step"):
        with open(os.path.join(root, name), "w") as f:
            f.write("ISO-10303-21;\n")
    return root


def inputs_case():
    root = inputs_folder()
    out = os.path.join(WORK, "inputs_out")
    shutil.rmtree(out, ignore_errors=True)
    p = run_batch([root, "--out", out, "--workers", "2"])
    check(p.returncode == 4, "exit 4: some inputs failed")
    with open(os.path.join(out, "summary.json")) as f:
        rows = {r["output"]: r for r in json.load(f)}
    want = {"TORUS.STP", "dangling.step", "garbage.step", "sub/deeper/pawn.step", "sub/empty.stp", "sub/locked.step"}
    check(set(rows) == want, "the *.step / *.stp files of the tree, any case, and nothing else (%s)" % sorted(rows))
    for name in ("TORUS.STP", "sub/deeper/pawn.step"):
        check(rows[name]["status"] == "done" and os.path.isfile(os.path.join(out, name, "light_1.brep")),
              "%s: done, its outputs in %s/ (the input tree mirrored)" % (name, name))
    for name, says in (("garbage.step", "garbage.step"), ("sub/empty.stp", "empty.stp"),
                       ("dangling.step", "cannot read the file: No such file or directory")):
        r = rows[name]
        check(r["status"] == "failed" and r["exit_code"] == 3 and says in r["message"] and r["message"].startswith("shadowvol: "),
              "%s: failed, exit 3: %s" % (name, r["message"]))
        check(sorted(os.listdir(os.path.join(out, name))) == ["batch.json"], "%s: no output but batch.json" % name)
    locked = rows["sub/locked.step"]
    if os.geteuid() == 0:  # root reads a file whatever its mode
        check(locked["status"] == "done", "sub/locked.step (mode 000) is read by root: done")
    else:
        check(locked["status"] == "failed" and "Permission denied" in locked["message"], "sub/locked.step: %s" % locked["message"])
    # Resuming: a changed input is redone, the rest (failures included) skipped; --retry-failed
    # redoes the failures only; other options redo everything.
    with open(os.path.join(root, "TORUS.STP"), "a") as f:
        f.write("\n")  # a blank line after END-ISO-10303-21: the same model, another content hash
    p = run_batch([root, "--out", out, "--workers", "2"])
    ran = sorted(r["output"] for r in summary_rows(out) if r["run"] == "ran")
    check(ran == ["TORUS.STP"], "after TORUS.STP changed, only it is run again (%s)" % ran)
    p = run_batch([root, "--out", out, "--workers", "2", "--retry-failed"])
    ran = sorted(r["output"] for r in summary_rows(out) if r["run"] == "ran")
    check(ran == ["dangling.step", "garbage.step", "sub/empty.stp"], "--retry-failed runs the failed inputs again (%s)" % ran)
    p = run_batch([root, "--out", out, "--workers", "2", "--light", "dir:0,0,-1"])
    check(all(r["run"] == "ran" for r in summary_rows(out)), "another --light: every input run again")
    # A list file (paths relative to it) and --timeout, into another folder.
    listed = os.path.join(WORK, "inputs_list.lst")
    with open(listed, "w") as f:
        f.write("# two inputs\ninputs_in/TORUS.STP\n\ninputs_in/sub/deeper/pawn.step\n")
    out2 = os.path.join(WORK, "inputs_timeout")
    shutil.rmtree(out2, ignore_errors=True)
    # (1 ms: less than reading any part takes; 0.05 s was more than the torus takes since the
    # heal screen made reading faster.)
    p = run_batch([listed, "--out", out2, "--workers", "1", "--timeout", "0.001"])
    with open(os.path.join(out2, "summary.json")) as f:
        rows = json.load(f)
    check([r["output"] for r in rows] == ["TORUS.STP", "pawn.step"], "the list file's two inputs, in its order")
    check(all(r["status"] == "failed" and r["exit_code"] == 6 and "timed out after 0.001 s" in r["message"] for r in rows),
          "--timeout 0.001: both recorded as timed out (exit code 6)")
    # Usage and input errors: one line, documented exit codes, no summary.
    for args, code, says in (([root, "--dir", "0,0,1"], 2, "--dir is not an option of silhouettes"),
                             ([os.path.join(root, "sub", "nothing")], 3, "no such file or folder"),
                             ([os.path.join(root, "folder.step")], 3, "no STEP file")):
        out3 = os.path.join(WORK, "inputs_usage")
        shutil.rmtree(out3, ignore_errors=True)
        p = run_batch(args + ["--out", out3])
        check(p.returncode == code and says in p.stderr and len(p.stderr.strip().splitlines()) == 1 and
              not os.path.exists(os.path.join(out3, "summary.json")), "%s: exit %d, %s" % (args[-1], code, p.stderr.strip()))
    # `shadowvol batch` is the same entry point (cli/main.cpp execs shadowvol-batch), without PYTHONPATH.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    p = subprocess.run([EXE, "batch", "silhouettes", root, "--dir", "0,0,1", "--out", out3], stderr=subprocess.PIPE, text=True, env=env)
    check(p.returncode == 2 and p.stderr.strip() == "shadowvol batch: --dir is not an option of silhouettes",
          "shadowvol batch runs shadowvol-batch: %s" % p.stderr.strip())
    out4 = os.path.join(WORK, "inputs_cli")
    shutil.rmtree(out4, ignore_errors=True)
    p = subprocess.run([EXE, "batch", "silhouettes", os.path.join(root, "TORUS.STP"), "--light", LIGHT, "--out", out4, "--workers", "1"],
                       stderr=subprocess.PIPE, text=True, env=env, timeout=100)
    check(p.returncode == 0 and summary(out4)["TORUS.STP"]["status"] == "done", "shadowvol batch over one file: done")


if __name__ == "__main__":
    {"serial": serial, "cluster": cluster, "kill": kill, "inputs": inputs_case, "killer": killer, "crash": crash, "commands": commands, "external": external}[MODE]()
