#pragma once
/// \file AtomicFile.h
/// Output files are written under a temporary name in the same directory and then renamed to their
/// final name (rename within one directory is atomic on POSIX): a run killed mid-write leaves the
/// previous complete file, or none, under the final name, never a half-written one.

#include <filesystem>
#include <string>

namespace janssen {

/// "<path>.tmp": where a file is written before it is renamed to `path`.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

/// Renames `temporary` to `path`, replacing any file there. Throws std::runtime_error naming both.
void replaceFile(const std::filesystem::path& temporary, const std::filesystem::path& path);

/// Writes `content` to `path` through a temporary file. Throws std::runtime_error naming the file.
void writeFileAtomically(const std::filesystem::path& path, const std::string& content);

} // namespace janssen
