#pragma once
/// \file Main.hpp
/// One wrapper for every executable's main(): it applies the exit-status
/// convention of Error.hpp and prints exactly one line to stderr on failure.

#include <exception>
#include <iostream>
#include <string_view>

#include "rover/core/Error.hpp"

namespace rover {

/// Runs `body` (returning the exit status) and turns exceptions into
/// "program: error: message" on stderr plus the conventional status.
template <class Body>
int runMain(std::string_view program, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << '\n';
    return exitStatusFor(e);
  }
}

}  // namespace rover
