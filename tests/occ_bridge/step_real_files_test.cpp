/// \file step_real_files_test.cpp
/// readStep on the real parts of the real-part folder (shared_step_dir.h; skipped visibly when it
/// is absent or empty).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>

#include "occ_bridge/step_reader.h"
#include "step_loading.h"
#include "test_support.h"
#include "shared_step_dir.h"

namespace sv::test {
namespace {

std::string sharedFile(const std::string& name) { return sharedStepFile(name); }

struct Loaded {
  occ::ReadResult result;
  occ::detail::LoadedStep occt;
};

// Each file is read once per test process (fixtures share it).
const Loaded& load(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Loaded>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<Loaded>();
    slot->result = occ::readStep(sharedFile(name));
    slot->occt = occ::detail::loadStep(sharedFile(name), {});
  }
  return *slot;
}

struct RealFile {
  std::string name;
  int faces;
  int freeEdges;  ///< -1: not checked
};
std::ostream& operator<<(std::ostream& os, const RealFile& f) { return os << f.name; }

class RealFileTest : public ::testing::TestWithParam<RealFile> {
 protected:
  void SetUp() override {
    SV_SKIP_WITHOUT_SHARED_STEP_FILE(GetParam().name);
  }
};

TEST_P(RealFileTest, ReadsEveryFace) {
  const Loaded& l = load(GetParam().name);
  ASSERT_EQ(l.result.status, occ::ReadStatus::Ok) << l.result.message;
  EXPECT_EQ(static_cast<int>(l.result.model.faces.size()), GetParam().faces);
  EXPECT_TRUE(l.result.model.problems.empty());
  for (const Face& f : l.result.model.faces) EXPECT_TRUE(f.surface.isValid()) << "face " << f.sourceIndex;
  for (const CoEdge& ce : l.result.model.coedges) EXPECT_TRUE(ce.pcurve.isValid());
}

TEST_P(RealFileTest, SurfacesEvaluateLikeOcct) {
  const Loaded& l = load(GetParam().name);
  ASSERT_EQ(l.result.status, occ::ReadStatus::Ok) << l.result.message;
  expectSurfacesMatchOcct(l.occt.shape, l.result.model, 40, 7u);
}

TEST_P(RealFileTest, FreeEdges) {
  const Loaded& l = load(GetParam().name);
  ASSERT_EQ(l.result.status, occ::ReadStatus::Ok) << l.result.message;
  EXPECT_EQ(countEdges(l.result.model, EdgeKind::Free), GetParam().freeEdges);
  EXPECT_EQ(countEdges(l.result.model, EdgeKind::NonManifold), 0);
}

// The bridge adds no gap of its own: on every edge, the 3D curve and the pcurves of the model
// meet as well as OpenCASCADE's converted geometry does (the file's own gaps, which can be far
// above 1e-7 of the diagonal in sloppy exports), within kEdgeAgreement of the diagonal.
TEST_P(RealFileTest, PcurvesAndCurvesAddNoGap) {
  const Loaded& l = load(GetParam().name);
  ASSERT_EQ(l.result.status, occ::ReadStatus::Ok) << l.result.message;
  const Model& m = l.result.model;
  constexpr int kSamples = 32;
  const std::vector<double> gaps = occtEdgeGaps(l.occt.shape, kSamples);
  ASSERT_EQ(gaps.size(), m.edges.size());
  const double diag = m.box.diagonal();
  int bad = 0;
  double worstFileGap = 0;
  Model one = m;  // the model restricted to one edge at a time, measured with the same routine
  for (size_t ei = 0; ei < m.edges.size(); ++ei) {
    const Edge& e = m.edges[ei];
    if (e.coedges.empty()) continue;
    one.edges = {e};
    const EdgeAgreement a = measureEdgeAgreement(one, kSamples);
    worstFileGap = std::max(worstFileGap, gaps[ei]);
    // curve vs pcurve: the file's gap; pcurve vs pcurve: at most two such gaps.
    const double slack = kEdgeAgreement * diag;
    const bool ok = a.curve3 * diag <= gaps[ei] + slack && a.pcurves * diag <= 2 * gaps[ei] + slack;
    if (!ok && bad++ < 5)
      ADD_FAILURE() << "edge " << ei << " (" << toString(e.kind) << "): model curve gap " << a.curve3 * diag
                    << ", pcurve gap " << a.pcurves * diag << ", OCCT gap " << gaps[ei];
  }
  EXPECT_EQ(bad, 0);
  std::cout << "[          ] " << GetParam().name << ": worst gap in the file " << worstFileGap << " (diagonal " << diag
            << ")\n";
}

INSTANTIATE_TEST_SUITE_P(Shared, RealFileTest,
                         ::testing::Values(RealFile{"wrenchnut.stp", 36, 0}, RealFile{"t20_data.step", 21, 0},
                                           RealFile{"mambo_s34.step", 46, 0}, RealFile{"linkrods.step", 37, 0},
                                           RealFile{"ec_turbine-A.stp", 53, 14}),
                         [](const ::testing::TestParamInfo<RealFile>& p) {
                           std::string n = p.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(RealFiles, Bug29241GivesNoShape) {
  SV_SKIP_WITHOUT_SHARED_STEP_FILE("bug29241.stp");
  const std::string path = sharedFile("bug29241.stp");
  const occ::ReadResult r = occ::readStep(path);
  EXPECT_EQ(r.status, occ::ReadStatus::NoShape);
  EXPECT_NE(r.message.find(path), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("no shape"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find('\n'), std::string::npos);
  EXPECT_TRUE(r.model.faces.empty());
}

TEST(RealFiles, ClosedSolidsCountSolids) {
  SV_SKIP_WITHOUT_SHARED_STEP();
  EXPECT_EQ(load("wrenchnut.stp").result.model.solidCount, 2);
  EXPECT_EQ(load("t20_data.step").result.model.solidCount, 1);
  EXPECT_EQ(load("ec_turbine-A.stp").result.model.solidCount, 0);
  EXPECT_EQ(load("ec_turbine-A.stp").result.model.shellCount, 1);
}

}  // namespace
}  // namespace sv::test
