#pragma once
// Whole-file writes that never leave a partial file: the content goes to a temporary file
// in the destination directory, is flushed to disk, and is renamed over the destination.
// A reader sees either the old file or the complete new one.
#include <string>
#include <string_view>

namespace cytoquake::io {

/// Writes `content` to `path` atomically. Throws std::runtime_error (naming the path) on failure.
void write_file_atomic(const std::string& path, std::string_view content);

/// Reads a whole file; throws std::runtime_error naming the path if it cannot be read.
std::string read_file(const std::string& path);

}  // namespace cytoquake::io
