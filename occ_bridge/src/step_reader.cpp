/// \file step_reader.cpp
#include "occ_bridge/step_reader.h"

#include <functional>

#include <chrono>

#include "model_cache.h"
#include "occt_signals.h"
#include "point_placement.h"
#include "quiet_messages.h"
#include "shape_conversion.h"
#include "step_loading.h"

namespace sv::occ {

const char* toString(ReadStatus s) {
  switch (s) {
    case ReadStatus::Ok: return "ok";
    case ReadStatus::Partial: return "partial";
    case ReadStatus::FileMissing: return "file missing";
    case ReadStatus::FileUnreadable: return "file unreadable";
    case ReadStatus::NotStep: return "not a STEP file";
    case ReadStatus::Truncated: return "truncated STEP file";
    case ReadStatus::ReadFailed: return "STEP read failed";
    case ReadStatus::NoShape: return "no shape";
    case ReadStatus::NoFaces: return "no faces";
    case ReadStatus::Failed: return "failed";
  }
  return "?";
}

const char* toString(CacheUse c) {
  switch (c) {
    case CacheUse::Off: return "off";
    case CacheUse::Hit: return "hit";
    case CacheUse::Stored: return "stored";
    case CacheUse::Rebuilt: return "rebuilt";
    case CacheUse::Failed: return "not written";
  }
  return "?";
}

namespace {

/// What `load` loads (a STEP file, STEP or BREP text; `path` names it) converted to the model.
ReadResult readLoaded(const std::function<detail::LoadedStep()>& load, const std::string& path, const ReadOptions& options) {
  ReadResult r;
  // A crash inside OpenCASCADE becomes a reported failure (occt_signals.h); its own reports
  // (e.g. the parser's syntax errors) stay off stdout: the message says what matters.
  const detail::OcctSignalScope signals;
  const detail::QuietMessages quiet(Message_Alarm);
  // Read, transfer and heal.
  detail::LoadedStep loaded = load();
  r.readMs = loaded.readMs;
  r.parseMs = loaded.parseMs;
  r.transferMs = loaded.transferMs;
  r.healMs = loaded.healMs;
  if (loaded.status != ReadStatus::Ok) {
    r.status = loaded.status;
    r.message = loaded.message;
    return r;
  }

  // Convert to the project's model.
  const auto t0 = std::chrono::steady_clock::now();
  Model model = detail::convertShape(loaded.shape, loaded.attributes, options.optimalBox, options.threads);
  r.convertMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  model.source = path;
  const size_t total = model.faces.size() + model.problems.size();
  if (total == 0) {
    r.status = ReadStatus::NoFaces;
    r.message = path + ": the shape has no faces";
    return r;
  }
  if (model.faces.empty() && model.problems.size() == 1 && model.problems.front().face < 0) {
    r.status = ReadStatus::Failed;
    r.message = path + ": " + model.problems.front().reason;
    return r;
  }
  if (model.faces.empty()) {
    // Every face failed: nothing to work on (not a partial model).
    const FaceProblem& first = model.problems.front();
    r.status = ReadStatus::NoFaces;
    r.message = path + ": none of the " + std::to_string(total) + " face(s) could be converted (face " +
                std::to_string(first.face + 1) + ": " + first.reason + ")";
    return r;
  }
  if (!model.problems.empty()) {
    const FaceProblem& first = model.problems.front();
    r.status = ReadStatus::Partial;
    r.message = path + ": " + std::to_string(model.problems.size()) + " of " + std::to_string(total) +
                " faces not converted (face " + std::to_string(first.face + 1) + ": " + first.reason + ")";
  } else {
    r.status = ReadStatus::Ok;
    r.message = path + ": " + std::to_string(total) + " faces";
  }
  r.model = std::move(model);
  r.probes = detail::placePoints(loaded.shape, options.probes, options.probeOnRel * r.model.box.diagonal());
  return r;
}

ReadResult readStepFile(const std::string& path, const ReadOptions& options) {
  return readLoaded([&] { return detail::loadStep(path, options); }, path, options);
}

}  // namespace

ReadResult readModel(const ModelSource& source, const ReadOptions& options) {
  switch (source.kind) {
    case ModelSource::Kind::StepText:
      return readLoaded([&] { return detail::loadStepText(source.data, source.label, options); }, source.label, options);
    case ModelSource::Kind::BrepText:
      return readLoaded([&] { return detail::loadBrepText(source.data, source.label, options); }, source.label, options);
    case ModelSource::Kind::StepFile: break;
  }
  return readStep(source.data, options);
}

ReadResult readStep(const std::string& path, const ReadOptions& options) {
  if (options.cacheDir.empty() || !options.probes.empty()) return readStepFile(path, options);
  const auto t0 = std::chrono::steady_clock::now();
  const detail::CacheEntry entry = detail::cacheEntry(path, options);
  if (!entry.readable) return readStepFile(path, options);  // it reports what is wrong with the file
  ReadResult cached;
  std::string why;
  if (detail::loadCached(entry, path, cached, why)) {
    cached.cache = CacheUse::Hit;
    cached.readMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return cached;
  }
  ReadResult r = readStepFile(path, options);
  if (!hasModel(r.status)) return r;
  std::string stored;
  if (!detail::storeCached(entry, path, r, stored)) {
    r.cache = CacheUse::Failed;
    r.cacheNote = stored;
  } else {
    r.cache = why.empty() ? CacheUse::Stored : CacheUse::Rebuilt;
    r.cacheNote = why;
  }
  return r;
}

}  // namespace sv::occ
