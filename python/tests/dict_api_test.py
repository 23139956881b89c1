# The module's command functions (ctest python.dict): silhouettes, volume, render and access run
# on the commands' typed runs, in memory. Each is checked against the `shadowvol` command run
# as a process on the same input (the oracle: its --report JSON and its PNG files), and with
# TMPDIR pointing at a folder that does not exist — a call that made a temporary folder or
# file (as the module did before, writing the command's outputs there and reading them back)
# fails there; these must not.
# Usage: dict_api_test.py SHADOWVOL_EXE SAMPLES_DIR WORK_DIR   (PYTHONPATH: the module's folder)
import json
import os
import subprocess
import sys
import unittest

import shadowvol

EXE, SAMPLES, WORK = sys.argv[1:4]
del sys.argv[1:4]
os.makedirs(WORK, exist_ok=True)
TORUS = os.path.join(SAMPLES, "torus_sphere.step")
UNDERCUT = os.path.join(SAMPLES, "part_undercut.step")
LIGHT = "dir:-1,-0.3,-0.5"
POINT = "point:6.9,2.1,5"
# What differs between the module's report and the command's by design: timings, the command
# line, the model's name for text input, and access's parting-line file (none in memory).
NOT_COMPARED = ("timing_ms", "command_line", "model", "parting_lines_file")


def comparable(report):
    if isinstance(report, dict):
        return {k: comparable(v) for k, v in report.items() if k not in NOT_COMPARED}
    if isinstance(report, list):
        return [comparable(v) for v in report]
    return report


def command(*args, outputs=("-o", "out")):
    """Run the command with -o (and the other outputs named in `outputs`) and --report in WORK;
    returns the report and the outputs' bytes by flag."""
    paths, argv = {}, [EXE] + list(args)
    for flag, stem in zip(outputs[::2], outputs[1::2]):
        paths[flag] = os.path.join(WORK, stem + (".png" if args[0] == "render" else ".step"))
        argv += [flag, paths[flag]]
    rep = os.path.join(WORK, args[0] + ".json")
    p = subprocess.run(argv + ["--report", rep, "-q"], stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise AssertionError("shadowvol %s: exit %d: %s" % (args[0], p.returncode, p.stderr))
    with open(rep) as f:
        report = json.load(f)
    files = {}
    for flag, path in paths.items():
        with open(path, "rb") as f:
            files[flag] = f.read()
    return report, files


class NoTemporaryFiles(unittest.TestCase):
    def setUp(self):
        self.saved = os.environ.get("TMPDIR")
        os.environ["TMPDIR"] = os.path.join(WORK, "no such folder")

    def tearDown(self):
        if self.saved is None:
            del os.environ["TMPDIR"]
        else:
            os.environ["TMPDIR"] = self.saved

    def test_every_function_and_every_kind_of_model(self):
        with open(TORUS) as f:
            step = f.read()
        brep = shadowvol.volume(TORUS, LIGHT, with_model=True)["model"]["brep"]
        for what, model in (("path", TORUS), ("STEP text", step), ("BREP text", brep)):
            with self.subTest(what):
                self.assertEqual(shadowvol.volume(model, LIGHT, with_model=True)["report"]["status"], "ok")
                self.assertEqual(shadowvol.silhouettes(model, [LIGHT, POINT])["report"]["status"], "ok")
                self.assertEqual(shadowvol.render(model, LIGHT, size=(32, 24))["png"][:4], b"\x89PNG")
        self.assertIn(shadowvol.access(UNDERCUT, "0,0,-1")["report"]["status"], ("ok", "partial"))


class SameAsTheCommand(unittest.TestCase):
    def test_volume(self):
        report, _ = command("volume", TORUS, "--light", LIGHT, "--light", POINT, "--with-model")
        r = shadowvol.volume(TORUS, [LIGHT, POINT], with_model=True)
        self.assertEqual(comparable(r["report"]), comparable(report))
        # One BREP compound per light, its faces named as the report's surfaces, in order.
        for mine, theirs in zip(r["lights"], report["lights"]):
            self.assertEqual(mine["faces"], [s["name"] for s in theirs["surfaces"]])
        self.assertEqual(len(r["model"]["faces"]), report["faces"])

    def test_silhouettes(self):
        report, _ = command("silhouettes", TORUS, "--light", LIGHT, "--light", POINT)
        r = shadowvol.silhouettes(TORUS, [LIGHT, POINT])
        self.assertEqual(comparable(r["report"]), comparable(report))
        for mine, theirs in zip(r["lights"], report["lights"]):
            self.assertEqual(mine["edge_count"], len(theirs["curves"]))

    def test_render_bytes(self):
        report, files = command("render", TORUS, "--light", LIGHT, "--size", "80x60",
                                outputs=("-o", "image", "--shadow-mask", "mask"))
        r = shadowvol.render(TORUS, LIGHT, size=(80, 60), shadow_mask=True)
        self.assertEqual(comparable(r["report"]), comparable(report))
        self.assertEqual(r["png"], files["-o"])
        self.assertEqual(r["shadow_mask"], files["--shadow-mask"])

    def test_access_classes(self):
        report, _ = command("access", UNDERCUT, "--dir", "0.05,0.03,-1")
        r = shadowvol.access(UNDERCUT, (0.05, 0.03, -1))
        self.assertEqual(comparable(r["report"]), comparable(report))
        # The classes come from the typed pieces; the command names each piece "... CLASS".
        part = r["part"]
        self.assertEqual(len(part["classes"]), len(part["faces"]))
        for name, cls in zip(part["faces"], part["classes"]):
            self.assertEqual(name.rsplit(" ", 1)[1], cls)
        pieces = sorted(p["class"] for f in report["faces"] for p in f["pieces"])
        self.assertEqual(sorted(part["classes"]), pieces)


if __name__ == "__main__":
    unittest.main(verbosity=2)
