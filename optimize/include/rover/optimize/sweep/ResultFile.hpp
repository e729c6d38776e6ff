#pragma once
/// \file ResultFile.hpp
/// The results table of a sweep: one CSV row per point, columns
///
///     id, seed, <swept parameters...>, status, <outputs...>, error, eval_time_s
///
/// `status` is "ok" or "failed"; a failed point has empty output fields and a
/// one-line `error`. Numbers are written with round-trip precision
/// (rover::formatNumber), texts with rover::csvField. `eval_time_s` (the wall
/// time of the evaluation) is the only column that depends on the run: the
/// file is otherwise identical byte for byte whatever the thread count, shard
/// split or number of MPI ranks, because rows are sorted by id.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rover/optimize/sweep/Sweep.hpp"

namespace rover::opt {

/// Named outputs of one evaluation, in any order; every declared output must
/// appear exactly once.
using Outputs = std::vector<std::pair<std::string, double>>;

/// One finished point: its id, whether it failed, and its complete CSV row
/// (ending in '\n').
struct PointResult {
  std::size_t id = 0;
  bool failed = false;
  std::string row;
};

/// Column layout of a results table.
class ResultLayout {
 public:
  /// Throws rover::Error when a name is empty, repeated, or one of the fixed
  /// columns (id, seed, status, error, eval_time_s).
  ResultLayout(std::vector<std::string> parameters, std::vector<std::string> outputs);

  const std::vector<std::string>& parameters() const { return parameters_; }
  const std::vector<std::string>& outputs() const { return outputs_; }
  std::vector<std::string> columns() const;
  /// The header row, ending in '\n'.
  std::string header() const;
  /// Column index of `status` (2 + number of parameters).
  std::size_t statusColumn() const { return 2 + parameters_.size(); }
  std::size_t columnCount() const { return parameters_.size() + outputs_.size() + 5; }

  /// Row of a successful point. If `outputs` lacks a declared output, holds an
  /// undeclared one or repeats one, the row is a failed row saying so.
  PointResult okRow(const Point& point, const Outputs& outputs, double seconds) const;
  /// Row of a failed point; `error` is flattened to one line.
  PointResult failedRow(const Point& point, std::string_view error, double seconds) const;

 private:
  std::string prefix(const Point& point) const;
  std::vector<std::string> parameters_;
  std::vector<std::string> outputs_;
};

/// Parses the id and status of a row read back from a journal or a shard
/// file. Returns false when the line does not have `columns` fields, a
/// non-negative integer id, and a status of "ok" or "failed".
bool parseResultRow(std::string_view line, std::size_t columns, std::size_t status_column, PointResult& out);

/// Sorts `rows` by id and throws rover::Error if an id appears twice.
void sortResults(std::vector<PointResult>& rows);

/// Writes header + rows (sorted by id) atomically (rover::AtomicFile).
void writeResultFile(const std::filesystem::path& path, const std::string& header, std::vector<PointResult> rows);

/// Which points a process evaluates: the ids with id % count == index.
struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;
  bool contains(std::size_t id) const { return id % count == index; }
  bool whole() const { return count == 1; }
  /// "K/M".
  std::string str() const;
};

/// Parses "K/M" (0 <= K < M); throws InputError naming `what` otherwise.
Shard parseShard(std::string_view text, std::string_view what = "--shard");

/// File of one shard in a merge: the shard it holds and where it is.
struct ShardFile {
  Shard shard;
  std::filesystem::path path;
};

/// Header and rows of merged shard files.
struct MergedResults {
  std::string header;
  std::vector<PointResult> rows;  ///< sorted by id, ids 0..total-1
  std::size_t failed = 0;
};

/// Reads the result files of all shards of one sweep of `total` points and
/// checks that the shards are exactly 0..M-1 of one M, that all files have the
/// same header, and that every id in 0..total-1 appears exactly once and in
/// the file of its own shard. Throws InputError naming the file and line (or
/// the missing shard / id) otherwise.
MergedResults mergeShardFiles(const std::vector<ShardFile>& files, std::size_t total);

}  // namespace rover::opt
