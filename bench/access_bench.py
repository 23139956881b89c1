#!/usr/bin/env python3
"""Accessibility benchmark (issue #16): `shadowvol access` whole-process time on every sample
part and every real part of ../shared/data/step, side by side in one run with what
OpenCASCADE alone takes to read the same file and run Contap_Contour on every face for the same
direction (build/bench/sv_contap_read). Medians of --reps runs each, alternating the two.

Usage: bench/access_bench.py BUILD OUT [--reps N] [--threads N] [--quick] [--models NAME,...]
Writes OUT/access.csv and OUT/access.md (the table in the README).
"""
import argparse
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SAMPLES = ["part_undercut", "part_draft", "pawn", "torus_sphere", "teapot_mug"]
# The real-part folder: $SV_SHARED_STEP_DIR, else ../shared/data/step beside the project (as the tests).
SHARED = os.environ.get("SV_SHARED_STEP_DIR") or os.path.join(os.path.dirname(ROOT), "shared", "data", "step")
DIRECTIONS = ["0,0,-1", "0.3,0.5,-0.8"]


def timed(cmd):
    """(exit code, wall seconds, stdout)."""
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return p.returncode, time.monotonic() - t0, p.stdout.decode(errors="replace")


def models(quick):
    out = [(s, os.path.join(ROOT, "samples", s + ".step")) for s in SAMPLES]
    if quick:
        return out[:1]
    if os.path.isdir(SHARED):
        for f in sorted(os.listdir(SHARED)):
            if f.lower().endswith((".step", ".stp")):
                out.append((os.path.splitext(f)[0], os.path.join(SHARED, f)))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--models", default="", help="comma-separated model names (file stems) to run; default all")
    a = ap.parse_args()
    sv = os.path.join(a.build, "cli", "shadowvol")
    contap = os.path.join(a.build, "bench", "sv_contap_read")
    os.makedirs(a.out, exist_ok=True)
    tmp = os.path.join(a.out, "access_tmp")
    os.makedirs(tmp, exist_ok=True)
    tmp_step, tmp_rep = os.path.join(tmp, "access.step"), os.path.join(tmp, "access.json")
    rows = []
    wanted = set(filter(None, a.models.split(",")))
    for name, path in models(a.quick):
        if wanted and name not in wanted:
            continue
        for d in DIRECTIONS[: 1 if a.quick else None]:
            acc, base, report, code, base_out = [], [], None, None, None
            for _ in range(a.reps):
                code, t, _ = timed([sv, "access", path, "--dir", d, "-o", tmp_step, "--report", tmp_rep,
                                    "--threads", str(a.threads)])
                acc.append(t)
                c2, t2, out = timed([contap, path, d])
                base.append(t2)
                if c2 == 0:
                    base_out = json.loads(out)
            if code not in (0, 4) or base_out is None:
                rows.append([name, d, code, "", "", "", "", "", "", "", "", "", ""])
                print("%s %s: exit %s" % (name, d, code), flush=True)
                continue
            report = json.load(open(tmp_rep))
            tm = report["timing_ms"]
            ma, mb = statistics.median(acc), statistics.median(base)
            rows.append([name, d, code, len(report["faces"]), report["stats"]["pieces"], "%.3f" % ma, "%.3f" % mb,
                         "%.2f" % (ma / mb), "%.0f" % tm["read"], "%.0f" % tm["contours"], "%.0f" % tm["trace"],
                         "%.0f" % tm["split"], "%.0f" % tm["classify"]])
            print("%-16s %-14s access %.3f s  read+Contap %.3f s  ratio %.2f" % (name, d, ma, mb, ma / mb), flush=True)
    header = ["model", "direction", "exit", "faces", "pieces", "access_s", "read_contap_s", "ratio", "read_ms",
              "contours_ms", "trace_ms", "split_ms", "classify_ms"]
    with open(os.path.join(a.out, "access.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    with open(os.path.join(a.out, "access.md"), "w") as f:
        f.write("| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n")
        for r in rows:
            f.write("| " + " | ".join(str(x) for x in r) + " |\n")
    shutil.rmtree(tmp, ignore_errors=True)
    print("wrote", os.path.join(a.out, "access.md"))


if __name__ == "__main__":
    sys.exit(main())
