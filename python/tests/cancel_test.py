# Stopping a long call of the Python module (ctest python.cancel): timeout= raises
# shadowvol.TimeoutError, Ctrl-C (a real SIGINT, and _thread.interrupt_main) raises
# KeyboardInterrupt, each within 0.5 s of the moment it is due, and the interpreter goes on (the
# next call works); progress= arrives in order. The long calls: accessibility of the teapot and
# mug from twelve directions, and its render under fifty lights at --tol 1e-9, one thread
# (each over a minute here when left alone).
# Usage: cancel_test.py SAMPLES_DIR   (PYTHONPATH: the module's folder)
import os
import signal
import sys
import threading
import time
import unittest

import _thread

import shadowvol

SAMPLES = sys.argv[1]
del sys.argv[1]
TEAPOT = os.path.join(SAMPLES, "teapot_mug.step")
TORUS = os.path.join(SAMPLES, "torus_sphere.step")
# The budget for stopping, from the moment the stop is due (the acceptance).
STOP_WITHIN = 0.5
DIRS = [(-0.1 * k, -0.5, -0.8) for k in range(1, 13)]
LIGHTS = ["dir:%g,-0.5,-0.8" % (-0.2 - 0.02 * k) for k in range(50)]


def long_access(**kw):
    return shadowvol.access(TEAPOT, DIRS, threads=1, tol=1e-8, **kw)


def long_render(**kw):
    return shadowvol.render(TEAPOT, LIGHTS, threads=1, tol=1e-9, size=(40, 28), **kw)


def interpreter_goes_on(test):
    r = shadowvol.volume(TORUS, "dir:-1,-0.3,-0.5")
    test.assertEqual(r["report"]["status"], "ok")


class Stopping(unittest.TestCase):
    def assertStopsInTime(self, call, due, exception):
        t0 = time.monotonic()
        with self.assertRaises(exception):
            call()
        late = time.monotonic() - t0 - due
        print("  stopped %.3f s after it was due" % late, file=sys.stderr)
        self.assertLess(late, STOP_WITHIN, "stopped %.3f s after it was due" % late)
        return late

    def assertInterpreterGoesOn(self):
        interpreter_goes_on(self)

    def test_timeout_stops_access_and_render(self):
        for name, call in (("access", long_access), ("render", long_render)):
            with self.subTest(call=name):
                self.assertStopsInTime(lambda: call(timeout=2.0), 2.0, shadowvol.TimeoutError)
        # A TimeoutError is a shadowvol.Error and a built-in TimeoutError.
        with self.assertRaises(shadowvol.Error) as caught:
            long_access(timeout=0.5)
        self.assertIsInstance(caught.exception, TimeoutError)
        self.assertIn("timeout=0.5 s ran out", str(caught.exception))
        self.assertInterpreterGoesOn()

    def test_sigint_stops_access_and_render(self):
        for name, call in (("access", long_access), ("render", long_render)):
            with self.subTest(call=name):
                timer = threading.Timer(2.0, lambda: os.kill(os.getpid(), signal.SIGINT))
                timer.start()
                self.assertStopsInTime(call, 2.0, KeyboardInterrupt)
                timer.join()
        self.assertInterpreterGoesOn()

    def test_interrupt_main_stops_access(self):
        timer = threading.Timer(1.5, _thread.interrupt_main)
        timer.start()
        self.assertStopsInTime(long_access, 1.5, KeyboardInterrupt)
        timer.join()
        self.assertInterpreterGoesOn()

    def test_sigint_while_reading(self):
        # 0.05 s after the call starts OpenCASCADE is still reading the teapot (about 0.3 s).
        timer = threading.Timer(0.05, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        self.assertStopsInTime(long_access, 0.05, KeyboardInterrupt)
        timer.join()
        self.assertInterpreterGoesOn()


class Progress(unittest.TestCase):
    def test_volume_progress_in_order(self):
        events = []
        lights = ["dir:-1,-0.3,-0.5", "dir:0.2,-0.4,-1", "point:6.9,2.1,5"]
        r = shadowvol.volume(TORUS, lights, progress=lambda *e: events.append(e))
        self.assertEqual(r["report"]["status"], "ok")
        faces = r["report"]["faces"]
        # Per light, its stage once, the faces counted 1..faces without a gap, lights in order.
        stages = []
        for stage, done, total in events:
            if not stages or stages[-1][0] != stage:
                stages.append((stage, []))
            stages[-1][1].append(done)
            self.assertEqual(total, faces)
        # "light N/3 SPEC" (directions shown unit, with three digits).
        self.assertEqual([s.split(" ")[:2] for s, _ in stages], [["light", "%d/3" % (i + 1)] for i in range(3)])
        self.assertEqual(stages[2][0], "light 3/3 point:6.9,2.1,5")
        for stage, done in stages:
            self.assertEqual(done, list(range(1, faces + 1)), stage)

    def test_access_progress_in_order(self):
        events = []
        shadowvol.access(os.path.join(SAMPLES, "part_undercut.step"), "0,0,-1", progress=lambda *e: events.append(e))
        self.assertGreater(len(events), 2)
        # Within a stage the count never goes back; a stage, once left, does not come back.
        seen, last = [], None
        for stage, done, total in events:
            self.assertLessEqual(done, total)
            if stage != last:
                self.assertNotIn(stage, seen, "stage %r came back" % stage)
                seen.append(stage)
                last, prev = stage, -1
            self.assertGreaterEqual(done, prev, stage)
            prev = done

    def test_a_raising_callback_stops_the_call(self):
        def boom(stage, done, total):
            raise ValueError("stop here")
        with self.assertRaises(ValueError):
            long_access(progress=boom)
        interpreter_goes_on(self)


if __name__ == "__main__":
    unittest.main(verbosity=2)
