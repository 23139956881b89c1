#!/usr/bin/env python3
"""The CLI-level benchmarks of issue 8 and every plot. Runs `shadowvol` (and `sv_instance_step`)
from BUILD_DIR, writes CSV files and PNG plots (gnuplot) into OUT_DIR:

  skipping.csv        per model and light: faces, Bezier patches visited / pruned, shared edges
                      tested / skipped, shadow surfaces and how many the renderer culled, stage
                      times (`volume` and `render` reports); medians of REPS runs with min, max
  scaling_faces.csv   shadow-volume generation (contours + cast) against face count: torus_sphere
                      instanced 1..MAX times on a grid; read time and peak memory too
  scaling_lights.csv  the same against the number of lights (1..16) on teapot_mug
  render_size.csv     render time against image size (256^2 .. 4096^2), teapot_mug, preset light,
                      shadow surfaces read from a `volume` file
  render_offview.csv  render time against the number of shadow surfaces outside the view
                      (torus_sphere with K copies beside the view)
  render_speed.csv    per sample with its scene preset, at 500x350 and 1920x1080, 2 threads:
                      the render stage with exact shadows (shadow surfaces from a `volume` file)
                      and with --shadow-map 2048, runs interleaved (exact, map, exact, map, ...)
                      so both see the same machine; their ratio (docs/render_speed.md)
  tradeoff_*.png, scaling_*.png, render_*.png   the plots (tradeoff.csv comes from silhouette_bench)

Peak memory is the child's ru_maxrss (os.wait4). Every time is a median of repeated runs, with
min and max; a run is one process, so each also pays its own start-up and STEP read (reported
apart, not in the times plotted).

Usage: bench/run_bench.py BUILD_DIR OUT_DIR [--reps N] [--max-instances N] [--quick] [--plots-only]
                         [--only STEP[,STEP...]]   (steps: skipping, scaling_faces, scaling_lights,
                                                    render_size, render_offview, render_speed)
"""
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLES = os.path.join(HERE, "samples")
# The real-part folder: $SV_SHARED_STEP_DIR, else ../shared/data/step beside the project (as the tests).
SHARED = os.environ.get("SV_SHARED_STEP_DIR") or os.path.join(os.path.dirname(HERE), "shared", "data", "step")
FIXED_LIGHT = "dir:-0.3,-0.5,-0.8"
OK_CODES = (0, 4)  # 4 = partial (faces not finished are reported; the rest is done)


def run(cmd, check=True):
    """Run cmd; return (exit code, wall seconds, peak RSS in MiB)."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    err = p.stderr.read().decode(errors="replace")
    p.stderr.close()
    p.returncode = os.waitstatus_to_exitcode(status)
    wall = time.monotonic() - t0
    if check and p.returncode not in OK_CODES:
        sys.exit("run_bench: %s failed (%d): %s" % (" ".join(cmd), p.returncode, err.strip()))
    return p.returncode, wall, usage.ru_maxrss / 1024.0


def stats(values):
    """median, min, max"""
    return statistics.median(values), min(values), max(values)


def fmt(x):
    return "%.4g" % x if isinstance(x, float) else str(x)


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([fmt(x) for x in r])
    print("wrote", path, flush=True)


class Bench:
    def __init__(self, build, out, reps, max_instances, quick):
        self.sv = os.path.join(build, "cli", "shadowvol")
        self.inst = os.path.join(build, "bench", "sv_instance_step")
        self.out, self.reps, self.max_instances, self.quick = out, reps, max_instances, quick
        self.tmp = os.path.join(out, "tmp")
        os.makedirs(self.tmp, exist_ok=True)

    def repeated(self, command, model, output, reps, extra):
        """`shadowvol COMMAND MODEL -o OUTPUT --report R ...` reps times: (last report, {stage:
        (median, min, max)} of the report's timing_ms plus generation = contours + cast, peak MiB
        over the runs, last exit code)."""
        rep = os.path.join(self.tmp, command + ".json")
        cmd = [self.sv, command, model, "-o", os.path.join(self.tmp, output), "--report", rep] + list(extra)
        times, peak, code, report = {}, 0.0, 0, None
        for _ in range(reps):
            code, _, mib = run(cmd)
            peak = max(peak, mib)
            report = json.load(open(rep))
            timing = report["timing_ms"]
            for k, v in timing.items():
                times.setdefault(k, []).append(v)
            times.setdefault("generation", []).append(timing["contours"] + timing["cast"])
        return report, {k: stats(v) for k, v in times.items()}, peak, code

    def volume(self, model, lights, reps, scene=None, extra=()):
        extra = list(extra) + (["--scene", scene] if scene else sum((["--light", l] for l in lights), []))
        return self.repeated("volume", model, "vol.step", reps, extra)

    def render(self, model, reps, extra):
        report, t, peak, _ = self.repeated("render", model, "r.png", reps, extra)
        return report, t, peak

    # -- skipping -----------------------------------------------------------------------------
    def skipping(self):
        models = []
        for name in sorted(os.listdir(SAMPLES)):
            if name.endswith(".step"):
                scene = os.path.join(SAMPLES, name[:-5] + ".scene")
                models.append((os.path.join(SAMPLES, name), scene if os.path.exists(scene) else None))
        if os.path.isdir(SHARED) and not self.quick:
            for name in sorted(os.listdir(SHARED)):
                if name.lower().endswith((".step", ".stp")):
                    models.append((os.path.join(SHARED, name), None))
        if self.quick:
            models = [m for m in models if "torus_sphere" in m[0]]
        rows = []
        for model, scene in models:
            name = os.path.basename(model)
            code, _, _ = run([self.sv, "info", model], check=False)
            if code == 3:
                print("skipping", name, "(no shape)", flush=True)
                continue
            setups = [(FIXED_LIGHT, None)] + ([("scene preset", scene)] if scene else [])
            for light, sc in setups:
                rep, t, peak, code = self.volume(model, [light], self.reps, scene=sc)
                vol = os.path.join(self.tmp, "vol.step")
                keep = os.path.join(self.tmp, "skip_vol.step")
                shutil.copyfile(vol, keep)
                rargs = ["--volumes", keep, "--size", "500x350"]
                rargs += ["--scene", sc] if sc else ["--light", light]
                rrep, rt, _ = self.render(model, 1, rargs)
                for li, L in enumerate(rep["lights"]):
                    s = L["stats"]
                    rows.append((name, L["spec"], rep["faces"], len(L["faces_unfinished"]),
                                 s["patches_visited"], s["patches_pruned"],
                                 s["shared_edges"], s["shared_edges_skipped"], s["free_edges"],
                                 s["coedges_composed"], s["coedges_certain"],
                                 len(L["surfaces"]) if li == 0 else "", rrep["stats"]["shadow_surfaces"] if li == 0 else "",
                                 rrep["stats"]["shadow_surfaces_culled"] if li == 0 else "",
                                 *t["read"], *t["contours"], *t["cast"], rt["render"][0], rt["shadows"][0], peak, code))
                print(name, light, "done", flush=True)
        write_csv(os.path.join(self.out, "skipping.csv"),
                  ["model", "light", "faces", "faces_unfinished", "patches_visited", "patches_pruned",
                   "shared_edges", "shared_edges_skipped", "free_edges", "coedges_composed", "coedges_certain",
                   "shadow_surfaces_first_light", "render_shadow_surfaces", "render_culled",
                   "read_ms", "read_min", "read_max", "contours_ms", "contours_min", "contours_max",
                   "cast_ms", "cast_min", "cast_max", "render_ms_500x350", "render_shadow_pass_ms",
                   "volume_peak_mib", "volume_exit"], rows)

    # -- scaling ------------------------------------------------------------------------------
    def scaling_faces(self):
        base = os.path.join(SAMPLES, "torus_sphere.step")
        counts = [c for c in (1, 2, 10, 100, 1000, 10000) if c <= self.max_instances and (c != 2 or self.quick)]
        rows = []
        for n in counts:
            model = os.path.join(self.tmp, "grid_%d.step" % n)
            run([self.inst, base, model, "--grid", str(n)])
            reps = self.reps if n <= 100 else 1
            rep, t, peak, _ = self.volume(model, [FIXED_LIGHT], reps, extra=["--threads", "2"])
            s = rep["lights"][0]["stats"]
            rows.append((n, rep["faces"], os.path.getsize(model) / 2**20, reps, *t["generation"], *t["contours"],
                         *t["cast"], *t["read"], t["write"][0], len(rep["lights"][0]["surfaces"]),
                         s["patches_visited"], peak))
            print("instances", n, "generation %.0f ms" % t["generation"][0], "peak %.0f MiB" % peak, flush=True)
            os.remove(model)
        write_csv(os.path.join(self.out, "scaling_faces.csv"),
                  ["instances", "faces", "step_mib", "reps", "generation_ms", "generation_min", "generation_max",
                   "contours_ms", "contours_min", "contours_max", "cast_ms", "cast_min", "cast_max",
                   "read_ms", "read_min", "read_max", "write_ms", "shadow_surfaces", "patches_visited", "peak_mib"],
                  rows)

    def scaling_lights(self):
        model = os.path.join(SAMPLES, "teapot_mug.step")
        rows = []
        for n in ((1, 2) if self.quick else (1, 2, 4, 8, 16)):
            # directions on a golden-angle spiral, 20..60 degrees from straight down
            lights = []
            for k in range(n):
                theta = math.radians(20 + 40 * (k + 0.5) / n)
                phi = k * math.pi * (3 - math.sqrt(5))
                lights.append("dir:%.6f,%.6f,%.6f" % (math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi),
                                                      -math.cos(theta)))
            rep, t, peak, _ = self.volume(model, lights, self.reps, extra=["--threads", "2"])
            surfaces = sum(len(L["surfaces"]) for L in rep["lights"])
            rows.append((n, self.reps, *t["generation"], *t["contours"], *t["cast"], t["read"][0], t["write"][0],
                         surfaces, peak))
            print("lights", n, "generation %.0f ms" % t["generation"][0], flush=True)
        write_csv(os.path.join(self.out, "scaling_lights.csv"),
                  ["lights", "reps", "generation_ms", "generation_min", "generation_max", "contours_ms",
                   "contours_min", "contours_max", "cast_ms", "cast_min", "cast_max", "read_ms", "write_ms",
                   "shadow_surfaces", "peak_mib"], rows)

    def render_size(self):
        model = os.path.join(SAMPLES, "teapot_mug.step")
        scene = os.path.join(SAMPLES, "teapot_mug.scene")
        vol = os.path.join(self.tmp, "tm_vol.step")
        run([self.sv, "volume", model, "--scene", scene, "-o", vol])
        rows = []
        for side in ((256,) if self.quick else (256, 512, 1024, 2048, 4096)):
            reps = self.reps if side <= 1024 else 1
            for shadows in (False, True):
                extra = ["--scene", scene, "--volumes", vol, "--size", "%dx%d" % (side, side)]
                if not shadows:
                    extra.append("--no-shadows")
                rep, t, peak = self.render(model, reps, extra)
                rows.append((side, "yes" if shadows else "no", reps, *t["render"], t["tessellate"][0], t["raster"][0],
                             t["shadows"][0], t["shade"][0], rep["stats"]["shadow_triangles"], peak))
                print("render %d^2 shadows=%s %.0f ms" % (side, shadows, t["render"][0]), flush=True)
        write_csv(os.path.join(self.out, "render_size.csv"),
                  ["side", "shadows", "reps", "render_ms", "render_min", "render_max", "tessellate_ms", "raster_ms",
                   "shadow_pass_ms", "shade_ms", "shadow_triangles", "peak_mib"], rows)

    def render_speed(self):
        rows = []
        names = ["torus_sphere"] if self.quick else ["pawn", "torus_sphere", "teapot_mug", "part_draft", "part_undercut"]
        for name in names:
            model = os.path.join(SAMPLES, name + ".step")
            scene = os.path.join(SAMPLES, name + ".scene")
            vol = os.path.join(self.tmp, name + "_speed_vol.step")
            run([self.sv, "volume", model, "--scene", scene, "-o", vol])
            for size in ("500x350", "1920x1080"):
                base = ["--scene", scene, "--size", size, "--threads", "2"]
                modes = {"exact": base + ["--volumes", vol], "map2048": base + ["--shadow-map", "2048"]}
                times = {m: {} for m in modes}
                rep = {}
                for _ in range(self.reps):  # interleaved: both modes see the same load
                    for m, extra in modes.items():
                        rep[m], t, _ = self.render(model, 1, extra)
                        for k, v in t.items():
                            times[m].setdefault(k, []).append(v[0])
                med = {m: {k: statistics.median(v) for k, v in times[m].items()} for m in modes}
                ratio = statistics.median(e / m for e, m in zip(times["exact"]["render"], times["map2048"]["render"]))
                rows.append((name, size, self.reps, med["exact"]["render"], min(times["exact"]["render"]),
                             max(times["exact"]["render"]), med["exact"]["tessellate"], med["exact"]["raster"],
                             med["exact"]["shadows"], med["exact"]["shade"], med["map2048"]["render"],
                             min(times["map2048"]["render"]), max(times["map2048"]["render"]), med["map2048"]["shadows"],
                             ratio, rep["exact"]["stats"]["shadow_surfaces"], rep["exact"]["stats"]["model_triangles"]))
                print("render_speed %s %s: exact %.0f ms, map 2048 %.0f ms (exact/map %.2f)" %
                      (name, size, med["exact"]["render"], med["map2048"]["render"], ratio), flush=True)
        write_csv(os.path.join(self.out, "render_speed.csv"),
                  ["sample", "size", "reps", "exact_ms", "exact_min", "exact_max", "exact_tessellate_ms",
                   "exact_raster_ms", "exact_shadow_pass_ms", "exact_shade_ms", "map2048_ms", "map2048_min",
                   "map2048_max", "map2048_shadow_pass_ms", "exact_over_map", "shadow_surfaces", "model_triangles"], rows)

    def render_offview(self):
        base = os.path.join(SAMPLES, "torus_sphere.step")
        scene = os.path.join(SAMPLES, "torus_sphere.scene")
        # Copies in a row along w = view direction × light direction, from 40 model units on:
        # w lies in the image plane and is perpendicular to the light, so the copies and their
        # shadow surfaces (rulings along the light) stay beside the view at every depth.
        preset = {k.strip(): v for k, v in (l.split("=", 1) for l in open(scene).read().splitlines()
                                             if "=" in l and not l.startswith("#"))}
        vec = lambda t: [float(x) for x in t.strip().replace("dir:", "").split(",")]
        eye, target, light = vec(preset["eye"]), vec(preset["target"]), vec(preset["light"])
        d = [t - e for t, e in zip(target, eye)]
        w = [d[1] * light[2] - d[2] * light[1], d[2] * light[0] - d[0] * light[2], d[0] * light[1] - d[1] * light[0]]
        n = math.sqrt(sum(x * x for x in w))
        w = [x / n for x in w]
        at = lambda s: ",".join("%.6f" % (s * x) for x in w)
        rows = []
        for k in ((0, 1) if self.quick else (0, 2, 4, 8, 16)):
            model = os.path.join(self.tmp, "offview_%d.step" % k)
            run([self.inst, base, model, "--row", str(k), at(40), at(14)])
            vol = os.path.join(self.tmp, "offview_vol.step")
            run([self.sv, "volume", model, "--scene", scene, "-o", vol])
            reps = self.reps if k <= 4 else 1
            rep, t, peak = self.render(model, reps, ["--scene", scene, "--volumes", vol])
            s = rep["stats"]
            rows.append((k, s["shadow_surfaces"], s["shadow_surfaces_culled"], reps, *t["render"],
                         t["shadows"][0], t["tessellate"][0], s["faces_drawn"], peak))
            print("off-view copies", k, "surfaces", s["shadow_surfaces"], "culled", s["shadow_surfaces_culled"],
                  "render %.0f ms" % t["render"][0], flush=True)
            os.remove(model)
        write_csv(os.path.join(self.out, "render_offview.csv"),
                  ["copies_outside", "shadow_surfaces", "culled", "reps", "render_ms", "render_min", "render_max",
                   "shadow_pass_ms", "tessellate_ms", "faces_drawn", "peak_mib"], rows)


# -- plots ------------------------------------------------------------------------------------
METHOD_TITLES = {"shadowvol": "shadowvol (tol 1e-2..1e-10; max distance to the zero set, measured by the solver)",
                 "contap": "Contap_Contour (points + chord midpoints)",
                 "hlr_exact": "HLRBRep_Algo outlines",
                 "polyalgo": "HLRBRep_PolyAlgo (BRepMesh deflection 1e-3, 1e-4 diag)"}


def gnuplot(script, out_dir):
    if not shutil.which("gnuplot"):
        print("run_bench: gnuplot not found, no plots (scripts/setup.sh installs gnuplot-nox)", flush=True)
        return
    path = os.path.join(out_dir, "tmp", "plot.gp")
    open(path, "w").write(script)
    subprocess.run(["gnuplot", path], check=True)


def read_csv(path):
    if not os.path.exists(path):
        return []
    return list(csv.DictReader(open(path)))


def plots(out):
    tmp = os.path.join(out, "tmp")
    os.makedirs(tmp, exist_ok=True)
    head = 'set terminal pngcairo noenhanced size 900,600 font ",11"\nset grid\nset key outside bottom center vertical\n'
    # Time against error, one plot per model
    rows = read_csv(os.path.join(out, "tradeoff.csv"))
    for model in sorted({r["model"] for r in rows}):
        lines = []
        for i, m in enumerate(("shadowvol", "contap", "hlr_exact", "polyalgo")):
            pts = [r for r in rows if r["model"] == model and r["method"] == m and r["time_ms"] and r["err_max_rel"]
                   and float(r["err_max_rel"]) > 0]
            if not pts:
                continue
            dat = os.path.join(tmp, "%s_%s.dat" % (model, m))
            with open(dat, "w") as f:
                for r in pts:
                    f.write("%s %s %s %s \"%s\"\n" % (r["time_ms"], r["time_min_ms"], r["time_max_ms"],
                                                     r["err_max_rel"], r["param"] if r["param"] != "-" else ""))
            style = "linespoints" if len(pts) > 1 else "points"
            lines.append("'%s' using 1:4:2:3 with xerrorbars pt %d ps 1.5 lc %d notitle, "
                         "'%s' using 1:4 with %s pt %d ps 1.5 lc %d title '%s', "
                         "'%s' using 1:4:5 with labels offset char 1,0.6 font ',8' notitle"
                         % (dat, 5 + 2 * i, i + 1, dat, style, 5 + 2 * i, i + 1, METHOD_TITLES[m], dat))
        if not lines:
            continue
        png = os.path.join(out, "tradeoff_%s.png" % model.rsplit(".", 1)[0])
        gnuplot(head + "set output '%s'\nset logscale xy\nset format y '%%.0e'\n"
                "set title '%s: silhouettes, light %s (time for all faces, median of reps; bars min..max)'\n"
                "set xlabel 'time (ms)'\nset ylabel 'max error / bbox diagonal (distance to the true silhouette)'\n"
                "plot %s\n" % (png, model, FIXED_LIGHT, ", ".join(lines)), out)
        print("wrote", png, flush=True)
    # Scaling with faces and lights: time (left) and peak memory (right)
    for name, x, xl in (("scaling_faces", "faces", "faces (torus_sphere instanced on a grid)"),
                        ("scaling_lights", "lights", "lights (teapot_mug)")):
        rows = read_csv(os.path.join(out, name + ".csv"))
        if not rows:
            continue
        dat = os.path.join(tmp, name + ".dat")
        with open(dat, "w") as f:
            for r in rows:
                f.write("%s %s %s %s %s %s %s\n" % (r[x], r["generation_ms"], r["generation_min"], r["generation_max"],
                                                    r["contours_ms"], r["cast_ms"], r["peak_mib"]))
        png = os.path.join(out, name + ".png")
        gnuplot(head + "set output '%s'\nset logscale x\nset logscale y\nset y2tics\nset logscale y2\n"
                "set title 'shadow-volume generation (shadowvol volume, 2 threads): median, bars min..max'\n"
                "set xlabel '%s'\nset ylabel 'time (ms)'\nset y2label 'peak memory (MiB)'\n"
                "plot '%s' using 1:2:3:4 with yerrorlines pt 7 title 'contours + cast', "
                "'%s' using 1:5 with linespoints pt 5 title 'contours', '%s' using 1:6 with linespoints pt 9 title 'cast', "
                "'%s' using 1:7 axes x1y2 with linespoints dt 2 pt 4 title 'peak memory (right axis)'\n"
                % (png, xl, dat, dat, dat, dat), out)
        print("wrote", png, flush=True)
    rows = read_csv(os.path.join(out, "render_size.csv"))
    if rows:
        dats = {}
        for sh in ("no", "yes"):
            dats[sh] = os.path.join(tmp, "render_size_%s.dat" % sh)
            with open(dats[sh], "w") as f:
                for r in rows:
                    if r["shadows"] == sh:
                        f.write("%s %s %s %s %s %s\n" % (int(r["side"]) ** 2, r["render_ms"], r["render_min"],
                                                         r["render_max"], r["shadow_pass_ms"], r["peak_mib"]))
        png = os.path.join(out, "render_size.png")
        gnuplot(head + "set output '%s'\nset logscale xy\nset y2tics\nset logscale y2\n"
                "set title 'render time against image size (teapot_mug, preset camera and light, 2 threads): median, bars min..max'\n"
                "set xlabel 'pixels (256^2 .. 4096^2)'\nset ylabel 'time (ms)'\nset y2label 'peak memory (MiB)'\n"
                "plot '%s' using 1:2:3:4 with yerrorlines pt 7 title 'with shadows', "
                "'%s' using 1:5 with linespoints pt 9 title 'of which shadow pass', "
                "'%s' using 1:2:3:4 with yerrorlines pt 5 title 'without shadows', "
                "'%s' using 1:6 axes x1y2 with linespoints dt 2 pt 4 title 'peak memory, with shadows (right axis)'\n"
                % (png, dats["yes"], dats["yes"], dats["no"], dats["yes"]), out)
        print("wrote", png, flush=True)
    rows = read_csv(os.path.join(out, "render_offview.csv"))
    if rows:
        dat = os.path.join(tmp, "render_offview.dat")
        base = int(rows[0]["shadow_surfaces"])  # the scene alone (no copies)
        with open(dat, "w") as f:
            for r in rows:
                f.write("%d %s %s %s %s %s \"%s culled\"\n" % (int(r["shadow_surfaces"]) - base, r["render_ms"],
                                                             r["render_min"], r["render_max"], r["shadow_pass_ms"],
                                                             r["peak_mib"], r["culled"]))
        png = os.path.join(out, "render_offview.png")
        gnuplot(head + "set output '%s'\nset y2tics\n"
                "set title 'render time against shadow surfaces outside the view (torus_sphere + copies beside it, 500x350)'\n"
                "set xlabel 'shadow surfaces of the copies outside the view (labels: surfaces the renderer culled, of all)'\n"
                "set ylabel 'time (ms)'\nset y2label 'peak memory (MiB)'\nset yrange [0:*]\nset y2range [0:*]\n"
                "plot '%s' using 1:2:3:4 with yerrorlines pt 7 title 'render', "
                "'%s' using 1:2:7 with labels offset char 0,1 font ',8' notitle, "
                "'%s' using 1:5 with linespoints pt 9 title 'shadow pass', "
                "'%s' using 1:6 axes x1y2 with linespoints dt 2 pt 4 title 'peak memory (right axis)'\n"
                % (png, dat, dat, dat, dat), out)
        print("wrote", png, flush=True)


# -- markdown tables (summary.md, pasted into the README's Performance section) ------------------
def g3(x, digits=3):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x) if x else "-"
    if v == int(v) and abs(v) < 1e7:
        return str(int(v))
    return "%.*g" % (digits, v) if abs(v) < 10 ** digits else "%.0f" % v


def md_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def summary(out):
    parts = []
    rows = read_csv(os.path.join(out, "tradeoff.csv"))
    if rows:
        table = []
        for model in sorted({r["model"] for r in rows}, key=lambda m: [r["model"] for r in rows].index(m)):
            mr = [r for r in rows if r["model"] == model]
            pick = lambda m, p: next((r for r in mr if r["method"] == m and r["param"] == p), None)

            def cell(r):
                if not r or not r["time_ms"]:
                    return (r or {}).get("status", "-")
                return "%s ms / %s" % (g3(r["time_ms"]), g3(r["err_max_rel"], 2))
            table.append([model.rsplit(".", 1)[0], cell(pick("shadowvol", "0.0001")), cell(pick("shadowvol", "1e-07")),
                          cell(pick("shadowvol", "1e-10")), cell(pick("contap", "-")), cell(pick("hlr_exact", "-")),
                          cell(pick("polyalgo", "0.001")), cell(pick("polyalgo", "0.0001"))])
        parts.append("Time (median) / max error relative to the diagonal, light %s:\n\n" % FIXED_LIGHT + md_table(
            ["model", "shadowvol 1e-4", "shadowvol 1e-7", "shadowvol 1e-10", "Contap", "HLRBRep_Algo",
             "PolyAlgo 1e-3", "PolyAlgo 1e-4"], table))
    rows, prune = read_csv(os.path.join(out, "skipping.csv")), read_csv(os.path.join(out, "pruning.csv"))
    edges = read_csv(os.path.join(out, "edge_skip.csv"))
    if rows:
        table = []
        for r in rows:
            p_on = next((p for p in prune if p["model"] == r["model"] and p["light"] == r["light"] and p["prune"] == "on"), None)
            p_off = next((p for p in prune if p["model"] == r["model"] and p["light"] == r["light"] and p["prune"] == "off"), None)
            speed = ("%s (%s → %s ms%s)" % (g3(float(p_off["time_ms"]) / float(p_on["time_ms"])), g3(p_on["time_ms"]),
                                            g3(p_off["time_ms"]), ", bound hit on %s faces" % p_off["faces_unfinished"]
                                            if p_off["faces_unfinished"] != "0" else "")) if p_on and p_off else "-"
            e_on = next((e for e in edges if e["model"] == r["model"] and e["light"] == r["light"] and e["decide_by_sign"] == "on"), None)
            e_off = next((e for e in edges if e["model"] == r["model"] and e["light"] == r["light"] and e["decide_by_sign"] == "off"), None)
            espeed = ("%s (%s → %s ms%s)" % (g3(float(e_off["time_ms"]) / float(e_on["time_ms"])), g3(e_on["time_ms"]),
                                             g3(e_off["time_ms"]), "" if e_off["same_pieces_as_on"] == "1" else ", PIECES DIFFER"))\
                if e_on and e_off else "-"
            table.append([r["model"].rsplit(".", 1)[0], r["light"], r["faces"], "%s / %s" % (r["patches_visited"], r["patches_pruned"]),
                          "%s / %s" % (r["shared_edges"], r["shared_edges_skipped"]),
                          "%s / %s" % (r["coedges_composed"], r["coedges_certain"]),
                          "%s / %s" % (r["render_shadow_surfaces"], r["render_culled"]) if r["render_shadow_surfaces"] else "-",
                          g3(r["read_ms"]), g3(r["contours_ms"]), g3(r["cast_ms"]), g3(r["render_ms_500x350"]), speed, espeed])
        parts.append(md_table(["model", "light", "faces", "patches visited / pruned", "shared edges tested / skipped",
                               "co-edges composed / decided by sign", "shadow surfaces / culled (render)", "read ms",
                               "contours ms", "cast ms", "render ms (500x350)", "patch pruning off: slow-down",
                               "edge sign skips off: slow-down"], table))
    for name, cols in (("scaling_faces", ["instances", "faces", "step_mib", "reps", "generation_ms", "generation_min",
                                           "generation_max", "contours_ms", "cast_ms", "read_ms", "write_ms",
                                           "shadow_surfaces", "peak_mib"]),
                       ("scaling_lights", ["lights", "reps", "generation_ms", "generation_min", "generation_max",
                                           "contours_ms", "cast_ms", "shadow_surfaces", "peak_mib"]),
                       ("render_size", ["side", "shadows", "reps", "render_ms", "render_min", "render_max",
                                        "tessellate_ms", "raster_ms", "shadow_pass_ms", "peak_mib"]),
                       ("render_speed", ["sample", "size", "reps", "exact_ms", "exact_min", "exact_max",
                                         "exact_shadow_pass_ms", "map2048_ms", "map2048_min", "map2048_max",
                                         "exact_over_map"]),
                       ("render_offview", ["copies_outside", "shadow_surfaces", "culled", "reps", "render_ms",
                                           "render_min", "render_max", "shadow_pass_ms", "tessellate_ms", "peak_mib"])):
        rows = read_csv(os.path.join(out, name + ".csv"))
        if rows:
            parts.append("%s.csv:\n\n" % name + md_table(cols, [[g3(r[c]) for c in cols] for r in rows]))
    path = os.path.join(out, "summary.md")
    open(path, "w").write("\n".join(parts))
    print("wrote", path, flush=True)


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    build, out = args[0], args[1]
    reps = int(args[args.index("--reps") + 1]) if "--reps" in args else 3
    max_inst = int(args[args.index("--max-instances") + 1]) if "--max-instances" in args else 1000
    quick = "--quick" in args
    os.makedirs(out, exist_ok=True)
    if "--plots-only" not in args:
        b = Bench(build, out, 1 if quick else reps, 2 if quick else max_inst, quick)
        steps = (b.skipping, b.scaling_faces, b.scaling_lights, b.render_size, b.render_offview, b.render_speed)
        if "--only" in args:
            only = args[args.index("--only") + 1].split(",")
            steps = [st for st in steps if st.__name__ in only]
        for step in steps:
            t0 = time.monotonic()
            step()
            print("run_bench: %s took %.0f s" % (step.__name__, time.monotonic() - t0), flush=True)
    plots(out)
    summary(out)


if __name__ == "__main__":
    main()
