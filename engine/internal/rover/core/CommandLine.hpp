#pragma once
/// \file CommandLine.hpp
/// Command-line parsing under the project's conventions, for every executable
/// (CLI11, Debian's libcli11-dev, header-only): --help prints the usage and
/// exits 0; any parse error (unknown flag, missing required option, value of
/// the wrong type) becomes an InputError, i.e. one line on stderr and exit 2
/// through rover::runMain. Include only from executables (needs CLI11).

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "rover/core/Error.hpp"

namespace rover {

/// Parses; returns the exit status to return immediately (after --help), or
/// nothing to carry on.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string(e.what()) + " (see --help)");
  }
  return std::nullopt;
}

/// Checks a number read from the command line: finite and within [lo, hi]
/// (the plausible range the README's "Input ranges" table lists). InputError
/// "<what>: <x>: must be finite" or "<what>: <x> is out of range [lo, hi] <unit>".
inline void checkRange(std::string_view what, double x, double lo, double hi, std::string_view unit = "") {
  auto text = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  if (!std::isfinite(x)) throw InputError(std::string(what) + ": " + text(x) + ": must be finite");
  if (!(x >= lo && x <= hi))
    throw InputError(std::string(what) + ": " + text(x) + " is out of range [" + text(lo) + ", " + text(hi) + "]" +
                     (unit.empty() ? std::string() : " " + std::string(unit)));
}

namespace detail {
inline std::string quoted(std::string_view what, const std::filesystem::path& p) {
  return std::string(what) + " " + p.string();
}

/// Too long for the kernel: a component over NAME_MAX or a path over PATH_MAX.
inline void checkPathLength(std::string_view what, const std::filesystem::path& shown,
                            const std::filesystem::path& longest) {
  if (longest.native().size() >= PATH_MAX)
    throw InputError(quoted(what, shown) + ": path too long (" + std::to_string(longest.native().size()) +
                     " characters with the file names written there; at most " + std::to_string(PATH_MAX - 1) + ")");
  for (const auto& part : longest)
    if (part.native().size() > NAME_MAX)
      throw InputError(quoted(what, shown) + ": a name of " + std::to_string(part.native().size()) +
                       " characters is too long (at most " + std::to_string(NAME_MAX) + ")");
}

/// `p` does not exist: its nearest existing ancestor must be a directory we
/// may create entries in.
inline void checkCreatable(std::string_view what, const std::filesystem::path& p) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path a = fs::absolute(p, ec).lexically_normal();
  if (a.has_filename() == false) a = a.parent_path();
  do {
    a = a.parent_path();
  } while (!fs::exists(a, ec) && a != a.root_path());
  if (!fs::is_directory(a, ec)) throw InputError(quoted(what, p) + ": " + a.string() + " is not a directory");
  if (::access(a.c_str(), W_OK | X_OK) != 0)
    throw InputError(quoted(what, p) + ": cannot be created: " + a.string() + " is not writable (" +
                     std::strerror(errno) + ")");
}
}  // namespace detail

/// Checks, before anything is computed, that `dir` can be a run's output
/// directory: not too long, an existing writable directory or creatable (its
/// nearest existing ancestor a writable directory), and none of `files` (the
/// names the run writes there) an existing directory. InputError naming
/// `what` (the flag) otherwise. Root passes access() everywhere: on a
/// read-only or virtual file system the failure then comes when the
/// directory is created, which the caller must report as InputError too.
inline void checkOutputDirectory(std::string_view what, const std::filesystem::path& dir,
                                 const std::vector<std::string>& files) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw InputError(std::string(what) + ": empty path");
  for (const auto& f : files) detail::checkPathLength(what, dir, dir / f);
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    detail::checkCreatable(what, dir);
    return;
  }
  if (!fs::is_directory(dir, ec)) throw InputError(detail::quoted(what, dir) + ": exists and is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(detail::quoted(what, dir) + ": not writable (" + std::strerror(errno) + ")");
  for (const auto& f : files)
    if (fs::is_directory(dir / f, ec))
      throw InputError(detail::quoted(what, dir) + ": " + (dir / f).string() +
                       " is a directory where the run writes a file");
}

/// Checks, before anything is computed, that `file` can be written
/// atomically (a temporary file in its directory, renamed onto it): not a
/// directory, not too long, its directory existing and writable or
/// creatable. InputError naming `what` otherwise.
inline void checkOutputFile(std::string_view what, const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  if (file.empty()) throw InputError(std::string(what) + ": empty path");
  if (!file.has_filename()) throw InputError(detail::quoted(what, file) + ": names a directory, not a file");
  detail::checkPathLength(what, file, file.native() + ".tmp.XXXXXXX");
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(detail::quoted(what, file) + ": is a directory");
  const fs::path parent = file.has_parent_path() ? file.parent_path() : fs::path(".");
  if (!fs::exists(parent, ec)) {
    detail::checkCreatable(what, parent);
    return;
  }
  if (!fs::is_directory(parent, ec))
    throw InputError(detail::quoted(what, file) + ": " + parent.string() + " is not a directory");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw InputError(detail::quoted(what, file) + ": " + parent.string() + " is not writable (" +
                     std::strerror(errno) + ")");
}

}  // namespace rover
