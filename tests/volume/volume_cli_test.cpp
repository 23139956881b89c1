/// `shadowvol volume`: the STEP it writes, read back with OpenCASCADE (BRepCheck_Analyzer on
/// every face, one Geom_BSplineSurface of degree 1 in V per face whose V = Vmin isoline is the
/// contour and whose V grows away from the light), its names and kinds against the report, and
/// its bad-input behaviour. The real parts of ../shared/data/step: volume_real_files_test.cpp.
#include <BRepCheck_Analyzer.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"
#include "occ_bridge/step_reader.h"
#include "volume_cli_support.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

const std::string kTorusSphere = std::string(SV_SAMPLES_DIR) + "/torus_sphere.step";
const std::string kTorusScene = std::string(SV_SAMPLES_DIR) + "/torus_sphere.scene";
const std::string kTeapotMug = std::string(SV_SAMPLES_DIR) + "/teapot_mug.step";

std::string out(const std::string& name) { return cliFolder() + "/" + name; }

struct Volume {
  Outcome outcome;
  nlohmann::json report;
};

Volume volume(const std::string& model, const std::string& args, const std::string& stem) {
  const std::string step = out(stem + ".step"), json = out(stem + ".json");
  fs::remove(step);
  fs::remove(json);
  Volume v;
  v.outcome = runShadowvol("volume " + quoted(model) + " " + args + " -q -o " + quoted(step) + " --report " + quoted(json));
  if (fs::exists(json)) v.report = nlohmann::json::parse(slurp(json));
  return v;
}

TEST(CliVolume, TorusSphereReadsBackValidAndNamed) {
  const Volume v = volume(kTorusSphere, "--scene " + quoted(kTorusScene), "ts");
  ASSERT_EQ(v.outcome.code, 0) << v.outcome.err;
  EXPECT_TRUE(v.outcome.err.empty()) << v.outcome.err;
  const nlohmann::json& light = v.report["lights"][0];
  const auto& surfaces = light["surfaces"];
  ASSERT_FALSE(surfaces.empty());
  for (const auto& L : light["loops"]) EXPECT_TRUE(L["closed"].get<bool>()) << L.dump();
  const Light l = Light::directional(glm::normalize(glm::dvec3(-1, -0.3, -0.5)));
  expectVolumeFile(out("ts.step"), surfaces, l, 0);
  // The torus's four star arcs: two point against the torus's normal (the anomaly).
  int against = 0, silhouettes = 0;
  for (const auto& s : surfaces)
    if (s["kind"] == "silhouette") ++silhouettes, against += s["against_face_normal"].get<bool>();
  EXPECT_EQ(silhouettes, 6);  // torus: outer loop + four star arcs; sphere: one loop
  EXPECT_EQ(against, 2);
  // The same names through the project's own reader.
  const occ::ReadResult back = occ::readStep(out("ts.step"));
  ASSERT_TRUE(occ::hasModel(back.status)) << back.message;
  ASSERT_EQ(back.model.faces.size(), surfaces.size());
  for (size_t i = 0; i < surfaces.size(); ++i) EXPECT_EQ(back.model.faces[i].name, surfaces[i]["name"].get<std::string>());
}

TEST(CliVolume, PointLightAndWithModel) {
  const Volume v = volume(kTeapotMug, "--light point:9,6,7 --with-model", "tm");
  ASSERT_EQ(v.outcome.code, 0) << v.outcome.err;
  const nlohmann::json& light = v.report["lights"][0];
  for (const auto& L : light["loops"]) EXPECT_TRUE(L["closed"].get<bool>()) << L.dump();
  int boundaries = 0;
  for (const auto& s : light["surfaces"]) {
    const std::string kind = s["kind"];
    EXPECT_EQ(s["occlusion_count"].get<int>(), kind == "boundary" ? 1 : 2) << s.dump();
    boundaries += kind == "boundary";
  }
  EXPECT_GT(boundaries, 0) << "the teapot is open";
  // The model's 44 faces follow the shadow surfaces.
  expectVolumeFile(out("tm.step"), light["surfaces"], Light::point(glm::dvec3(9, 6, 7)), 44);
  EXPECT_TRUE(v.report["with_model"].get<bool>());
}

TEST(CliVolume, BadInputWritesNothing) {
  struct Case {
    std::string model, args;
    int code;
    std::string message;
  };
  const std::string missing = out("no_such.step");
  const std::vector<Case> cases = {
      {missing, "--light dir:0,0,-1", 3, "no_such.step"},
      {kTorusSphere, "--light dir:0,0,0", 2, "zero-length"},
      {kTorusSphere, "--light dir:nan,0,-1", 2, "--light"},
      {kTorusSphere, "", 2, "no light"},
      {kTorusSphere, "--light dir:0,0,-1 --tol 0", 2, "--tol"},
      {kTorusSphere, "--light dir:0,0,-1 --threads -1", 2, "--threads"},
      {kTorusSphere, "--light dir:0,0,-1 --clip-box 0,0,0,1,1,1", 2, "must contain the model"},
      {kTorusSphere, "--light dir:0,0,-1 --clip-box 1,2,3", 2, "--clip-box"},
      {kTorusSphere, "--light dir:0,0,-1 --clip-box -9,-9,-9,9,-10,9", 2, "minimum must be below"},
  };
  for (const Case& c : cases) {
    const std::string step = out("bad.step"), json = out("bad.json");
    fs::remove(step);
    fs::remove(json);
    const Outcome o = runShadowvol("volume " + quoted(c.model) + " " + c.args + " -o " + quoted(step) + " --report " + quoted(json));
    EXPECT_EQ(o.code, c.code) << c.args << ": " << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(step)) << c.args;
    EXPECT_FALSE(fs::exists(json)) << c.args;
  }
  // An output folder that does not exist.
  const Outcome o = runShadowvol("volume " + quoted(kTorusSphere) + " --light dir:0,0,-1 -o " + quoted(out("nowhere/x.step")));
  EXPECT_EQ(o.code, 5) << o.err;
  EXPECT_NE(o.err.find("does not exist"), std::string::npos) << o.err;
  // The same file for -o and --report.
  const Outcome same = runShadowvol("volume " + quoted(kTorusSphere) + " --light dir:0,0,-1 -o " + quoted(out("s.step")) +
                                    " --report " + quoted(out("s.step")));
  EXPECT_EQ(same.code, 2) << same.err;
  EXPECT_FALSE(fs::exists(out("s.step")));
}

TEST(CliVolume, ClipBoxEndsEveryRulingOnTheBox) {
  const glm::dvec3 lo(-8, -7, -1), hi(7, 8, 6);
  const Volume v = volume(kTorusSphere, "--light point:6.9,2.1,5 --clip-box -8,-7,-1,7,8,6", "clip");
  ASSERT_EQ(v.outcome.code, 0) << v.outcome.err;
  const auto& surfaces = v.report["lights"][0]["surfaces"];
  expectVolumeFile(out("clip.step"), surfaces, Light::point(glm::dvec3(6.9, 2.1, 5)), 0);
  EXPECT_FALSE(v.report.contains("ruling_length"));
  // Every far corner on the box.
  STEPControl_Reader reader;
  ASSERT_EQ(reader.ReadFile(out("clip.step").c_str()), IFSelect_RetDone);
  reader.TransferRoots();
  int faces = 0;
  for (TopExp_Explorer ex(reader.OneShape(), TopAbs_FACE); ex.More(); ex.Next(), ++faces) {
    const Handle(Geom_BSplineSurface) b = Handle(Geom_BSplineSurface)::DownCast(BRep_Tool::Surface(TopoDS::Face(ex.Current())));
    double u0, u1, v0, v1;
    b->Bounds(u0, u1, v0, v1);
    for (double f : {0.0, 0.5, 1.0}) {
      const glm::dvec3 p = vec(b->Value(u0 + f * (u1 - u0), v1));
      double d = INFINITY;
      for (int i = 0; i < 3; ++i) d = std::min({d, std::abs(p[i] - lo[i]), std::abs(p[i] - hi[i])});
      EXPECT_LE(d, kCornerRel * glm::length(hi - lo)) << "face " << faces + 1;
    }
  }
  EXPECT_GT(faces, 0);
}

TEST(CliVolume, SameOutputForOneAndTwoThreads) {
  const std::string lights = "--light dir:-1,-0.3,-0.5 --light point:6.9,2.1,5";
  Volume one = volume(kTorusSphere, lights + " --threads 1", "th1");
  Volume two = volume(kTorusSphere, lights + " --threads 2", "th2");
  ASSERT_EQ(one.outcome.code, 0) << one.outcome.err;
  ASSERT_EQ(two.outcome.code, 0) << two.outcome.err;
  dropTimings(one.report);
  dropTimings(two.report);
  EXPECT_EQ(one.report.dump(), two.report.dump());
  EXPECT_EQ(stepDataSection(out("th1.step")), stepDataSection(out("th2.step")));
}

}  // namespace
}  // namespace sv::test
