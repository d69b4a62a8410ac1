#pragma once
// Writes a whole file or nothing: the text goes to a temporary file beside the
// target, is flushed to disk, and is renamed over the target. A run killed
// half-way never leaves a half-written result that looks whole.
#include <filesystem>
#include <string>

namespace gnep::cosim {

// Throws std::runtime_error naming the file when it cannot be written.
void write_file_atomically(const std::filesystem::path& target, const std::string& contents);

}  // namespace gnep::cosim
