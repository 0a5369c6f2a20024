// Writing files so that nothing is ever half-written: write to FILE.tmp, then
// rename (atomic on POSIX within one file system).
#pragma once

#include <string>

namespace dem
{
  /// Writes text to path atomically; throws std::runtime_error naming the path.
  void write_file_atomic(const std::string &path, const std::string &text);
  /// Creates a directory and its parents (like mkdir -p); throws on failure.
  void make_directories(const std::string &path);
} // namespace dem
