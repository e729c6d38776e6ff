#pragma once
/// \file FileSync.hpp
/// Durability helpers shared by AtomicFile and the plot batch (core only; not
/// installed): a process-wide counter for unique temporary names and a best
/// effort fsync of a file or directory.

#include <filesystem>

namespace rover::detail {

/// A number no other caller in this process has drawn: concurrent writers
/// (OpenMP threads) to the same target never share a temporary name.
unsigned long long nextTemporaryNumber();

/// fsync of `path`, a regular file or (directory = true) a directory, so
/// that after a crash a renamed file is complete and, for a directory, the
/// rename itself is durable (POSIX: a new directory entry is durable only
/// once the directory is synced). Best effort: a refusal is not an error.
void syncPath(const std::filesystem::path& path, bool directory);

}  // namespace rover::detail
