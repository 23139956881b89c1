#pragma once
/// \file report_json.h
/// The JSON report of each command, built from its typed result in one place: the command
/// writes it (--report), the Python module returns it as a dict.
#include <nlohmann/json.hpp>

#include "command_runs.h"

namespace sv::cli {

/// The report's "status" and "exit_code" for the exit code it comes with (statusOf).
void stampReport(nlohmann::json& report, int exitCode);

/// `silhouettes`: the common head, per light its statistics and curves, the timings
/// (`writeMs`: writing the curves). Without status (stampReport).
nlohmann::json silhouettesReport(const ContourJob& job, const SilhouettesOptions& options, double writeMs);

/// `volume`: the common head, the clip box or ruling length, the cast problems, per light its
/// statistics, surfaces and loops, the timings. Without status (stampReport).
nlohmann::json volumeReport(const VolumeRun& run, const VolumeOptions& options, double writeMs);

/// `render`: the common head, the camera, the renderer's counts, the cast problems, the
/// timings, the ground. Without status (stampReport).
nlohmann::json renderReport(const RenderRun& run, const SilhouettesOptions& options);

}  // namespace sv::cli
