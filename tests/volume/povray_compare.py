#!/usr/bin/env python3
"""Shadow masks of `shadowvol render` against POV-Ray (issue 6): the same scene (each face
finely meshed by bench/pov_scene.cpp), camera and light, ray-traced three times — with the
light, with it shadowless, without it — so that a pixel is in shadow when the light adds
nothing there (cast shadows and faces turned from the light alike, the renderer's convention);
pixels where the light adds almost nothing even unshadowed (grazing) decide nothing.
Outside a one-pixel band around POV-Ray's shadow and coverage edges, at most 0.1 % of the surface
pixels may disagree. The shadow-map baseline (1024², 2048², 4096² texels) is measured the same
way and printed beside it. Usage: povray_compare.py SHADOWVOL SV_POV_SCENE SAMPLES_DIR WORK_DIR
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import png_read  # noqa: E402 (tests/png_read.py)

MAX_OUTSIDE_BAND = 0.001  # fraction of the pixels both images cover
SHADOW_MAPS = (1024, 2048, 4096)  # the baseline, reported side by side (not judged)
BAND = 1                  # pixels around POV-Ray's edges
GRAZING = 12              # the light must add more than this (sum of 8-bit RGB) unshadowed
SHADOW = 6                # ... and at most this where POV-Ray's light is blocked

CASES = [
    # name, model, light, eye, target, size
    ("torus_dir", "torus_sphere.step", "dir:-1,-0.3,-0.5", "5,-9,6", "-0.8,-0.5,1", "320x224"),
    ("torus_point", "torus_sphere.step", "point:6.9,2.1,5", "5,-9,6", "-0.8,-0.5,1", "320x224"),
    # The eye inside the torus's shadow (the ray from it to the light crosses the torus twice).
    ("torus_eye_in_shadow", "torus_sphere.step", "dir:-1,-0.3,-0.5", "-2.14,1.26,0.36", "3.4,0.6,2.2", "240x168"),
    ("pawn_dir", "pawn.step", "dir:-0.5,-0.35,-0.8", "3,-5,3", "0,0,1", "240x168"),
    ("pawn_point", "pawn.step", "point:3,2,5", "3,-5,3", "0,0,1", "240x168"),
    ("teapot_dir", "teapot_mug.step", "dir:0.7,0.35,-0.62", "6,-9,7", "0.5,0.5,1.2", "320x224"),
    ("teapot_point", "teapot_mug.step", "point:6,4,8", "6,-9,7", "0.5,0.5,1.2", "320x224"),
]


def read_png(path):
    """(width, height, rows): rows[y][x] is the sum of the pixel's R, G and B (0..765)."""
    w, h, rows = png_read.read_png(path)
    return w, h, [[sum(p[:3]) for p in row] for row in rows]


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), r.stderr[-2000:]))


def main():
    shadowvol, pov_scene, samples, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    failed = False
    for name, model, light, eye, target, size in CASES:
        w, h = map(int, size.split("x"))
        base = os.path.join(work, name)
        images = {}
        for variant in ("normal", "shadowless", "none"):
            pov = "%s_%s.pov" % (base, variant)
            run([pov_scene, os.path.join(samples, model), "-o", pov, "--light", light, "--eye", eye, "--target", target,
                 "--fov", "40", "--size", size, "--main-light", variant])
            png = "%s_%s.png" % (base, variant)
            run(["povray", "-D", "-A", "+W%d" % w, "+H%d" % h, "+O" + png, pov])
            images[variant] = read_png(png)[2]
        lit, free, dark = images["normal"], images["shadowless"], images["none"]
        white = 3 * 255
        covered = [[free[y][x] != white for x in range(w)] for y in range(h)]
        decided = [[covered[y][x] and (free[y][x] - dark[y][x] > GRAZING or free[y][x] == dark[y][x]) for x in range(w)]
                   for y in range(h)]
        shadow = [[lit[y][x] - dark[y][x] <= SHADOW for x in range(w)] for y in range(h)]

        def compare(extra, tag):
            run([shadowvol, "render", os.path.join(samples, model), "--light", light, "--eye", eye, "--target", target,
                 "--fov", "40", "--size", size, "-o", base + tag + ".png", "--shadow-mask", base + tag + "_mask.png"] + extra)
            ours, mask = read_png(base + tag + ".png")[2], read_png(base + tag + "_mask.png")[2]
            common = mismatched = outside = 0
            first = []
            for y in range(h):
                for x in range(w):
                    if not (decided[y][x] and ours[y][x] != white):
                        continue
                    common += 1
                    mine = mask[y][x] > 0
                    if mine == shadow[y][x]:
                        continue
                    mismatched += 1
                    edge = any(0 <= x + dx < w and 0 <= y + dy < h and
                               (shadow[y + dy][x + dx] != shadow[y][x] or covered[y + dy][x + dx] != covered[y][x] or
                                not decided[y + dy][x + dx])
                               for dy in range(-BAND, BAND + 1) for dx in range(-BAND, BAND + 1))
                    if not edge:
                        outside += 1
                        if len(first) < 3:
                            first.append((x, y, "ours shadowed" if mine else "ours lit"))
            return common, mismatched, outside, first

        common, mismatched, outside, first = compare([], "_ours")
        shadowed = sum(shadow[y][x] and decided[y][x] for y in range(h) for x in range(w))
        ok = common > w * h // 10 and shadowed > common // 50 and outside <= MAX_OUTSIDE_BAND * common
        maps = []
        for n in SHADOW_MAPS:
            c2, m2, o2, _ = compare(["--shadow-map", str(n)], "_map%d" % n)
            maps.append("map %d: %.3f %%" % (n, 100.0 * o2 / max(c2, 1)))
        print("%-20s %s common %6d shadowed %6d | volumes: mismatched %4d, outside the band %3d (%.4f %%) | %s %s" %
              (name, "ok  " if ok else "FAIL", common, shadowed, mismatched, outside, 100.0 * outside / max(common, 1),
               " | ".join(maps), first if first else ""))
        failed = failed or not ok
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
