#include "sv_samples/sample_set.h"

#include "sv_samples/sample_shapes.h"

#include <Standard_Failure.hxx>

#include <exception>
#include <fstream>
#include <utility>

namespace sv::samples {
namespace {

// Surface colours of the objects (RGB in [0, 1])
constexpr Rgb kSlabColour{0.55, 0.55, 0.52};
constexpr Rgb kPawnColour{0.93, 0.89, 0.78};
constexpr Rgb kTorusColour{0.80, 0.25, 0.20};
constexpr Rgb kSphereColour{0.25, 0.40, 0.80};
constexpr Rgb kTeapotColour{0.90, 0.90, 0.88};
constexpr Rgb kMugColour{0.20, 0.50, 0.45};
constexpr Rgb kMugHandleColour{0.85, 0.60, 0.20};
constexpr Rgb kUndercutPartColour{0.65, 0.68, 0.72};
constexpr Rgb kDraftPartColour{0.72, 0.62, 0.45};

// Scene presets (format: samples/scene_format.md). Lights are directions of travel, z is up.
constexpr const char* kPawnScene = R"(# Chess pawn on the ground slab (paper, Fig. 5). z is up; lengths in model units.
# Directional light from the upper front right; the pawn's shadow falls on the slab.
light = dir:-0.5,-0.35,-0.8
# Point-light variant, about the same direction seen from the pawn:
# light = point:2.5,1.75,5
eye = 6,-7,4
target = -0.5,-0.3,1
up = 0,0,1
fov = 30
size = 500x350
)";

constexpr const char* kTorusSphereScene = R"(# Floating torus (R = 2, r = 0.5, axis z, centre z = 1.5) and sphere (paper, Figs. 4, 6 and 8).
# The light travels 25.6 degrees below the torus's equatorial plane: seen from the light, the
# torus's inner silhouette is the four-cusp star of Sec. 4.1 (the cusps exist below about 30
# degrees). The sphere shades part of the torus; both shadows fall on the slab.
light = dir:-1,-0.3,-0.5
# Point-light variant on the same ray through the torus centre (also 25.6 degrees):
# light = point:6.9,2.1,5
eye = 5,-9,6
target = -0.8,-0.5,1
up = 0,0,1
fov = 40
size = 500x350
)";

constexpr const char* kTeapotMugScene = R"(# Utah teapot (open surface, 32 Bezier patches) and a mug (solid) on the ground slab (paper, Table 1).
# The light comes from behind the teapot (38 degrees high): the spout's shadow falls on the mug.
light = dir:0.7,0.35,-0.62
# Point-light variant, about the same direction seen from the teapot:
# light = point:-6.3,-3.15,7.1
eye = 0,-10,6
target = 0,0.5,1.2
up = 0,0,1
fov = 40
size = 500x350
)";

constexpr const char* kPartUndercutScene = R"(# Part with a true undercut: a T-slot along y whose 0.4 thick lips overhang the slot floor.
# Accessibility (paper, Sec. 1): the light direction is the direction of access; what is in
# shadow cannot be reached along it. No ground slab here: it would block access from below.
# Suggested access directions (--dir X,Y,Z, the direction the tool travels):
#   --dir 0,0,-1        vertical pull: the slot floor under the lips is shaded, an undercut
#   --dir 0.05,0.03,-1  the same, slightly tilted: exactly vertical access makes every vertical
#                       wall a silhouette face (V.n = 0 on the whole face), a degenerate case
#   --dir 0,1,0         along the slot: the whole slot is reachable from its end
#   --dir 0,0,1         from below: only the bottom face is reachable
light = dir:0,0,-1
eye = 5,-6,5
target = 0,0,0.5
up = 0,0,1
fov = 35
size = 500x350
)";

constexpr const char* kPartDraftScene = R"(# Part without undercut: a plate with a drafted boss (a loft, B-spline side) and a blind hole.
# Accessibility (paper, Sec. 1): the light direction is the direction of access; under a
# vertical pull nothing on the top side is in shadow. No ground slab here.
# Suggested access directions (--dir X,Y,Z, the direction the tool travels):
#   --dir 0,0,-1        vertical pull: everything seen from above is reachable, no undercut
#   --dir 0.05,0.03,-1  slightly tilted: avoids whole silhouette faces on the vertical walls
#   --dir 1,0,-0.2      from the side: the boss shades the plate behind it
light = dir:0,0,-1
eye = 6,-7,6
target = 0,0,0.6
up = 0,0,1
fov = 35
size = 500x350
)";

StepObject object(std::string name, TopoDS_Shape shape, Rgb colour) {
  StepObject o;
  o.name = std::move(name);
  o.shape = std::move(shape);
  o.colour = colour;
  return o;
}

}  // namespace

std::vector<SampleFile> buildSampleSet() {
  const TopoDS_Shape slab = makeGroundSlab();
  std::vector<SampleFile> set;

  set.push_back({"pawn", {object("ground_slab", slab, kSlabColour), object("pawn", makePawn(), kPawnColour)}, kPawnScene});

  set.push_back({"torus_sphere",
                 {object("ground_slab", slab, kSlabColour), object("torus", makeTorus(), kTorusColour),
                  object("sphere", makeSphere(), kSphereColour)},
                 kTorusSphereScene});

  // Mug: handle faces coloured apart from the body
  const Mug mug = makeMug();
  StepObject mugObject = object("mug", mug.solid, kMugColour);
  for (const TopoDS_Face& f : mug.handleFaces) mugObject.faceColours.push_back({f, kMugHandleColour});
  set.push_back({"teapot_mug",
                 {object("ground_slab", slab, kSlabColour), object("teapot", makeTeapot(), kTeapotColour), mugObject},
                 kTeapotMugScene});

  set.push_back({"part_undercut", {object("part_undercut", makePartUndercut(), kUndercutPartColour)}, kPartUndercutScene});
  set.push_back({"part_draft", {object("part_draft", makePartDraft(), kDraftPartColour)}, kPartDraftScene});
  return set;
}

WriteResult writeSampleSet(const std::string& outDir) {
  WriteResult result;
  std::string current = "building the samples";
  try {
    const std::vector<SampleFile> set = buildSampleSet();
    for (const SampleFile& sample : set) {
      const std::string stepPath = outDir + "/" + sample.stem + ".step";
      current = stepPath;
      writeStepFile(stepPath, sample.objects);
      result.files.push_back(stepPath);

      const std::string scenePath = outDir + "/" + sample.stem + ".scene";
      current = scenePath;
      std::ofstream scene(scenePath, std::ios::binary);
      scene << sample.sceneText;
      if (!scene) throw std::runtime_error("cannot write " + scenePath);
      result.files.push_back(scenePath);
    }
    result.ok = true;
  } catch (const Standard_Failure& e) {
    result.message = current + ": OpenCASCADE " + e.DynamicType()->Name() + ": " + e.GetMessageString();
  } catch (const std::exception& e) {
    result.message = current + ": " + e.what();
  }
  return result;
}

}  // namespace sv::samples
