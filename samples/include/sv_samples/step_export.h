#pragma once
/// \file Writing named, coloured shapes to one AP214 STEP file through XCAF.

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <string>
#include <vector>

namespace sv::samples {

/// sRGB colour, each channel in [0, 1]: the numbers the STEP file's COLOUR_RGB holds (OCCT
/// keeps colours linear inside, Quantity_TOC_sRGB converts both ways).
struct Rgb {
  double r = 0.8;
  double g = 0.8;
  double b = 0.8;
};

/// A colour for one face of an object (the face must be a sub-shape of the object).
struct FaceColour {
  TopoDS_Face face;
  Rgb colour;
};

/// One top-level object of a STEP file: a product with a name and a surface colour.
struct StepObject {
  std::string name;                     ///< product name (TDataStd_Name of the label)
  TopoDS_Shape shape;                   ///< solid, shell or compound
  Rgb colour;                           ///< surface colour of the whole object
  std::vector<FaceColour> faceColours;  ///< optional per-face colours overriding `colour`
};

/// Fixed header values so that two runs write the same bytes.
constexpr const char* kStepTimeStamp = "2000-01-01T00:00:00";
constexpr const char* kStepOriginatingSystem = "shadowvol sv_make_samples";

/// Write `objects` as free shapes of one XCAF document to `path` (AP214, names and colours on),
/// with the FILE_NAME header fixed (time stamp kStepTimeStamp, no author). Throws
/// std::runtime_error naming the path if the transfer or the write fails.
void writeStepFile(const std::string& path, const std::vector<StepObject>& objects);

}  // namespace sv::samples
