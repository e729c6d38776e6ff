#pragma once
/// \file Journal.hpp
/// The journal of a sweep: an append-only file to which every finished point
/// is written as one complete CSV row, with one write(2) call, as soon as it
/// finishes. It is what makes a sweep resumable and loss-free:
///   - a row reaches the kernel before the next point starts, so a process
///     killed (even by SIGKILL) loses only the points being evaluated;
///   - a row is never interleaved with another (one write per row under a
///     mutex, O_APPEND), so the only damage a kill can do is a trailing line
///     without its newline, which recoverJournal() discards;
///   - an exclusive advisory lock (flock) stops two runs from writing the same
///     journal.
/// No fsync per row: a power failure (not a process kill) can lose the rows
/// the kernel had not written yet.
///
/// Layout: a first line "# rover sweep journal v1, fingerprint F, points N,
/// shard K/M" (the preamble, see journalPreamble()), the results header
/// (ResultFile.hpp), then rows in completion order.
///
/// File names: the journal of a run is `base` (e.g. DIR/results.journal.csv);
/// MPI rank r > 0 writes `base` with ".rank<r>" before the extension
/// (DIR/results.journal.rank1.csv).

#include <cstddef>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "rover/optimize/sweep/ResultFile.hpp"

namespace rover::opt {

/// The two preamble lines (ending in '\n') of a journal.
std::string journalPreamble(std::string_view fingerprint, std::size_t points, const Shard& shard,
                            const ResultLayout& layout);

/// An open journal. Thread-safe append().
class ResultJournal {
 public:
  /// Opens `path` for appending. If it does not exist (or holds only part of
  /// the preamble), it is created atomically with `preamble`. Throws
  /// InputError if another process holds the journal's lock, rover::Error if
  /// it cannot be opened. An existing file must start with `preamble` (call
  /// recoverJournal() first).
  ResultJournal(std::filesystem::path path, std::string_view preamble);
  ResultJournal(const ResultJournal&) = delete;
  ResultJournal& operator=(const ResultJournal&) = delete;
  ~ResultJournal();

  /// Appends one complete row (must end in '\n') with a single write(2).
  /// Throws rover::Error when the write fails (disk full, ...).
  void append(std::string_view row);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::mutex mutex_;
};

/// Rows found in the journals of a previous run.
struct RecoveredRows {
  std::vector<PointResult> rows;  ///< first occurrence of each id, in file order
  std::size_t files = 0;          ///< journals read
  std::size_t partial_lines = 0;  ///< trailing incomplete lines discarded
};

/// Reads every journal of `base` (journalFiles()). Each must begin with
/// `preamble`, else InputError ("written by a different sweep": other
/// parameters, points or shard). A trailing line without newline is cut off
/// the file (ftruncate) so that appending can resume cleanly. Every complete
/// row must parse, have an id < total in `shard`; otherwise InputError naming
/// file and line. A journal holding only part of its preamble counts as empty.
RecoveredRows recoverJournals(const std::filesystem::path& base, std::string_view preamble, const ResultLayout& layout,
                              const Shard& shard, std::size_t total);

/// Journal file of MPI rank `rank` (rank 0: `base` itself).
std::filesystem::path rankJournal(const std::filesystem::path& base, int rank);

/// Existing journals of `base`: the file itself and every rank file.
std::vector<std::filesystem::path> journalFiles(const std::filesystem::path& base);

/// Deletes every journal of `base`; throws InputError if one is locked by a
/// running process.
void removeJournals(const std::filesystem::path& base);

}  // namespace rover::opt
