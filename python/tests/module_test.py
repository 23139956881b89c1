# The Python module `shadowvol` without FreeCAD (ctest python.module): the ways a model can be
# given (a STEP path, STEP text, BREP text and a BREP file, an object with exportBrepToString),
# each against the `shadowvol` command run on the same STEP file, the outputs as BREP with their
# names, and errors with the command's messages and exit codes.
# Usage: module_test.py SHADOWVOL_EXE SAMPLES_DIR WORK_DIR   (PYTHONPATH: the module's folder)
import collections
import json
import os
import subprocess
import sys
import unittest

import shadowvol

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests"))
import png_read  # noqa: E402 (tests/png_read.py)

EXE, SAMPLES, WORK = sys.argv[1:4]
del sys.argv[1:4]
TORUS = os.path.join(SAMPLES, "torus_sphere.step")
UNDERCUT = os.path.join(SAMPLES, "part_undercut.step")
LIGHT = "dir:-1,-0.3,-0.5"
POINT_LIGHT = "point:6.9,2.1,5"


def cli(*args):
    p = subprocess.run([EXE] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stderr.strip()


def cli_report(*args):
    rep = os.path.join(WORK, "cli.json")
    code, err = cli(*(list(args) + ["-o", os.path.join(WORK, "cli.step"), "--report", rep]))
    if code != 0:
        raise AssertionError("shadowvol %s: exit %d: %s" % (args[0], code, err))
    with open(rep) as f:
        return json.load(f)


def kinds(report):
    return sorted((s["kind"], s["occlusion_count"], s["source_face"], s.get("source_edge", 0))
                  for light in report["lights"] for s in light["surfaces"])


class BrepShape:
    """Stands for a FreeCAD Part.Shape: only exportBrepToString()."""

    def __init__(self, text):
        self.text = text

    def exportBrepToString(self):
        return self.text


class ModuleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(WORK, exist_ok=True)
        cls.volume_cli = cli_report("volume", TORUS, "--light", LIGHT, "--with-model")
        cls.volume = shadowvol.volume(TORUS, LIGHT, with_model=True)

    def test_volume_from_a_path_is_the_command(self):
        r = self.volume
        self.assertFalse(r["partial"])
        self.assertEqual(kinds(r["report"]), kinds(self.volume_cli))
        light = r["lights"][0]
        self.assertEqual(len(light["faces"]), len(self.volume_cli["lights"][0]["surfaces"]))
        self.assertTrue(all(n.startswith("light 1 ") for n in light["faces"]), light["faces"][:3])
        self.assertIn("CASCADE Topology", light["brep"][:256])
        self.assertEqual(len(r["model"]["faces"]), self.volume_cli["faces"])

    def test_step_text_brep_text_brep_file_and_shape_objects(self):
        with open(TORUS) as f:
            step = f.read()
        brep = self.volume["model"]["brep"]  # the model's own faces, as the bridge wrote them
        path = os.path.join(WORK, "torus_sphere.brep")
        with open(path, "w") as f:
            f.write(brep)
        for what, model in (("STEP text", step), ("STEP bytes", step.encode()), ("BREP text", brep),
                            ("BREP file", path), ("shape object", BrepShape(brep))):
            with self.subTest(what):
                r = shadowvol.volume(model, LIGHT, name="torus_sphere")
                self.assertEqual(kinds(r["report"]), kinds(self.volume_cli), what)

    def test_silhouettes_curves_per_light(self):
        report = cli_report("silhouettes", TORUS, "--light", LIGHT, "--light", POINT_LIGHT)
        r = shadowvol.silhouettes(TORUS, [(-1, -0.3, -0.5), POINT_LIGHT])
        self.assertEqual(len(r["lights"]), 2)
        for mine, theirs in zip(r["lights"], report["lights"]):
            self.assertEqual(mine["curves"], [c["name"] for c in theirs["curves"]])
            self.assertEqual(mine["edge_count"], len(theirs["curves"]))

    def test_access_classes_in_face_order(self):
        report = cli_report("access", UNDERCUT, "--dir", "0.05,0.03,-1")
        r = shadowvol.access(UNDERCUT, (0.05, 0.03, -1))
        pieces = [p["class"] for f in report["faces"] for p in f["pieces"]]
        self.assertEqual(sorted(r["part"]["classes"]), sorted(pieces))
        self.assertEqual(len(r["part"]["face_colors"]), len(pieces))
        self.assertAlmostEqual(r["report"]["accessible_area"], report["accessible_area"], delta=1e-9 * report["total_area"])
        self.assertEqual(len(r["parting_lines"]), 1)

    def test_render_size_and_mask(self):
        r = shadowvol.render(TORUS, LIGHT, size=(64, 48), shadow_mask=True)
        self.assertEqual((r["width"], r["height"]), (64, 48))
        self.assertEqual(r["png"][:8], b"\x89PNG\r\n\x1a\n")
        self.assertEqual(r["shadow_mask"][:8], b"\x89PNG\r\n\x1a\n")
        # The mask's convention: 0 no surface, 255 lit by every light, 100 in some light's shadow;
        # the command's own mask of the same render is the reference, the image's background
        # (white) the independent check of 'no surface'.
        path, png = os.path.join(WORK, "mask.png"), os.path.join(WORK, "image.png")
        with open(path, "wb") as f:
            f.write(r["shadow_mask"])
        with open(png, "wb") as f:
            f.write(r["png"])
        _, _, mask = png_read.read_png(path)
        _, _, image = png_read.read_png(png)
        values = collections.Counter(p[0] for row in mask for p in row)
        self.assertTrue(all(p[0] == p[1] == p[2] for row in mask for p in row))
        self.assertEqual(set(values), {0, 100, 255})
        for mrow, irow in zip(mask, image):
            for m, i in zip(mrow, irow):
                self.assertEqual(m[0] == 0, tuple(i[:3]) == (255, 255, 255))

    def test_errors_are_the_commands(self):
        out = os.path.join(WORK, "x.step")
        cases = [
            (lambda: shadowvol.volume(TORUS, "dir:0,0,0"), ["volume", TORUS, "--light", "dir:0,0,0", "-o", out]),
            (lambda: shadowvol.volume(TORUS), ["volume", TORUS, "-o", out]),
            (lambda: shadowvol.volume(os.path.join(WORK, "none.step"), LIGHT),
             ["volume", os.path.join(WORK, "none.step"), "--light", LIGHT, "-o", out]),
            (lambda: shadowvol.access(UNDERCUT, "1,2"), ["access", UNDERCUT, "--dir", "1,2", "-o", out]),
            (lambda: shadowvol.volume(TORUS, LIGHT, tol=0), ["volume", TORUS, "--light", LIGHT, "--tol", "0", "-o", out]),
        ]
        for call, args in cases:
            with self.subTest(args=args):
                code, message = cli(*args)
                with self.assertRaises(shadowvol.Error) as caught:
                    call()
                self.assertEqual(str(caught.exception), message)
                self.assertEqual(caught.exception.exit_code, code)
        with self.assertRaises(shadowvol.Error) as caught:
            shadowvol.volume("no STEP\nand no BREP either\n", LIGHT)
        self.assertEqual(caught.exception.exit_code, 3)
        self.assertIn("model: not BREP text", str(caught.exception))
        with self.assertRaises(TypeError):
            shadowvol.volume(42, LIGHT)


if __name__ == "__main__":
    unittest.main(verbosity=2)
