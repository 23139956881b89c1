#!/usr/bin/env python3
"""Table 1 of the paper, re-measured: for the paper's three scenes, time to render without
shadows, to generate the shadow volumes, and to render with shadows, at 500x350 (one sample per
pixel, as in the paper) and at 1920x1080, beside the paper's DEC 5000/240 figures. Medians (with
min and max) of repeated runs of `shadowvol render`, from its report's stage times.
Usage: bench/table1.py BUILD_DIR OUT_DIR [--reps N] [--reps-large M]   (writes table1.csv,
table1.md, images; M repetitions at 1920x1080, default N)"""
import json
import os
import statistics
import subprocess
import sys

PAPER = {"pawn": (68, 23, 792), "torus_sphere": (58, 15, 625), "teapot_mug": (94, 38, 202)}
SIZES = ("500x350", "1920x1080")


def main():
    build, out = sys.argv[1], sys.argv[2]
    reps = int(sys.argv[sys.argv.index("--reps") + 1]) if "--reps" in sys.argv else 5
    reps_large = int(sys.argv[sys.argv.index("--reps-large") + 1]) if "--reps-large" in sys.argv else reps
    os.makedirs(out, exist_ok=True)
    sv = os.path.join(build, "cli", "shadowvol")
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    rows = []
    for scene in ("pawn", "torus_sphere", "teapot_mug"):
        model = os.path.join(here, "samples", scene + ".step")
        preset = os.path.join(here, "samples", scene + ".scene")
        for size in SIZES:
            t = {"plain": [], "volumes": [], "shadows": []}
            for r in range(reps if size == SIZES[0] else reps_large):
                for mode in ("plain", "shadows"):
                    png = os.path.join(out, "%s_%s_%s.png" % (scene, size, mode))
                    rep = os.path.join(out, "report.json")
                    cmd = [sv, "render", model, "--scene", preset, "--size", size, "-o", png, "--report", rep]
                    if mode == "plain":
                        cmd.append("--no-shadows")
                    subprocess.run(cmd, check=True)
                    ms = json.load(open(rep))["timing_ms"]
                    if mode == "plain":
                        t["plain"].append(ms["render"])
                    else:
                        t["volumes"].append(ms["contours"] + ms["cast"])
                        t["shadows"].append(ms["render"])
            med = {k: statistics.median(v) for k, v in t.items()}
            rows.append((scene, size, med, {k: (min(v), max(v)) for k, v in t.items()}))
            print(scene, size, {k: round(v, 1) for k, v in med.items()}, flush=True)
    with open(os.path.join(out, "table1.csv"), "w") as f:
        f.write("scene,size,without_shadows_ms,volume_generation_ms,with_shadows_ms,"
                "without_min,without_max,volumes_min,volumes_max,with_min,with_max\n")
        for scene, size, med, rng in rows:
            f.write("%s,%s,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f\n" % (
                scene, size, med["plain"], med["volumes"], med["shadows"], *rng["plain"], *rng["volumes"], *rng["shadows"]))
    with open(os.path.join(out, "table1.md"), "w") as f:
        f.write("| scene | size | without shadows | shadow-volume generation | with shadows | paper (DEC 5000/240, 500x350): without / generation / with |\n")
        f.write("|---|---|---|---|---|---|\n")
        for scene, size, med, rng in rows:
            p = PAPER[scene]
            f.write("| %s | %s | %.2f s | %.3f s | %.2f s | %s |\n" % (
                scene, size, med["plain"] / 1e3, med["volumes"] / 1e3, med["shadows"] / 1e3,
                "%d / %d / %d s" % p if size == "500x350" else ""))
    print(open(os.path.join(out, "table1.md")).read())


if __name__ == "__main__":
    main()
