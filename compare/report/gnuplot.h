#pragma once
// The report's gnuplot runner: each chart's script and data written into charts/ (kept so that
// users can re-plot), and gnuplot run on the script, drawing the PNG and the SVG under
// temporary names renamed into place once both are drawn.
#include <filesystem>
#include <optional>
#include <string>

#include "compare/report/charts.h"

namespace qflow::compare::report {

// The first executable called `program` in the directories of PATH.
std::optional<std::filesystem::path> find_on_path(const std::string& program);

// Writes a chart's data and script into charts/ and, when gnuplot is available, draws its PNG
// and SVG; returns the reason the drawing is missing, or nothing when it was drawn.
std::optional<std::string> draw(const Chart& chart, const std::filesystem::path& charts,
                                const std::optional<std::filesystem::path>& gnuplot);

}  // namespace qflow::compare::report
