/// \file step_bad_input_test.cpp
/// readStep on inputs that are not usable STEP files: an error status naming the file, no crash.
#include <BRepPrimAPI_MakeBox.hxx>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "occ_bridge/step_reader.h"
#include "shared_step_dir.h"
#include "test_support.h"

namespace sv::test {
namespace {

std::string writeText(const std::string& name, const std::string& text) {
  const std::string path = tempFolder() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void expectError(const std::string& path, occ::ReadStatus status) {
  const occ::ReadResult r = occ::readStep(path);
  EXPECT_EQ(r.status, status) << occ::toString(r.status) << ": " << r.message;
  EXPECT_FALSE(occ::hasModel(r.status));
  EXPECT_EQ(r.message.rfind(path + ": ", 0), 0u) << r.message;
  EXPECT_EQ(r.message.find('\n'), std::string::npos) << r.message;
  EXPECT_TRUE(r.model.faces.empty());
}

TEST(StepBadInput, MissingFile) { expectError(tempFolder() + "/does_not_exist.step", occ::ReadStatus::FileMissing); }

TEST(StepBadInput, Folder) { expectError(tempFolder(), occ::ReadStatus::FileUnreadable); }

TEST(StepBadInput, EmptyFile) { expectError(writeText("empty.step", ""), occ::ReadStatus::NotStep); }

TEST(StepBadInput, TextFile) {
  expectError(writeText("text.step", "solid cube\n  facet normal 0 0 1\nendsolid\n"), occ::ReadStatus::NotStep);
}

TEST(StepBadInput, HeaderOnlyGarbage) {
  expectError(writeText("garbage.step", "ISO-10303-21;\nthis is not a STEP exchange structure at all\nEND-ISO-10303-21;\n"),
              occ::ReadStatus::ReadFailed);
}

TEST(StepBadInput, TruncatedFile) {
  // The first half of a real part if there is one, else of a box written here.
  std::string source = sharedStepFile("t20_data.step");
  if (!std::filesystem::exists(source)) source = writeStepFile(BRepPrimAPI_MakeBox(1, 1, 1).Shape(), "whole.step");
  std::ifstream in(source, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 100u);
  expectError(writeText("truncated.step", text.substr(0, text.size() / 2)), occ::ReadStatus::Truncated);
}

TEST(StepBadInput, NoFaces) {
  // A valid exchange structure with no geometry.
  const std::string text =
      "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('x','2024-01-01T00:00:00',(''),(''),'','','');\n"
      "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n";
  const occ::ReadResult r = occ::readStep(writeText("nothing.step", text));
  EXPECT_FALSE(occ::hasModel(r.status)) << r.message;
  EXPECT_NE(r.message.find("nothing.step: "), std::string::npos) << r.message;
}

// Found by fuzz_step_read: a file whose only face cannot be converted gave a "partial" model
// with no face at all. Handwritten one-face files (tests/cli/data), each spoilt in one number.
TEST(StepBadInput, NoUsableFaceIsNoModel) {
  const std::string data = std::string(SV_SOURCE_DIR) + "/tests/cli/data/";
  // infinite_pole and slow_conversion (a huge pole and a spoilt edge) made OpenCASCADE's
  // healing loop for minutes (found by fuzz_step_read): refused before the transfer now.
  for (const char* name : {"huge_pole.step", "infinite_pole.step", "slow_conversion.step", "weight_zero.step",
                           "weight_negative.step", "nan_pole.step"}) {
    SCOPED_TRACE(name);
    const occ::ReadResult r = occ::readStep(data + name);
    EXPECT_FALSE(occ::hasModel(r.status)) << occ::toString(r.status) << ": " << r.message;
    EXPECT_EQ(r.message.rfind(data + name + ": ", 0), 0u) << r.message;
    EXPECT_EQ(r.message.find('\n'), std::string::npos) << r.message;
    EXPECT_TRUE(r.model.faces.empty());
  }
  const occ::ReadResult good = occ::readStep(data + "one_face.step");
  EXPECT_EQ(good.status, occ::ReadStatus::Ok) << good.message;
  EXPECT_EQ(good.model.faces.size(), 1u);
}

// Found by fuzz_step_read: a syntax error that leaves references unresolved made
// OpenCASCADE's transfer dereference a null handle (StepGeom_CartesianPoint::NbCoordinates).
// And a curve that is its own basis, an oriented edge that is its own edge element, made
// OpenCASCADE recurse until the stack overflowed (while transferring; while reading).
TEST(StepBadInput, UnresolvedReferencesAndCyclesAreRefusedBeforeTheTransfer) {
  for (const char* name : {"unresolved_reference.step", "reference_cycle.step", "self_oriented_edge.step"}) {
    const std::string path = std::string(SV_SOURCE_DIR) + "/tests/fuzz/corpus/step/" + name;
    const occ::ReadResult r = occ::readStep(path);
    EXPECT_EQ(r.status, occ::ReadStatus::ReadFailed) << r.message;
    EXPECT_NE(r.message.find("malformed STEP file"), std::string::npos) << r.message;
    EXPECT_EQ(r.message.find('\n'), std::string::npos) << r.message;
  }
}

// Found by fuzz_step_read: an entity of an illegal type where a representation item is
// expected made OpenCASCADE's XCAF reader dereference a null handle (SIGSEGV in
// StepRepr_RepresentationItem::Name); the bridge turns it into a reported failure.
// And a damaged file whose oriented edges chain into a cycle the text scan does not see made
// OpenCASCADE's reader recurse into a stack overflow (the handler runs on an alternate stack).
TEST(StepBadInput, ACrashInsideOpenCascadeIsAReportedFailure) {
  for (const char* name : {"illegal_type_null_name.step", "oriented_edge_chain.step"}) {
    const std::string path = std::string(SV_SOURCE_DIR) + "/tests/fuzz/corpus/step/" + name;
    const occ::ReadResult r = occ::readStep(path);
    EXPECT_EQ(r.message.rfind(path + ": ", 0), 0u) << r.message;
    EXPECT_EQ(r.message.find('\n'), std::string::npos) << r.message;
    if (!occ::hasModel(r.status)) {
      EXPECT_TRUE(r.model.faces.empty());
    }
  }
  // Reading still works afterwards (the signal handlers and masks were put back).
  EXPECT_EQ(occ::readStep(std::string(SV_SOURCE_DIR) + "/tests/cli/data/one_face.step").status, occ::ReadStatus::Ok);
}

}  // namespace
}  // namespace sv::test
