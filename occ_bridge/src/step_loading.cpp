/// \file step_loading.cpp
#include "step_loading.h"

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Check.hxx>
#include <Interface_InterfaceModel.hxx>
#include <StepGeom_BSplineCurveWithKnotsAndRationalBSplineCurve.hxx>
#include <StepGeom_BSplineSurfaceWithKnotsAndRationalBSplineSurface.hxx>
#include <StepData_StepModel.hxx>
#include <StepGeom_CartesianPoint.hxx>
#include <Interface_Static.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <ShapeBuild_ReShape.hxx>
#include <ShapeFix_Shape.hxx>
#include <TCollection_AsciiString.hxx>
#include <TCollection_ExtendedString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopAbs_ShapeEnum.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <iterator>
#include <system_error>
#include <unordered_map>
#include <vector>

#include "heal_screen.h"
#include "occt_guard.h"
#include "quiet_messages.h"
#include "shadowvol/tolerances.h"

namespace sv::occ::detail {
namespace {

/// A coordinate or weight of a point or rational B-spline entity that is not finite or beyond
/// the solver's limit (sv::tol::kMaxCoordinate), or "": the healing after the transfer loops
/// for minutes on them (found by fuzz_step_read), and the solver would refuse them anyway.
std::string nonFiniteNumber(const Handle(Standard_Transient)& e, int id) {
  auto bad = [id](const char* what, double x) {
    if (std::isfinite(x) && std::abs(x) <= tol::kMaxCoordinate) return std::string();
    char v[32];
    std::snprintf(v, sizeof v, "%g", x);
    return "entity #" + std::to_string(id) + ": " + what + " " + v + " is not finite or beyond 1e30";
  };
  if (const auto p = Handle(StepGeom_CartesianPoint)::DownCast(e); !p.IsNull()) {
    for (int k = 1; k <= p->NbCoordinates(); ++k)
      if (std::string b = bad("coordinate", p->CoordinatesValue(k)); !b.empty()) return b;
  } else if (const auto s = Handle(StepGeom_BSplineSurfaceWithKnotsAndRationalBSplineSurface)::DownCast(e); !s.IsNull()) {
    for (int i = 1; i <= s->NbWeightsDataI(); ++i)
      for (int j = 1; j <= s->NbWeightsDataJ(); ++j)
        if (std::string b = bad("weight", s->WeightsDataValue(i, j)); !b.empty()) return b;
  } else if (const auto c = Handle(StepGeom_BSplineCurveWithKnotsAndRationalBSplineCurve)::DownCast(e); !c.IsNull()) {
    for (int i = 1; i <= c->NbWeightsData(); ++i)
      if (std::string b = bad("weight", c->WeightsDataValue(i)); !b.empty()) return b;
  }
  return {};
}

/// The STEP id of an entity on a reference cycle of the file's instances, or 0, from the text
/// itself: OpenCASCADE follows references recursively (derived attributes while it reads, the
/// translators while it transfers), so an oriented edge that is its own edge element or a
/// curve that is its own basis (found by fuzz_step_read) recurses until the stack overflows,
/// which no handler can catch. One pass over the text (strings and comments skipped), then an
/// iterative depth-first search.
long referenceCycle(const std::string& text) {
  std::unordered_map<long, std::vector<long>> refs;
  std::vector<long> order;
  long current = -1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\'') {  // a string ('' inside it toggles twice)
      const size_t e = text.find('\'', i + 1);
      if (e == std::string::npos) break;
      i = e;
    } else if (ch == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const size_t e = text.find("*/", i + 2);
      if (e == std::string::npos) break;
      i = e + 1;
    } else if (ch == ';') {
      current = -1;
    } else if (ch == '#' && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1]))) {
      size_t j = i + 1;
      long id = 0;
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j])) && id < (1L << 40)) id = id * 10 + (text[j++] - '0');
      size_t k = j;
      while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k < text.size() && text[k] == '=' && current < 0) {
        current = id;
        if (refs.emplace(id, std::vector<long>{}).second) order.push_back(id);
      } else if (current >= 0) {
        refs[current].push_back(id);
      }
      i = j - 1;
    }
  }
  std::unordered_map<long, char> state;  // absent: new, 1 on the path, 2 done
  std::vector<std::pair<long, size_t>> stack;  // entity, next reference to follow
  for (long root : order) {
    if (state.count(root)) continue;
    state[root] = 1;
    stack.emplace_back(root, 0);
    while (!stack.empty()) {
      auto& [e, next] = stack.back();
      const std::vector<long>& out = refs[e];
      if (next == out.size()) {
        state[e] = 2;
        stack.pop_back();
        continue;
      }
      const long r = out[next++];
      if (!refs.count(r)) continue;  // unresolved: OpenCASCADE reports it
      const auto it = state.find(r);
      if (it != state.end() && it->second == 1) return r;
      if (it == state.end()) {
        state[r] = 1;
        stack.emplace_back(r, 0);
      }
    }
  }
  return 0;
}

/// The first syntax error or unresolved reference the STEP parser recorded, or a non-finite
/// number, or "": the transfer dereferences the missing entities (a null handle in StepToGeom,
/// found by fuzz_step_read), so such a file is refused before it. Other read checks (e.g. a
/// name that is not a quoted string, common in real files) are tolerated as OpenCASCADE
/// tolerates them.
std::string brokenStructure(const Handle(Interface_InterfaceModel)& model) {
  if (model.IsNull()) return {};
  auto fatal = [](const Handle(Interface_Check)& c) -> std::string {
    if (c.IsNull()) return {};
    for (int k = 1; k <= c->NbFails(); ++k) {
      const std::string f = c->CFail(k);
      if (f.rfind("Undefined Parsing", 0) == 0 || f.rfind("Unresolved Reference", 0) == 0) return f;
    }
    return {};
  };
  if (std::string f = fatal(model->GlobalCheck(true)); !f.empty()) return f;
  const Handle(StepData_StepModel) step = Handle(StepData_StepModel)::DownCast(model);
  for (int i = 1; i <= model->NbEntities(); ++i) {
    if (std::string f = fatal(model->Check(i, true)); !f.empty()) return f;
    const int id = step.IsNull() ? i : step->IdentLabel(model->Value(i));
    if (std::string f = nonFiniteNumber(model->Value(i), id); !f.empty()) return f;
  }
  return {};
}

namespace fs = std::filesystem;

/// How many bytes at each end of the file are searched for the header and the trailer.
constexpr std::streamoff kStepProbeBytes = 4096;

std::string fail(const std::string& path, const std::string& reason) { return path + ": " + reason; }

// Name of a label, "" if none.
std::string labelName(const TDF_Label& label) {
  Handle(TDataStd_Name) name;
  if (!label.FindAttribute(TDataStd_Name::GetID(), name)) return {};
  return TCollection_AsciiString(name->Get(), '?').ToCString();
}

// Surface colour of a label (surface, else generic), if any.
std::optional<std::array<double, 3>> labelColor(const Handle(XCAFDoc_ColorTool)& colors, const TDF_Label& label) {
  Quantity_Color c;
  if (colors->GetColor(label, XCAFDoc_ColorSurf, c) || colors->GetColor(label, XCAFDoc_ColorGen, c))
    return std::array<double, 3>{c.Red(), c.Green(), c.Blue()};
  return std::nullopt;
}

// Attributes of `inner` with the blanks filled from `outer`.
FaceAttributes inherit(FaceAttributes inner, const FaceAttributes& outer) {
  if (inner.name.empty()) inner.name = outer.name;
  if (!inner.color) inner.color = outer.color;
  return inner;
}

/// Walks the XCAF label tree and records the attributes of every face of every part, keyed by
/// the face as it sits in the document's assembled shape (part face moved by the instance
/// locations) and, as a fallback, by the part's unlocated face.
class AttributeCollector {
 public:
  AttributeCollector(Handle(XCAFDoc_ShapeTool) shapes, Handle(XCAFDoc_ColorTool) colors)
      : shapes_(std::move(shapes)), colors_(std::move(colors)) {}

  void walk(const TDF_Label& label, const TopLoc_Location& loc, const FaceAttributes& outer) {
    FaceAttributes here = inherit({labelName(label), labelColor(colors_, label)}, outer);
    if (XCAFDoc_ShapeTool::IsReference(label)) {
      // An instance: its own name/colour override the part's defaults.
      TDF_Label referred;
      if (!XCAFDoc_ShapeTool::GetReferredShape(label, referred)) return;
      FaceAttributes part{labelName(referred), labelColor(colors_, referred)};
      FaceAttributes merged{here.name, here.color};
      if (merged.name.empty()) merged.name = part.name;
      if (!merged.color) merged.color = part.color;
      walkPart(referred, loc * XCAFDoc_ShapeTool::GetLocation(label), merged);
      return;
    }
    walkPart(label, loc, here);
  }

  FaceAttributeMap located, unlocated;

 private:
  void walkPart(const TDF_Label& label, const TopLoc_Location& loc, const FaceAttributes& here) {
    if (XCAFDoc_ShapeTool::IsAssembly(label)) {
      TDF_LabelSequence components;
      XCAFDoc_ShapeTool::GetComponents(label, components, false);
      for (int i = 1; i <= components.Length(); ++i) walk(components.Value(i), loc, here);
      return;
    }
    const TopoDS_Shape part = XCAFDoc_ShapeTool::GetShape(label);
    if (part.IsNull()) return;
    // Attributes of sub-shape labels (faces, shells, solids), most specific last.
    FaceAttributeMap own;
    TDF_LabelSequence subs;
    XCAFDoc_ShapeTool::GetSubShapes(label, subs);
    std::vector<std::pair<TopoDS_Shape, FaceAttributes>> containers, faces;
    for (int i = 1; i <= subs.Length(); ++i) {
      const TopoDS_Shape sub = XCAFDoc_ShapeTool::GetShape(subs.Value(i));
      FaceAttributes a{labelName(subs.Value(i)), labelColor(colors_, subs.Value(i))};
      if (sub.IsNull() || (a.name.empty() && !a.color)) continue;
      (sub.ShapeType() == TopAbs_FACE ? faces : containers).emplace_back(sub, a);
    }
    for (const auto& [shape, a] : containers)
      for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) own.Bind(ex.Current(), a);
    for (const auto& [shape, a] : faces) {
      FaceAttributes merged = a;
      if (own.IsBound(shape)) merged = inherit(a, own.Find(shape));
      own.Bind(shape, merged);
    }
    for (TopExp_Explorer ex(part, TopAbs_FACE); ex.More(); ex.Next()) {
      const TopoDS_Shape& f = ex.Current();
      const FaceAttributes a = own.IsBound(f) ? inherit(own.Find(f), here) : here;
      if (a.name.empty() && !a.color) continue;
      located.Bind(f.Moved(loc), a);
      if (!unlocated.IsBound(f.Located(TopLoc_Location()))) unlocated.Bind(f.Located(TopLoc_Location()), a);
    }
  }

  Handle(XCAFDoc_ShapeTool) shapes_;
  Handle(XCAFDoc_ColorTool) colors_;
};

// Attributes of the faces of `shape`, looked up located first, then unlocated.
FaceAttributeMap attributesOf(const TopoDS_Shape& shape, const AttributeCollector& c) {
  FaceAttributeMap out;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Shape& f = ex.Current();
    if (c.located.IsBound(f))
      out.Bind(f, c.located.Find(f));
    else if (c.unlocated.IsBound(f.Located(TopLoc_Location())))
      out.Bind(f, c.unlocated.Find(f.Located(TopLoc_Location())));
  }
  return out;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

namespace {
/// The header and trailer checks of checkStepFile on the first and last kStepProbeBytes of a
/// text of `size` bytes, named `path` in messages.
std::pair<ReadStatus, std::string> checkHeadAndTail(const std::string& path, const std::string& head,
                                                    const std::string& tail) {
  // Header: "ISO-10303-21" after an optional UTF-8 BOM and white space.
  size_t p = head.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  while (p < head.size() && std::isspace(static_cast<unsigned char>(head[p]))) ++p;
  if (head.compare(p, 12, "ISO-10303-21") != 0)
    return {ReadStatus::NotStep, fail(path, "not a STEP file (no ISO-10303-21 header)")};
  // Trailer: "END-ISO-10303-21" near the end; a file cut short has none.
  if (tail.find("END-ISO-10303-21") == std::string::npos)
    return {ReadStatus::Truncated, fail(path, "truncated STEP file (no END-ISO-10303-21 trailer)")};
  return {ReadStatus::Ok, {}};
}
}  // namespace

std::pair<ReadStatus, std::string> checkStepFile(const std::string& path) {
  // Existence and kind.
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return {ReadStatus::FileMissing, fail(path, "no such file")};
  if (!fs::is_regular_file(st)) return {ReadStatus::FileUnreadable, fail(path, "not a regular file")};
  std::ifstream in(path, std::ios::binary);
  if (!in) return {ReadStatus::FileUnreadable, fail(path, "cannot open the file for reading")};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return {ReadStatus::FileUnreadable, fail(path, "cannot read the file")};
  if (size == 0) return {ReadStatus::NotStep, fail(path, "empty file, not a STEP file")};

  // The first and last bytes.
  in.seekg(0);
  std::string head(static_cast<size_t>(std::min(size, kStepProbeBytes)), '\0');
  if (!in.read(head.data(), static_cast<std::streamsize>(head.size())))
    return {ReadStatus::FileUnreadable, fail(path, "cannot read the file")};
  const std::streamoff tailSize = std::min(size, kStepProbeBytes);
  in.seekg(size - tailSize);
  std::string tail(static_cast<size_t>(tailSize), '\0');
  if (!in.read(tail.data(), static_cast<std::streamsize>(tail.size())))
    return {ReadStatus::FileUnreadable, fail(path, "cannot read the file")};
  return checkHeadAndTail(path, head, tail);
}

std::pair<ReadStatus, std::string> checkStepText(const std::string& text, const std::string& label) {
  if (text.empty()) return {ReadStatus::NotStep, fail(label, "empty text, not STEP")};
  const size_t n = std::min(text.size(), static_cast<size_t>(kStepProbeBytes));
  return checkHeadAndTail(label, text.substr(0, n), text.substr(text.size() - n));
}

namespace {
/// The id of an entity that refers back to itself in the file's text (a reference cycle, which
/// OpenCASCADE would follow without end), 0 when there is none.
long fileReferenceCycle(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return referenceCycle(text);
}

/// The free shapes of the document (one, or a compound of several) and the attributes of their
/// faces, walked into `collector`; the roots and their names into out. Inside guarded().
void collectShapes(const Handle(TDocStd_Document)& doc, LoadedStep& out, AttributeCollector& collector,
                   TopoDS_Shape& shape) {
  Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  Handle(XCAFDoc_ColorTool) colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  collector = AttributeCollector(shapes, colors);
  TDF_LabelSequence roots;
  shapes->GetFreeShapes(roots);
  std::vector<TopoDS_Shape> parts;
  for (int i = 1; i <= roots.Length(); ++i) {
    const TopoDS_Shape s = XCAFDoc_ShapeTool::GetShape(roots.Value(i));
    if (s.IsNull()) continue;
    parts.push_back(s);
    out.roots.push_back(s);
    out.rootNames.push_back(labelName(roots.Value(i)));
    collector.walk(roots.Value(i), TopLoc_Location(), {});
  }
  if (parts.size() == 1) {
    shape = parts.front();
  } else if (parts.size() > 1) {
    TopoDS_Compound c;
    BRep_Builder b;
    b.MakeCompound(c);
    for (const TopoDS_Shape& s : parts) b.Add(c, s);
    shape = c;
  }
}

/// Heals the shape (ShapeFix_Shape); the attributes follow the faces through the healing
/// history. A healing failure keeps the shape as transferred (conversion may still succeed).
/// With `topological` false, ShapeFix_Shape's solid, shell, face and wire fixes are switched
/// off: it runs only what follows them (same parameter, vertex tolerances; heal_screen.h).
void healShape(TopoDS_Shape& shape, FaceAttributeMap& attributes, bool topological) {
  std::string error;
  TopoDS_Shape healed;
  Handle(ShapeBuild_ReShape) history;
  const bool ok = guarded(
      [&] {
        Handle(ShapeFix_Shape) fix = new ShapeFix_Shape(shape);
        if (!topological) {
          fix->FixSolidMode() = 0;
          fix->FixFreeShellMode() = 0;
          fix->FixFreeFaceMode() = 0;
          fix->FixFreeWireMode() = 0;
        }
        fix->Perform();
        healed = fix->Shape();
        history = fix->Context();
      },
      error);
  if (ok && !healed.IsNull()) {
    FaceAttributeMap moved;
    guarded(
        [&] {
          for (FaceAttributeMap::Iterator it(attributes); it.More(); it.Next()) {
            const TopoDS_Shape now = history.IsNull() ? it.Key() : history->Value(it.Key());
            if (now.IsNull()) continue;
            if (now.ShapeType() == TopAbs_FACE) {
              moved.Bind(now, it.Value());
              continue;
            }
            for (TopExp_Explorer ex(now, TopAbs_FACE); ex.More(); ex.Next()) moved.Bind(ex.Current(), it.Value());
          }
        },
        error);
    shape = healed;
    attributes = std::move(moved);
  }
}
}  // namespace

namespace {
/// Heal `shape` as loadStep does (options.heal, `pass`) — the attributes follow the faces
/// through the healing history; the topological fixes run only when the screen finds what they
/// would fix (heal_screen.h) or when asked for — and store it in `out` with status Ok.
void healInto(LoadedStep& out, TopoDS_Shape shape, FaceAttributeMap attributes, const ReadOptions& options, HealPass pass) {
  const auto tHeal = std::chrono::steady_clock::now();
  std::string error;
  if (options.heal) {
    if (pass == HealPass::Screened && !guarded([&] { out.healDefect = healDefect(shape); }, error))
      out.healDefect = "the screen failed: " + error;
    healShape(shape, attributes, pass == HealPass::Full || !out.healDefect.empty());
  }
  out.shape = shape;
  out.attributes = std::move(attributes);
  out.status = ReadStatus::Ok;
  out.healMs = msSince(tHeal);
}
}  // namespace

namespace {
/// loadStep's and loadStepText's parse (`read` fills the reader), transfer, collection and
/// healing, after their checks; `path` names the input in messages, t0 is the read's start.
LoadedStep parseStep(const std::string& path, const std::function<IFSelect_ReturnStatus(STEPCAFControl_Reader&)>& read,
                     const ReadOptions& options, HealPass pass, std::chrono::steady_clock::time_point t0, LoadedStep out) {
  Handle(XCAFApp_Application) app;
  Handle(TDocStd_Document) doc;
  std::string error;
  // Parse the file into an XCAF document.
  IFSelect_ReturnStatus readStatus = IFSelect_RetVoid;
  bool transferred = false;
  std::string broken;
  STEPCAFControl_Reader reader;
  const bool parsed = guarded(
      [&] {
        app = XCAFApp_Application::GetApplication();
        app->NewDocument(TCollection_ExtendedString("MDTV-XCAF"), doc);
        Interface_Static::SetIVal("read.stepcaf.subshapes.name", 1);
        reader.SetColorMode(true);
        reader.SetNameMode(true);
        reader.SetLayerMode(false);
        readStatus = read(reader);
        if (readStatus == IFSelect_RetDone) broken = brokenStructure(reader.Reader().Model());
        out.parseMs = msSince(t0);
        const auto tTransfer = std::chrono::steady_clock::now();
        if (readStatus == IFSelect_RetDone && broken.empty()) transferred = reader.Transfer(doc);
        out.transferMs = msSince(tTransfer);
      },
      error);
  auto closeDoc = [&] {
    std::string ignored;
    guarded([&] { if (!app.IsNull() && !doc.IsNull()) app->Close(doc); }, ignored);
  };
  if (!parsed) {
    out.status = ReadStatus::ReadFailed;
    out.message = fail(path, "STEP reader failed: " + error);
    closeDoc();
    return out;
  }
  if (!broken.empty()) {
    out.status = ReadStatus::ReadFailed;
    for (char& ch : broken)
      if (ch == '\n' || ch == '\r') ch = ' ';
    out.message = fail(path, "malformed STEP file, not transferred: " + broken);
    closeDoc();
    return out;
  }
  if (readStatus != IFSelect_RetDone) {
    out.status = ReadStatus::ReadFailed;
    out.message = fail(path, "STEP reader could not parse the file (status " + std::to_string(readStatus) + ")");
    closeDoc();
    return out;
  }

  // Collect the free shapes and the attributes of their faces (part of the transfer's time).
  const auto tCollect = std::chrono::steady_clock::now();
  TopoDS_Shape shape;
  AttributeCollector collector{Handle(XCAFDoc_ShapeTool)(), Handle(XCAFDoc_ColorTool)()};
  const bool collected = guarded(
      [&] {
        if (transferred) collectShapes(doc, out, collector, shape);
      },
      error);
  closeDoc();
  if (!collected) {
    out.status = ReadStatus::Failed;
    out.message = fail(path, "reading the transferred shapes failed: " + error);
    return out;
  }
  bool empty = shape.IsNull();
  if (!empty) guarded([&] { empty = !TopExp_Explorer(shape, TopAbs_VERTEX).More(); }, error);
  if (empty) {
    out.status = ReadStatus::NoShape;
    out.message = fail(path, "no shape: the STEP transfer produced nothing (empty result)");
    return out;
  }

  out.transferMs += msSince(tCollect);

  healInto(out, shape, attributesOf(shape, collector), options, pass);
  out.readMs = msSince(t0);
  return out;
}
}  // namespace

namespace {
/// The checks before OpenCASCADE: false, `out` holding the failure, when `check` failed or the
/// text has a reference cycle (`cycle`: the entity's id, 0 for none), which OpenCASCADE would
/// follow without end; `what` is "file" or "text".
bool passesChecks(LoadedStep& out, const std::pair<ReadStatus, std::string>& check, const std::function<long()>& cycle,
                  const std::string& label, const std::string& what) {
  if (check.first != ReadStatus::Ok) {
    out.status = check.first;
    out.message = check.second;
    return false;
  }
  if (const long id = cycle(); id != 0) {
    out.status = ReadStatus::ReadFailed;
    out.message = fail(label, "malformed STEP " + what + ", not transferred: entity #" + std::to_string(id) +
                                  " refers back to itself (a reference cycle)");
    return false;
  }
  return true;
}
}  // namespace

LoadedStep loadStep(const std::string& path, const ReadOptions& options, HealPass pass) {
  LoadedStep out;
  const auto t0 = std::chrono::steady_clock::now();
  if (!passesChecks(out, checkStepFile(path), [&path] { return fileReferenceCycle(path); }, path, "file")) return out;
  return parseStep(path, [&path](STEPCAFControl_Reader& reader) { return reader.ReadFile(path.c_str()); }, options, pass, t0,
                   std::move(out));
}

LoadedStep loadStepText(const std::string& text, const std::string& label, const ReadOptions& options, HealPass pass) {
  LoadedStep out;
  const auto t0 = std::chrono::steady_clock::now();
  if (!passesChecks(out, checkStepText(text, label), [&text] { return referenceCycle(text); }, label, "text")) return out;
  return parseStep(label,
                   [&](STEPCAFControl_Reader& reader) {
                     std::istringstream in(text);
                     return reader.ChangeReader().ReadStream(label.c_str(), in);
                   },
                   options, pass, t0, std::move(out));
}

namespace {
/// Every BREP text of BRepTools::Write starts with this header (after an optional
/// "DBRep_DrawableShape" line, as Draw writes), within its first bytes.
constexpr const char* kBrepHeader = "CASCADE Topology V";
constexpr size_t kBrepHeaderProbe = 256;
}  // namespace

std::string parseBrepText(const std::string& brep, const std::string& label, TopoDS_Shape& shape) {
  // BRepTools::Read prints to std::cout and accepts anything without its header: check it here.
  if (brep.substr(0, kBrepHeaderProbe).find(kBrepHeader) == std::string::npos)
    return label + ": not BREP text (no '" + std::string(kBrepHeader) + "' header)";

  // Parse the text; a shape with neither a face nor an edge has nothing to compute on.
  std::string error;
  bool hasGeometry = false;
  const bool parsed = guarded(
      [&] {
        const QuietMessages quiet;
        std::istringstream in(brep);
        BRep_Builder builder;
        BRepTools::Read(shape, in, builder);
        hasGeometry = !shape.IsNull() && (TopExp_Explorer(shape, TopAbs_FACE).More() ||
                                          TopExp_Explorer(shape, TopAbs_EDGE).More());
      },
      error);
  if (!parsed) return label + ": not BREP text (" + error + ")";
  if (shape.IsNull()) return label + ": not BREP text (no shape in it)";
  if (!hasGeometry) return label + ": the BREP shape has no face and no edge";
  return {};
}

LoadedStep loadBrepText(const std::string& brep, const std::string& label, const ReadOptions& options) {
  LoadedStep out;
  const auto t0 = std::chrono::steady_clock::now();
  TopoDS_Shape shape;
  out.message = parseBrepText(brep, label, shape);
  if (!out.message.empty()) {
    out.status = ReadStatus::ReadFailed;
    return out;
  }
  out.parseMs = msSince(t0);
  out.roots = {shape};
  out.rootNames = {std::string()};
  healInto(out, shape, FaceAttributeMap(), options, HealPass::Screened);
  out.readMs = msSince(t0);
  return out;
}

LoadedStep loadSource(const ModelSource& source, const ReadOptions& options) {
  switch (source.kind) {
    case ModelSource::Kind::StepText: return loadStepText(source.data, source.label, options);
    case ModelSource::Kind::BrepText: return loadBrepText(source.data, source.label, options);
    case ModelSource::Kind::StepFile: break;
  }
  return loadStep(source.data, options);
}

LoadedStep collectDocument(const Handle(TDocStd_Document)& doc, const std::string& label) {
  LoadedStep out;
  TopoDS_Shape shape;
  AttributeCollector collector{Handle(XCAFDoc_ShapeTool)(), Handle(XCAFDoc_ColorTool)()};
  std::string error;
  if (!guarded([&] { collectShapes(doc, out, collector, shape); }, error)) {
    out.message = fail(label, "collecting the shapes failed: " + error);
    return out;
  }
  if (shape.IsNull()) {
    out.status = ReadStatus::NoShape;
    out.message = fail(label, "no shape");
    return out;
  }
  out.shape = shape;
  out.attributes = attributesOf(shape, collector);
  out.status = ReadStatus::Ok;
  return out;
}

}  // namespace sv::occ::detail
