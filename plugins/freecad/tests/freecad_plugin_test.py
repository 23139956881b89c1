# The FreeCAD plugin end to end, run headless by freecadcmd (run_freecad_test.sh installs the
# plugin into a fresh HOME first). Each command of the plugin runs on a sample opened by
# FreeCAD's own STEP reader (Part.insert), and its result is checked against an independent
# source: the `shadowvol` command run on the same STEP file (its --report JSON, its output files
# read back by FreeCAD), FreeCAD's own measures of the result (Face.Area, the surfaces' degrees,
# distances to the command's piece points) and a PNG decoder written here.
# freecadcmd exits 0 on an uncaught exception: everything runs inside one try, and any
# mismatch or error ends with sys.exit(1).
# Environment: SV_SOURCE_DIR (the repository), SV_SHADOWVOL_EXE (the command), SV_WORK_DIR.
import collections
import json
import os
import subprocess
import sys
import traceback

# Tolerances (named, relative unless said otherwise).
AREA_REL_TOL = 1e-5          # FreeCAD's Face.Area against the command's BRepGProp areas
TOTAL_AREA_REL_TOL = 1e-5    # sums of areas (classes, shadow surfaces)
# Accessibility pieces lie on the faces' B-spline forms with rational (circle) pcurves, where
# FreeCAD's Face.Area (BRepGProp at its fixed default order) is off by up to 6e-4: a half
# cylinder of part_undercut's hole, exactly pi*0.2*1.2 = 0.7539822, reads 0.7544550 there, its
# top face (exactly 11.748673, the file's own plane) 11.755213. The report's areas are the exact
# ones (tests/access: against analytic areas to 1e-6).
ACCESS_AREA_REL_TOL = 1e-3
POINT_ON_FACE_REL_TOL = 1e-6  # a piece's point on a face: distance / bounding-box diagonal
SHADOW_FRACTION_TOL = 0.002  # |shadowed fraction (plugin) - shadowed fraction (command)|, absolute
MASK_DIFF_FRACTION_TOL = 0.005  # pixels whose mask value differs, fraction of all pixels

SOURCE = os.environ["SV_SOURCE_DIR"]
EXE = os.environ["SV_SHADOWVOL_EXE"]
WORK = os.environ["SV_WORK_DIR"]
SAMPLES = os.path.join(SOURCE, "samples")
sys.path.insert(0, os.path.join(SOURCE, "tests"))
from png_read import read_png  # noqa: E402
TORUS = os.path.join(SAMPLES, "torus_sphere.step")
UNDERCUT = os.path.join(SAMPLES, "part_undercut.step")
TORUS_LIGHT = "dir:-1,-0.3,-0.5"      # the light of samples/torus_sphere.scene
UNDERCUT_DIR = (0.05, 0.03, -1.0)     # samples/part_undercut.scene's tilted vertical pull
RENDER_SIZE = (200, 140)

checks = 0


class Mismatch(Exception):
    pass


def check(condition, what):
    global checks
    if not condition:
        raise Mismatch(what)
    checks += 1


def say(text):
    print("freecad_plugin_test: " + text, flush=True)


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def cli(*args):
    """Run the command; (exit code, stderr)."""
    p = subprocess.run([EXE] + [str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stderr.strip()


def cli_ok(*args):
    code, err = cli(*args)
    if code != 0:
        raise Mismatch("shadowvol %s: exit %d: %s" % (args[0], code, err))


def shadowed(pixel):
    """A mask pixel in the shadow of some light (0 no surface, 255 lit by every light, 100 shadowed)."""
    return pixel[0] == 100


def open_sample(doc, path):
    """The sample as FreeCAD's STEP reader gives it, as one Part::Feature."""
    import Part
    obj = doc.addObject("Part::Feature", os.path.splitext(os.path.basename(path))[0])
    obj.Shape = Part.read(path)
    check(len(obj.Shape.Faces) > 0, "Part.read(%s) gave faces" % path)
    return obj


def test_loaded(FreeCAD):
    import shadowvol
    import shadowvol_freecad
    mod = os.path.join(FreeCAD.getUserAppDataDir(), "Mod", "ShadowVol")
    check(os.path.dirname(os.path.abspath(shadowvol_freecad.__file__)) == os.path.abspath(mod),
          "the plugin is loaded from FreeCAD's Mod folder %s (got %s)" % (mod, shadowvol_freecad.__file__))
    check(os.path.dirname(os.path.dirname(os.path.abspath(shadowvol.__file__))) == os.path.abspath(mod),
          "the package is loaded from the plugin's folder (got %s)" % shadowvol.__file__)
    say("ok: plugin and module loaded from " + mod)


def test_shadow_volume(FreeCAD, doc):
    import Part
    import shadowvol_freecad as sv
    obj = open_sample(doc, TORUS)
    vol = sv.shadow_volume(obj, TORUS_LIGHT)
    out, rep = os.path.join(WORK, "volume.step"), os.path.join(WORK, "volume.json")
    cli_ok("volume", TORUS, "--light", TORUS_LIGHT, "-o", out, "--report", rep)
    report = json.load(open(rep))
    surfaces = report["lights"][0]["surfaces"]
    faces = vol.Shape.Faces
    check(len(faces) == len(surfaces) > 0,
          "shadow volume: %d faces, the command's report %d surfaces" % (len(faces), len(surfaces)))
    check(len(vol.FaceNames) == len(faces), "shadow volume: one name per face")
    plugin = json.loads(vol.Report)["lights"][0]["surfaces"]
    key = lambda s: (s["kind"], s["occlusion_count"], s["source_face"], s.get("source_edge", 0))
    check(sorted(map(key, plugin)) == sorted(map(key, surfaces)),
          "shadow volume: the surfaces' kinds, counts and sources match the command's")
    for f in faces:
        check(isinstance(f.Surface, Part.BSplineSurface) and f.Surface.VDegree == 1,
              "shadow volume: every face is a B-spline surface of degree 1 in V")
    # The command's own file, read by FreeCAD: same faces, same total area.
    theirs = Part.read(out).Faces
    check(len(theirs) == len(faces), "shadow volume: %d faces in the command's STEP as FreeCAD reads it, %d here"
          % (len(theirs), len(faces)))
    a, b = sum(f.Area for f in faces), sum(f.Area for f in theirs)
    check(rel(a, b) < TOTAL_AREA_REL_TOL, "shadow volume: total area %.9g here, %.9g in the command's file" % (a, b))
    say("ok: shadow volume, %d surfaces as the command's, total area %.6g (command %.6g)" % (len(faces), a, b))


def test_accessibility(FreeCAD, doc):
    import Part
    import shadowvol_freecad as sv
    obj = open_sample(doc, UNDERCUT)
    acc = sv.accessibility(obj, UNDERCUT_DIR)
    d = ",".join("%.17g" % x for x in UNDERCUT_DIR)
    out, rep = os.path.join(WORK, "access.step"), os.path.join(WORK, "access.json")
    cli_ok("access", UNDERCUT, "--dir", d, "-o", out, "--report", rep)
    report = json.load(open(rep))
    pieces = [p for f in report["faces"] for p in f["pieces"]]
    faces = acc.Shape.Faces
    check(len(faces) == len(pieces), "accessibility: %d faces, the command's report %d pieces" % (len(faces), len(pieces)))
    check(len(acc.FaceClasses) == len(faces), "accessibility: one class per face")
    check(collections.Counter(acc.FaceClasses) == collections.Counter(p["class"] for p in pieces),
          "accessibility: class counts %s here, %s in the report"
          % (dict(collections.Counter(acc.FaceClasses)), dict(collections.Counter(p["class"] for p in pieces))))
    # Areas per class: FreeCAD's Face.Area against the report's.
    mine, theirs = collections.defaultdict(float), collections.defaultdict(float)
    for f, c in zip(faces, acc.FaceClasses):
        mine[c] += f.Area
    for p in pieces:
        theirs[p["class"]] += p["area"]
    for c in theirs:
        check(rel(mine[c], theirs[c]) < ACCESS_AREA_REL_TOL,
              "accessibility: area of class %s %.9g here (Face.Area), %.9g in the report" % (c, mine[c], theirs[c]))
    check(rel(acc.AccessibleArea, report["accessible_area"]) < TOTAL_AREA_REL_TOL, "accessibility: accessible area")
    # Every piece of the report: the face of the result through its point has its class and area.
    diag = obj.Shape.BoundBox.DiagonalLength
    for p in pieces:
        v = Part.Vertex(FreeCAD.Vector(*p["point"]))
        dist = [(f.distToShape(v)[0], i) for i, f in enumerate(faces)]
        best, i = min(dist)
        check(best < POINT_ON_FACE_REL_TOL * diag, "accessibility: a face through the piece point %s (nearest %.3g)" % (p["point"], best))
        check(acc.FaceClasses[i] == p["class"], "accessibility: the face through %s is %s, the report says %s"
              % (p["point"], acc.FaceClasses[i], p["class"]))
        check(rel(faces[i].Area, p["area"]) < ACCESS_AREA_REL_TOL, "accessibility: the face through %s has area %.9g, the report %.9g"
              % (p["point"], faces[i].Area, p["area"]))
    # Colours as the command's STEP output: accessible green, inaccessible red (back-facing grey).
    for cls, rgb in zip(acc.FaceClasses, acc.FaceColors):
        r, g, b = (float(x) for x in rgb.split(","))
        if cls == "accessible":
            check(g > r and g > b, "accessibility: accessible faces are green (%s)" % rgb)
        elif cls == "shadowed":
            check(r > g and r > b, "accessibility: shadowed faces are red (%s)" % rgb)
    check(any(c == "shadowed" for c in acc.FaceClasses) and any(c == "accessible" for c in acc.FaceClasses),
          "accessibility: the undercut part has accessible and shadowed faces")
    say("ok: accessibility, %d pieces, classes %s, areas as the command's report"
        % (len(faces), dict(collections.Counter(acc.FaceClasses))))
    return obj


def test_render(FreeCAD, doc):
    import shadowvol_freecad as sv
    obj = open_sample(doc, TORUS)
    scene = os.path.join(SAMPLES, "torus_sphere.scene")
    path = os.path.join(WORK, "plugin_render.png")
    result = sv.render_with_shadows(obj, scene=scene, size=RENDER_SIZE, shadow_mask=True, path=path)
    mask_path = os.path.join(WORK, "plugin_mask.png")
    with open(mask_path, "wb") as f:
        f.write(result["shadow_mask"])
    cli_png, cli_mask = os.path.join(WORK, "render.png"), os.path.join(WORK, "mask.png")
    cli_ok("render", TORUS, "--scene", scene, "--size", "%dx%d" % RENDER_SIZE, "-o", cli_png, "--shadow-mask", cli_mask)
    w, h, _ = read_png(path)
    cw, ch, _ = read_png(cli_png)
    check((w, h) == RENDER_SIZE == (cw, ch), "render: image %dx%d, the command's %dx%d, asked %dx%d" % ((w, h, cw, ch) + RENDER_SIZE))
    check((result["width"], result["height"]) == RENDER_SIZE, "render: the result's size")
    _, _, mine = read_png(mask_path)
    _, _, theirs = read_png(cli_mask)
    n = w * h
    values = set(p[0] for row in theirs for p in row) | set(p[0] for row in mine for p in row)
    check(values <= {0, 100, 255}, "render: mask values %s, expected 0, 100 and 255 only" % sorted(values))
    fm = sum(shadowed(p) for row in mine for p in row) / n
    ft = sum(shadowed(p) for row in theirs for p in row) / n
    differ = sum(shadowed(a) != shadowed(b) for ra, rb in zip(mine, theirs) for a, b in zip(ra, rb)) / n
    check(ft > 0.01, "render: the command's mask has shadows (%.4f)" % ft)
    check(abs(fm - ft) < SHADOW_FRACTION_TOL, "render: shadowed fraction %.5f here, %.5f from the command" % (fm, ft))
    check(differ < MASK_DIFF_FRACTION_TOL, "render: %.5f of the mask's pixels differ from the command's" % differ)
    say("ok: render %dx%d, shadowed fraction %.4f (command %.4f), %.4f of the pixels differ" % (w, h, fm, ft, differ))
    return obj


def test_bad_input(FreeCAD, doc, part, torus):
    import shadowvol
    import shadowvol_freecad as sv
    # No selection (headless) and an object without a face: SelectionError.
    for what, obj in (("no selection", None), ("an object without a shape", doc.addObject("App::FeaturePython", "NoShape")),
                      ("an empty shape", doc.addObject("Part::Feature", "Empty"))):
        try:
            sv.accessibility(obj, UNDERCUT_DIR)
            raise Mismatch("bad input: %s was accepted" % what)
        except sv.SelectionError as e:
            check(str(e) != "", "bad input: %s: %s" % (what, e))
            say("ok: %s refused: %s" % (what, e))
    # Nonsense directions and lights: shadowvol.Error with the command's own message and code.
    cases = [
        (lambda: sv.accessibility(part, (0, 0, 0)), ["access", UNDERCUT, "--dir", "0,0,0", "-o", os.path.join(WORK, "x.step")]),
        (lambda: sv.accessibility(part, "nan,0,1"), ["access", UNDERCUT, "--dir", "nan,0,1", "-o", os.path.join(WORK, "x.step")]),
        (lambda: sv.shadow_volume(torus, "lamp:1,2,3"), ["volume", TORUS, "--light", "lamp:1,2,3", "-o", os.path.join(WORK, "x.step")]),
        (lambda: sv.render_with_shadows(torus, "dir:0,0,0", size=RENDER_SIZE),
         ["render", TORUS, "--light", "dir:0,0,0", "--size", "%dx%d" % RENDER_SIZE, "-o", os.path.join(WORK, "x.png")]),
        (lambda: sv.render_with_shadows(torus, "dir:0,0,-1", size=(0, 10)),
         ["render", TORUS, "--light", "dir:0,0,-1", "--size", "0x10", "-o", os.path.join(WORK, "x.png")]),
    ]
    for call, args in cases:
        code, message = cli(*args)
        check(code != 0 and message.startswith("shadowvol: "), "bad input: the command refuses %s" % args)
        try:
            call()
            raise Mismatch("bad input: accepted: %s" % args)
        except shadowvol.Error as e:
            check(str(e) == message, "bad input: message %r, the command's %r" % (str(e), message))
            check(e.exit_code == code, "bad input: exit code %d, the command's %d" % (e.exit_code, code))
            say("ok: refused as the command: %s" % message)
    # A missing file through the module itself: the command's message.
    code, message = cli("volume", os.path.join(WORK, "missing.step"), "--light", TORUS_LIGHT, "-o", os.path.join(WORK, "x.step"))
    try:
        shadowvol.volume(os.path.join(WORK, "missing.step"), TORUS_LIGHT)
        raise Mismatch("bad input: a missing file was accepted")
    except shadowvol.Error as e:
        check(str(e) == message and e.exit_code == code == 3, "bad input: missing file %r, the command's %r" % (str(e), message))
    # FreeCAD survives and the plugin still works.
    vol = sv.shadow_volume(torus, TORUS_LIGHT)
    check(len(vol.Shape.Faces) > 0, "after the refusals the plugin still computes")
    say("ok: FreeCAD and the plugin still work after the refusals")


def main():
    import FreeCAD
    os.makedirs(WORK, exist_ok=True)
    test_loaded(FreeCAD)
    doc = FreeCAD.newDocument("shadowvol_test")
    test_shadow_volume(FreeCAD, doc)
    part = test_accessibility(FreeCAD, doc)
    torus = test_render(FreeCAD, doc)
    test_bad_input(FreeCAD, doc, part, torus)
    say("done, %d checks passed" % checks)


try:
    main()
except SystemExit:
    raise
except BaseException as e:  # noqa: B902 (any failure must end with a non-zero exit code)
    traceback.print_exc()
    say("FAIL: %s" % e)
    sys.stdout.flush()
    sys.exit(1)
sys.exit(0)
