# The module's typed API (ctest python.typed): read_step -> Model, shadow_volumes, render_image,
# accessibility — the library's calls on a model in memory, no argument strings or files —
# each against the `shadowvol` command's own outputs for the same input (its report, its PNG),
# and stopped by timeout= / Ctrl-C within 0.5 s with the interpreter going on.
# Usage: typed_api_test.py SAMPLES_DIR WORK_DIR   (PYTHONPATH: the module's folder)
import os
import signal
import sys
import threading
import time
import unittest

import numpy

import shadowvol

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests"))
import png_read  # noqa: E402 (tests/png_read.py)

SAMPLES, WORK = sys.argv[1:3]
del sys.argv[1:3]
os.makedirs(WORK, exist_ok=True)
TORUS = os.path.join(SAMPLES, "torus_sphere.step")
TEAPOT = os.path.join(SAMPLES, "teapot_mug.step")
UNDERCUT = os.path.join(SAMPLES, "part_undercut.step")
LIGHTS = ["dir:-1,-0.3,-0.5", "point:6.9,2.1,5"]


class Typed(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.torus = shadowvol.read_step(TORUS)

    def test_model(self):
        m = self.torus
        self.assertEqual(m.face_count, len(m.face_names))
        self.assertEqual(m.box.shape, (2, 3))
        self.assertTrue((m.box[0] < m.box[1]).all())
        self.assertEqual(m.face_poles(0).shape[2], 4)
        with self.assertRaises(shadowvol.Error) as caught:
            shadowvol.read_step(os.path.join(WORK, "missing.step"))
        self.assertEqual(caught.exception.exit_code, 3)

    def test_shadow_volumes_equal_the_command(self):
        typed = shadowvol.shadow_volumes(self.torus, LIGHTS)
        report = shadowvol.volume(TORUS, LIGHTS)["report"]
        self.assertEqual(typed.status, "ok")
        for li, light in enumerate(report["lights"]):
            mine = [s for s in typed.surfaces if s.light == li]
            self.assertEqual([(s.kind, s.occlusion, s.source_face + 1) for s in mine],
                             [(j["kind"], j["occlusion_count"], j["source_face"]) for j in light["surfaces"]])
            for s, j in zip(mine, light["surfaces"]):
                poles = s.poles
                self.assertEqual(poles.shape[1], 2)  # degree 1 across: the contour and its far row
                # The contour's start: the command's report against the typed surface at (u0, v0).
                start = s.eval(s.knots_u[s.degrees[0]], s.knots_v[s.degrees[1]])
                numpy.testing.assert_allclose(start, j["contour_start"], rtol=0, atol=1e-12)

    def test_render_image_equals_the_command(self):
        typed = shadowvol.render_image(self.torus, LIGHTS, size=(120, 80))
        png = os.path.join(WORK, "typed_oracle.png")
        with open(png, "wb") as f:
            f.write(shadowvol.render(TORUS, LIGHTS, size=(120, 80))["png"])
        w, h, rows = png_read.read_png(png)
        self.assertEqual(typed["rgb"].shape, (h, w, 3))
        self.assertEqual(typed["rgb"].tolist(), [[list(p[:3]) for p in row] for row in rows])

    def test_accessibility_equals_the_command(self):
        typed = shadowvol.accessibility(shadowvol.read_step(UNDERCUT), "0,0,-1")
        report = shadowvol.access(UNDERCUT, "0,0,-1")["report"]
        self.assertEqual(typed.status, "ok")
        self.assertEqual(len(typed.pieces), report["stats"]["pieces"])
        accessible = sum(p["area"] for p in typed.pieces if p["classes"] == ["accessible"])
        self.assertAlmostEqual(accessible, report["accessible_area"], delta=1e-9 * report["total_area"])

    def test_progress_in_order(self):
        events = []
        shadowvol.shadow_volumes(self.torus, LIGHTS, progress=lambda *e: events.append(e))
        stages = [e[0] for e in events]
        self.assertEqual(stages[-1], "cast")
        self.assertEqual(sorted(set(stages[:-1])), ["contours light 1", "contours light 2"])
        for stage in ("contours light 1", "contours light 2"):
            self.assertEqual([d for s, d, _ in events if s == stage], list(range(1, self.torus.face_count + 1)))

    def test_timeout_and_ctrl_c_stop_a_long_call(self):
        teapot = shadowvol.read_step(TEAPOT)
        dirs = [(-0.1 * k, -0.5, -0.8) for k in range(1, 13)]
        t0 = time.monotonic()
        with self.assertRaises(shadowvol.TimeoutError):
            shadowvol.accessibility(teapot, dirs, threads=1, tol=1e-8, timeout=1.5)
        self.assertLess(time.monotonic() - t0 - 1.5, 0.5)
        lights = ["dir:%g,-0.5,-0.8" % (-0.2 - 0.02 * k) for k in range(50)]
        timer = threading.Timer(1.5, lambda: os.kill(os.getpid(), signal.SIGINT))
        t0 = time.monotonic()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            shadowvol.render_image(teapot, lights, size=(40, 28), threads=1, tol=1e-9)
        timer.join()
        self.assertLess(time.monotonic() - t0 - 1.5, 0.5)
        self.assertEqual(shadowvol.shadow_volumes(self.torus, LIGHTS).status, "ok")


if __name__ == "__main__":
    unittest.main(verbosity=2)
