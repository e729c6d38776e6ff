#pragma once
/// \file Provenance.hpp
/// What every meta.json / fit.json records about the run that produced it.

#include <nlohmann/json.hpp>

namespace rover {

/// {"version": git describe, "dependencies": "...", "host": hostname,
///  "started_utc": ISO-8601 time of the call}.
nlohmann::json provenance();

}  // namespace rover
