/// \file read_bench.cpp
/// Reading speed (issue #17): per STEP file, side by side in one run,
/// - OpenCASCADE's bare read: STEPCAFControl_Reader::ReadFile + Transfer into an XCAF document
///   (what contap_read.cpp times with STEPControl_Reader, here with names and colours as the
///   project reads them);
/// - the project's read (sv::occ::readStep's stages: parse, transfer, heal) and conversion, on
///   one thread, by the conversion it has now and by the NurbsConvert conversion it replaced
///   (convertShape(…, direct = false)), and the conversion on `threads` threads.
/// Each is run `repeats` times (the bare read and readStep alternating) and the least time kept (wall clock; the CPU time of the
/// process for the one-thread runs too, which the other load of a shared machine disturbs
/// less). Prints a Markdown table and writes CSV rows; the last columns leave out the project's
/// heal stage (ShapeFix_Shape after the transfer, which OpenCASCADE's bare read does not run),
/// or put the full heal in its place (the reader before the screen, in the same run).
/// The heal is timed as readStep runs it (screened: heal_screen.h) and in full (every fix of
/// ShapeFix_Shape on every shape, as the reader ran it before the screen). The load average
/// (/proc/loadavg) before and after the run is printed: the machine may be shared.
/// --read-only: the project's readStep alone (for profiling it: perf record sv_read_bench
/// --read-only FILE).
/// Usage: sv_read_bench [--repeats R] [--threads N] [--csv OUT.csv] [--read-only] FILE.step...
#include <Interface_Static.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <TDocStd_Document.hxx>
#include <XCAFApp_Application.hxx>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "occ_bridge/step_reader.h"
#include "quiet_messages.h"
#include "shape_conversion.h"
#include "step_loading.h"

namespace {

double wallMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/// Least wall and CPU time of `repeats` runs of f.
struct Timing {
  double wall = std::numeric_limits<double>::infinity(), cpu = std::numeric_limits<double>::infinity();
};
template <class F>
Timing best(int repeats, F&& f) {
  Timing t;
  for (int r = 0; r < repeats; ++r) {
    const double w0 = wallMs(), c0 = cpuMs();
    f();
    t.wall = std::min(t.wall, wallMs() - w0);
    t.cpu = std::min(t.cpu, cpuMs() - c0);
  }
  return t;
}

Timing least(const Timing& a, const Timing& b) { return {std::min(a.wall, b.wall), std::min(a.cpu, b.cpu)}; }

// OpenCASCADE's bare read and transfer of the file into an XCAF document.
bool bareRead(const std::string& path) {
  Handle(TDocStd_Document) doc;
  const Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  app->NewDocument("MDTV-XCAF", doc);
  Interface_Static::SetIVal("read.stepcaf.subshapes.name", 0);  // OCCT's default (readStep sets 1)
  STEPCAFControl_Reader reader;
  reader.SetColorMode(true);
  reader.SetNameMode(true);
  reader.SetLayerMode(false);
  const bool ok = reader.ReadFile(path.c_str()) == IFSelect_RetDone && reader.Transfer(doc);
  app->Close(doc);
  return ok;
}

// The 1-, 5- and 15-minute load averages, or "?".
std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  if (!(in >> a >> b >> c)) return "?";
  return a + " " + b + " " + c;
}

struct Row {
  std::string file;
  int faces = 0;
  Timing bare, readNow;              ///< bare OCCT; the project's readStep (read + convert, 1 thread)
  double parse = 0, transfer = 0, heal = 0;  ///< the stages of the best readStep run (wall)
  double healFull = std::numeric_limits<double>::infinity();  ///< the heal stage with HealPass::Full (least)
  Timing before, now, nowThreads;    ///< the conversion alone: NurbsConvert, direct (1 thread), direct (N)
};

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3, threads = 2;
  bool readOnly = false;
  std::string csv;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--threads" && i + 1 < argc)
      threads = std::max(1, std::atoi(argv[++i]));
    else if (a == "--read-only")
      readOnly = true;
    else if (a == "--csv" && i + 1 < argc)
      csv = argv[++i];
    else
      files.push_back(a);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: sv_read_bench [--repeats R] [--threads N] [--csv OUT.csv] [--read-only] FILE.step...\n");
    return 2;
  }
  const sv::occ::detail::QuietMessages quiet(Message_Alarm);
  std::vector<Row> rows;
  const std::string loadBefore = loadAverage();
  for (const std::string& path : files) {
    Row row;
    row.file = std::filesystem::path(path).filename().string();
    bool ok = true;
    sv::occ::ReadOptions one;
    one.threads = 1;
    sv::occ::ReadResult r;
    double bestTotal = std::numeric_limits<double>::infinity();
    // The bare read and readStep alternate, run by run, so that a burst of other load on the
    // machine falls on both alike.
    for (int k = 0; k < repeats; ++k) {
      if (!readOnly) row.bare = least(row.bare, best(1, [&] { ok = bareRead(path) && ok; }));
      row.readNow = least(row.readNow, best(1, [&] {
                            sv::occ::ReadResult x = sv::occ::readStep(path, one);
                            if (x.readMs + x.convertMs < bestTotal) bestTotal = x.readMs + x.convertMs, r = std::move(x);
                          }));
    }
    if (!ok || !sv::occ::hasModel(r.status)) {
      std::fprintf(stderr, "%s: skipped (%s)\n", path.c_str(), r.message.c_str());
      continue;
    }
    row.faces = static_cast<int>(r.model.faces.size());
    row.parse = r.parseMs, row.transfer = r.transferMs, row.heal = r.healMs;
    if (readOnly) {
      const sv::occ::detail::LoadedStep loaded = sv::occ::detail::loadStep(path, {});
      std::vector<std::string> methods;
      sv::occ::detail::convertShape(loaded.shape, loaded.attributes, true, 1, true, &methods);
      const auto count = [&](const char* m) { return std::count(methods.begin(), methods.end(), std::string(m)); };
      std::printf("%s: readStep %.0f ms (parse %.0f, transfer %.0f, heal %.0f, convert %.0f); faces direct %ld, "
                  "NurbsConvert %ld, fallback %ld, failed %ld\n",
                  row.file.c_str(), row.readNow.wall, r.parseMs, r.transferMs, r.healMs, r.convertMs, count("direct"),
                  count("NurbsConvert"), count("fallback"), count(""));
      continue;
    }
    const sv::occ::detail::LoadedStep loaded = sv::occ::detail::loadStep(path, {});
    for (int k = 0; k < repeats; ++k)
      row.healFull = std::min(row.healFull, sv::occ::detail::loadStep(path, {}, sv::occ::detail::HealPass::Full).healMs);
    auto convert = [&](int n, bool direct) {
      return best(repeats, [&] { sv::occ::detail::convertShape(loaded.shape, loaded.attributes, true, n, direct); });
    };
    row.before = convert(1, false);
    row.now = convert(1, true);
    row.nowThreads = convert(threads, true);
    rows.push_back(row);
    std::fprintf(stderr, "%s done\n", row.file.c_str());
  }

  std::printf("load average before %s, after %s\n\n", loadBefore.c_str(), loadAverage().c_str());
  std::printf("| file | faces | OCCT read+transfer (ms) | parse | transfer | heal (full) | heal | convert before | "
              "convert now | convert now, %d threads | read+convert now (ms) | ratio to OCCT, wall | ratio, CPU | "
              "ratio without the heal, wall | ratio with the full heal, wall |\n",
              threads);
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& w : rows)
    std::printf("| %s | %d | %.0f | %.0f | %.0f | %.0f | %.1f | %.0f | %.0f | %.0f | %.0f | %.2f | %.2f | %.2f | %.2f |\n",
                w.file.c_str(), w.faces, w.bare.wall, w.parse, w.transfer, w.healFull, w.heal, w.before.wall, w.now.wall,
                w.nowThreads.wall, w.readNow.wall, w.readNow.wall / w.bare.wall, w.readNow.cpu / w.bare.cpu,
                (w.readNow.wall - w.heal) / w.bare.wall, (w.readNow.wall - w.heal + w.healFull) / w.bare.wall);
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "file,faces,occt_wall_ms,occt_cpu_ms,parse_ms,transfer_ms,heal_full_ms,heal_ms,convert_before_ms,convert_now_ms,"
           "convert_now_threads_ms,threads,read_convert_wall_ms,read_convert_cpu_ms,ratio_wall,ratio_cpu\n";
    for (const Row& w : rows)
      out << w.file << ',' << w.faces << ',' << w.bare.wall << ',' << w.bare.cpu << ',' << w.parse << ',' << w.transfer
          << ',' << w.healFull << ',' << w.heal << ',' << w.before.wall << ',' << w.now.wall << ',' << w.nowThreads.wall << ',' << threads
          << ',' << w.readNow.wall << ',' << w.readNow.cpu << ',' << w.readNow.wall / w.bare.wall << ','
          << w.readNow.cpu / w.bare.cpu << '\n';
  }
  return 0;
}
