#pragma once
/// \file CommandLine.hpp
/// Command-line parsing under the project's conventions, for every executable
/// (CLI11, Debian's libcli11-dev, header-only): --help prints the usage and
/// exits 0; any parse error (unknown flag, missing required option, value of
/// the wrong type) becomes an InputError, i.e. one line on stderr and exit 2
/// through rover::runMain. Include only from executables (needs CLI11).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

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

}  // namespace rover
