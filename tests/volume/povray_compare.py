#!/usr/bin/env python3
"""Shadow masks of `shadowvol render` against POV-Ray (issue 6): the same scene (each face
finely meshed by bench/pov_scene.cpp), camera and light, ray-traced three times — with the
light, with it shadowless, without it — so that a pixel is in shadow when the light adds
nothing there (cast shadows and faces turned from the light alike, the renderer's convention);
pixels where the light adds almost nothing even unshadowed (grazing) decide nothing.
The renderer's mask (`--shadow-mask`, issue 18's convention: 0 no surface, 255 surface lit by
every light, 100 surface in the shadow of at least one light) is read as it is written.
Outside a one-pixel band around POV-Ray's shadow and coverage edges, at most 0.1 % of the surface
pixels may disagree. The shadow-map baseline (1024², 2048², 4096² texels) is measured the same
way and printed beside it, and the anti-aliased render (--spp 4, whose mask is the pixel
centres') is held to the same bar (fixed cases only).

Usage: povray_compare.py SHADOWVOL SV_POV_SCENE SAMPLES_DIR WORK_DIR [--sweep SEED COUNT]
Without --sweep: the fixed CASES. With --sweep: COUNT seeded cameras for each family of
SWEEP_FAMILIES (issue 18): the eye inside a shadow volume (the sphere's and the torus's columns,
the pawn's, under the teapot's spout) or a near plane cutting one (the eye within half the near
distance of the sphere's column), looking outward and down with a wide field of view. The same
seed gives the same cameras.
"""
import math
import os
import random
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import png_read  # noqa: E402 (tests/png_read.py)

MAX_OUTSIDE_BAND = 0.001  # fraction of the pixels both images cover
SHADOW_MAPS = (1024, 2048, 4096)  # the baseline, reported side by side (not judged)
BAND = 1                  # pixels around POV-Ray's edges
GRAZING = 12              # the light must add more than this (sum of 8-bit RGB) unshadowed
SHADOW = 6                # ... and at most this where POV-Ray's light is blocked
MASK_NONE, MASK_SHADOWED, MASK_LIT = 0, 100, 255  # the renderer's mask values (issue 18)
NEAR_REL = 1e-4           # the renderer's near plane, relative to the model's diagonal

CASES = [
    # name, model, light, eye, target, size, fov
    ("torus_dir", "torus_sphere.step", "dir:-1,-0.3,-0.5", "5,-9,6", "-0.8,-0.5,1", "320x224", 40),
    ("torus_point", "torus_sphere.step", "point:6.9,2.1,5", "5,-9,6", "-0.8,-0.5,1", "320x224", 40),
    # The eye inside the torus's shadow (the ray from it to the light crosses the torus twice).
    ("torus_eye_in_shadow", "torus_sphere.step", "dir:-1,-0.3,-0.5", "-2.14,1.26,0.36", "3.4,0.6,2.2", "240x168", 40),
    # The eye inside the sphere's shadow column under its pole, looking away (issue 18; the eye's
    # count was taken on the tessellation, whose triangles meeting at the pole each counted).
    ("sphere_column_axis", "torus_sphere.step", "dir:0,0,-1", "3.4,0.6,0.7", "6,2,-0.8", "240x168", 100),
    ("sphere_column_off", "torus_sphere.step", "dir:0,0,-1", "3.6,0.4,0.5", "1.5,-2,-0.6", "240x168", 100),
    # The light along the torus's axis: its outer silhouette lies on the surface's periodic seam
    # and was reported from both sides of it (counted twice, the torus's hole drawn shadowed).
    ("torus_axis_light", "torus_sphere.step", "dir:0,0,-1", "5,-9,6", "-0.8,-0.5,1", "240x168", 40),
    ("pawn_dir", "pawn.step", "dir:-0.5,-0.35,-0.8", "3,-5,3", "0,0,1", "240x168", 40),
    ("pawn_point", "pawn.step", "point:3,2,5", "3,-5,3", "0,0,1", "240x168", 40),
    ("teapot_dir", "teapot_mug.step", "dir:0.7,0.35,-0.62", "6,-9,7", "0.5,0.5,1.2", "320x224", 40),
    ("teapot_point", "teapot_mug.step", "point:6,4,8", "6,-9,7", "0.5,0.5,1.2", "320x224", 40),
]

# The samples' solids, for keeping sweep eyes out of them (samples/src): the torus R = 2, r = 0.5
# about the z axis at z = 1.5, the sphere r = 0.8 at (3.4, 0.6, 2.2), the pawn's profile r(z) about
# the z axis, the teapot's body (Newell's, radius at most 2 about (-2, 0), height 3.15) and the mug
# (radius 1 about (3.5, 1), height 2, its handle out to 1.8 on +y).
SPHERE_C, SPHERE_R = (3.4, 0.6, 2.2), 0.8
PAWN_PROFILE = [(0.90, 0.00), (0.90, 0.10), (0.84, 0.20), (0.72, 0.27), (0.62, 0.36), (0.55, 0.48), (0.46, 0.70),
                (0.38, 1.00), (0.33, 1.30), (0.38, 1.40), (0.56, 1.46), (0.58, 1.52), (0.50, 1.58), (0.30, 1.64),
                (0.25, 1.72), (0.311, 1.849), (0.413, 2.010), (0.433, 2.236), (0.337, 2.443), (0.186, 2.559),
                (0.00, 2.60)]
CLEARANCE = 0.08  # the eye stays this far out of every solid and above the slab


def torus_sphere_clear(p):
    tube = math.hypot(math.hypot(p[0], p[1]) - 2.0, p[2] - 1.5)
    return tube > 0.5 + CLEARANCE and math.dist(p, SPHERE_C) > SPHERE_R + CLEARANCE and p[2] > CLEARANCE


def pawn_clear(p):
    r = math.hypot(p[0], p[1])
    near = [pr for pr, pz in PAWN_PROFILE if abs(pz - p[2]) < 0.25]
    return p[2] > CLEARANCE and (p[2] > 2.6 + CLEARANCE or r > max(near, default=0) + CLEARANCE)


def teapot_clear(p):
    body = math.hypot(p[0] + 2.0, p[1]) > 2.0 + CLEARANCE or p[2] > 3.2
    mug = math.hypot(p[0] - 3.5, p[1] - 1.0) > 1.8 + CLEARANCE or p[2] > 2.0 + CLEARANCE
    return p[2] > CLEARANCE and body and mug


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def across(d, rng, radius):
    """A random offset orthogonal to the unit vector d, of length at most radius."""
    a = (1.0, 0.0, 0.0) if abs(d[0]) < 0.6 else (0.0, 1.0, 0.0)
    e1 = unit((d[1] * a[2] - d[2] * a[1], d[2] * a[0] - d[0] * a[2], d[0] * a[1] - d[1] * a[0]))
    e2 = (d[1] * e1[2] - d[2] * e1[1], d[2] * e1[0] - d[0] * e1[2], d[0] * e1[1] - d[1] * e1[0])
    phi, rad = rng.uniform(0, 2 * math.pi), radius * math.sqrt(rng.random())
    return tuple(rad * (math.cos(phi) * e1[k] + math.sin(phi) * e2[k]) for k in range(3))


def in_shadow_of(interior, radius, light, clear, rng, t_min=0.0):
    """An eye on the ray from a point near `interior` (within radius, across the light) along the
    light's direction of travel, at least t_min from it (out of an open object such as the
    spout), between the object and the slab, out of every solid: the segment from it toward the
    light passes through the object."""
    d = unit(light)
    for _ in range(1000):
        off = across(d, rng, radius)
        p0 = tuple(interior[k] + off[k] for k in range(3))
        t_ground = (p0[2] - CLEARANCE) / -d[2]
        if t_ground <= t_min:
            continue
        t = rng.uniform(t_min, t_ground)
        eye = tuple(p0[k] + t * d[k] for k in range(3))
        if clear(eye):
            return eye
    raise RuntimeError("no clear eye found near %s" % (interior,))


def looking_out(eye, light, rng, fov):
    """A target on the slab around where the eye's shadow ray meets it (G), 0.5 to 3 further out,
    brought closer until G lies well inside the view (within 0.6 of the half field of view):
    the view shows the shadow the eye stands in and the lit slab beyond."""
    d = unit(light)
    t = eye[2] / -d[2]
    g = (eye[0] + t * d[0], eye[1] + t * d[1], 0.0)
    to_g = unit(tuple(g[k] - eye[k] for k in range(3)))
    phi, r = rng.uniform(0, 2 * math.pi), rng.uniform(0.5, 3.0)
    for _ in range(60):
        target = (g[0] + r * math.cos(phi), g[1] + r * math.sin(phi), 0.0)
        view = unit(tuple(target[k] - eye[k] for k in range(3)))
        if math.degrees(math.acos(max(-1.0, min(1.0, sum(view[k] * to_g[k] for k in range(3)))))) < 0.3 * fov:
            return target
        r *= 0.85
    return (g[0] + 0.05 * math.cos(phi), g[1] + 0.05 * math.sin(phi), 0.0)


def near_plane_cut(rng):
    """The eye within half the near distance of the sphere's vertical shadow column (radius 0.8
    about the vertical through its centre, under a light straight down), inside or outside it,
    looking into or out of the column."""
    diag = math.sqrt(12 ** 2 + 12 ** 2 + 3.2 ** 2)  # torus_sphere.step's box: the slab 12 x 12, z -0.2 .. 3
    phi, z = rng.uniform(0, 2 * math.pi), rng.uniform(0.3, 1.2)
    r = SPHERE_R + rng.choice((-1, 1)) * rng.uniform(0.1, 0.5) * NEAR_REL * diag
    eye = (SPHERE_C[0] + r * math.cos(phi), SPHERE_C[1] + r * math.sin(phi), z)
    sign = rng.choice((-1, 1))  # toward the axis or away from it
    reach = rng.uniform(0.8, 2.5)
    target = (eye[0] + sign * reach * math.cos(phi + rng.uniform(-0.6, 0.6)),
              eye[1] + sign * reach * math.sin(phi + rng.uniform(-0.6, 0.6)), 0.0)
    return eye, target


def torus_tube_point(rng):
    a = rng.uniform(0, 2 * math.pi)
    return (2.0 * math.cos(a), 2.0 * math.sin(a), 1.5)


# name, model, light (direction of travel), a camera maker: rng -> (eye, target).
SWEEP_FAMILIES = [
    ("sphere_column_down", "torus_sphere.step", (0, 0, -1),
     lambda rng, L: in_shadow_of(SPHERE_C, 0.7 * SPHERE_R, L, torus_sphere_clear, rng)),
    ("sphere_column_oblique", "torus_sphere.step", (-1, -0.3, -0.5),
     lambda rng, L: in_shadow_of(SPHERE_C, 0.7 * SPHERE_R, L, torus_sphere_clear, rng)),
    ("torus_column_down", "torus_sphere.step", (0, 0, -1),
     lambda rng, L: in_shadow_of(torus_tube_point(rng), 0.35, L, torus_sphere_clear, rng)),
    ("torus_column_oblique", "torus_sphere.step", (-1, -0.3, -0.5),
     lambda rng, L: in_shadow_of(torus_tube_point(rng), 0.3, L, torus_sphere_clear, rng)),
    ("pawn_shadow", "pawn.step", (-0.5, -0.35, -0.8),
     lambda rng, L: in_shadow_of((0.0, 0.0, 2.16), 0.3, L, pawn_clear, rng)),
    ("spout_shadow_oblique", "teapot_mug.step", (0.7, 0.35, -0.62),
     lambda rng, L: in_shadow_of((0.55, 0.0, 1.75), 0.08, L, teapot_clear, rng, 0.5)),
    ("spout_shadow_down", "teapot_mug.step", (0, 0, -1),
     lambda rng, L: in_shadow_of((0.55, 0.0, 1.75), 0.08, L, teapot_clear, rng, 0.5)),
]
NEAR_FAMILY = ("sphere_near_plane_cut", "torus_sphere.step", (0, 0, -1))


def sweep_cases(seed, count):
    """COUNT cameras per family, from one seeded generator per family (adding a family does not
    move the others' cameras)."""
    fmt = lambda v: ",".join("%.9g" % c for c in v)  # noqa: E731
    cases = []
    for k, (name, model, light, maker) in enumerate(SWEEP_FAMILIES + [NEAR_FAMILY + (None,)]):
        rng = random.Random(seed * 1000 + k)
        for i in range(count):
            fov = round(rng.uniform(70, 100), 1)
            if maker is None:
                eye, target = near_plane_cut(rng)
            else:
                eye = maker(rng, light)
                target = looking_out(eye, light, rng, fov)
            cases.append(("%s_%d" % (name, i), model, "dir:" + fmt(light), fmt(eye), fmt(target), "160x112", fov))
    return cases


def read_png(path):
    """(width, height, rows): rows[y][x] is the sum of the pixel's R, G and B (0..765)."""
    w, h, rows = png_read.read_png(path)
    return w, h, [[sum(p[:3]) for p in row] for row in rows]


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), r.stderr[-2000:]))


def read_mask(path):
    """The renderer's mask: rows[y][x] in (MASK_NONE, MASK_SHADOWED, MASK_LIT); anything else,
    or channels that differ, is an error."""
    w, h, rows = png_read.read_png(path)
    out = []
    for row in rows:
        for p in row:
            if p[0] != p[1] or p[1] != p[2] or p[0] not in (MASK_NONE, MASK_SHADOWED, MASK_LIT):
                sys.exit("%s: mask pixel %s is not one of 0, 100, 255 in every channel" % (path, p))
        out.append([p[0] for p in row])
    return w, h, out


def compare_case(shadowvol, pov_scene, samples, work, case, with_maps):
    """One case: POV-Ray's three images, the renderer's mask, the comparison. Returns ok."""
    name, model, light, eye, target, size, fov = case
    w, h = map(int, size.split("x"))
    base = os.path.join(work, name)
    images = {}
    for variant in ("normal", "shadowless", "none"):
        pov = "%s_%s.pov" % (base, variant)
        run([pov_scene, os.path.join(samples, model), "-o", pov, "--light", light, "--eye", eye, "--target", target,
             "--fov", str(fov), "--size", size, "--main-light", variant])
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
             "--fov", str(fov), "--size", size, "-o", base + tag + ".png", "--shadow-mask", base + tag + "_mask.png"] + extra)
        mask = read_mask(base + tag + "_mask.png")[2]
        common = mismatched = outside = 0
        first = []
        for y in range(h):
            for x in range(w):
                if not (decided[y][x] and mask[y][x] != MASK_NONE):
                    continue
                common += 1
                mine = mask[y][x] == MASK_SHADOWED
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
    if with_maps:
        # Anti-aliased (issue 19): the mask stays the pixel centres', held to the same bar.
        c4, m4, o4, _ = compare(["--spp", "4"], "_spp4")
        ok = ok and o4 <= MAX_OUTSIDE_BAND * c4
        maps.append("spp 4: %.4f %%" % (100.0 * o4 / max(c4, 1)))
    for n in SHADOW_MAPS if with_maps else ():
        c2, m2, o2, _ = compare(["--shadow-map", str(n)], "_map%d" % n)
        maps.append("map %d: %.3f %%" % (n, 100.0 * o2 / max(c2, 1)))
    print("%-26s %s common %6d shadowed %6d | volumes: mismatched %4d, outside the band %3d (%.4f %%) | %s %s" %
          (name, "ok  " if ok else "FAIL", common, shadowed, mismatched, outside, 100.0 * outside / max(common, 1),
           " | ".join(maps), first if first else ""), flush=True)
    if not ok:
        print("    camera: --light %s --eye %s --target %s --fov %s --size %s (%s)" % (light, eye, target, fov, size, model))
    return ok


def main():
    shadowvol, pov_scene, samples, work = sys.argv[1:5]
    sweep = sys.argv[5:8] if len(sys.argv) > 5 else None
    if sweep and (len(sweep) != 3 or sweep[0] != "--sweep"):
        sys.exit("usage: povray_compare.py SHADOWVOL SV_POV_SCENE SAMPLES_DIR WORK_DIR [--sweep SEED COUNT]")
    os.makedirs(work, exist_ok=True)
    cases = sweep_cases(int(sweep[1]), int(sweep[2])) if sweep else CASES
    failed = [c[0] for c in cases if not compare_case(shadowvol, pov_scene, samples, work, c, not sweep)]
    print("%d of %d cases within %.1f %% outside the band%s" %
          (len(cases) - len(failed), len(cases), 100 * MAX_OUTSIDE_BAND, "; failed: " + ", ".join(failed) if failed else ""))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
