#pragma once
// Whole-file writes that no reader ever sees half done: the run's outputs, the comparison's
// records and the report's pages and charts all go through it.
#include <filesystem>
#include <string>

namespace qflow::compare {

// Writes text to path through a temporary file (path.partial) and a rename, so no reader ever
// sees half a file. Throws std::runtime_error when the temporary file cannot be written.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace qflow::compare
