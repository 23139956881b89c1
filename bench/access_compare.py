#!/usr/bin/env python3
"""Run `shadowvol access` on models with fixed pull directions and store the reports, or compare two
stored sets: faces[*].accessible_area must agree to a relative tolerance (default 1e-9); prints the
trace stage time (timing_ms.trace) and rays traced of both sets per model and direction.

  access_compare.py run CLI OUTDIR MODEL...      # writes OUTDIR/<model>__<dir>.json
  access_compare.py compare DIR_A DIR_B [--rel 1e-9]
"""
import json
import os
import subprocess
import sys

DIRS = ["0.3,0.5,-0.8", "0,0,-1"]


def key(model, d):
    return os.path.basename(model).split(".")[0] + "__" + d.replace(",", "_")


def run(cli, outdir, models):
    os.makedirs(outdir, exist_ok=True)
    for m in models:
        for d in DIRS:
            rep = os.path.join(outdir, key(m, d) + ".json")
            step = os.path.join("/tmp", "sv_access_compare_" + key(m, d) + ".step")
            r = subprocess.run([cli, "access", m, "--dir", d, "-o", step, "--report", rep],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                print(f"{key(m, d)}: exit {r.returncode}: {r.stderr.strip()[:200]}")
                continue
            with open(rep) as f:
                j = json.load(f)
            print(f"{key(m, d)}: trace {j.get('timing_ms', {}).get('trace')} ms, "
                  f"rays {j.get('stats', {}).get('rays_traced')}")


def compare(a, b, rel):
    bad = 0
    print("| report | trace ms A | trace ms B | speed-up | rays A | rays B | faces | max rel diff |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name in sorted(os.listdir(a)):
        if not name.endswith(".json"):
            continue
        pb = os.path.join(b, name)
        if not os.path.exists(pb):
            print(f"| {name} | missing in B |")
            bad += 1
            continue
        ja, jb = (json.load(open(p)) for p in (os.path.join(a, name), pb))
        fa, fb = ja.get("faces", []), jb.get("faces", [])
        worst = 0.0
        if len(fa) != len(fb):
            worst = float("inf")
        for x, y in zip(fa, fb):
            va, vb = x.get("accessible_area"), y.get("accessible_area")
            if va is None or vb is None:
                if va != vb:
                    worst = float("inf")
                continue
            scale = max(abs(va), abs(vb), 1e-300)
            worst = max(worst, abs(va - vb) / scale if va != vb else 0.0)
        ta, tb = ja.get("timing_ms", {}).get("trace", 0), jb.get("timing_ms", {}).get("trace", 0)
        ra, rb = ja.get("stats", {}).get("rays_traced"), jb.get("stats", {}).get("rays_traced")
        sp = ta / tb if tb else float("nan")
        flag = "" if worst <= rel else " **DIFFERS**"
        bad += worst > rel
        print(f"| {name[:-5]} | {ta:.1f} | {tb:.1f} | {sp:.1f}× | {ra} | {rb} | {len(fa)} | {worst:.2g}{flag} |")
    print("all agree" if bad == 0 else f"{bad} report(s) differ")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "run":
        run(sys.argv[2], sys.argv[3], sys.argv[4:])
    elif len(sys.argv) >= 4 and sys.argv[1] == "compare":
        rel = float(sys.argv[sys.argv.index("--rel") + 1]) if "--rel" in sys.argv else 1e-9
        sys.exit(compare(sys.argv[2], sys.argv[3], rel))
    else:
        print(__doc__)
        sys.exit(2)
