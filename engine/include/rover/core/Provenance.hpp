#pragma once
/// \file Provenance.hpp
/// What every meta.json / fit.json records about the run that produced it.

#include <nlohmann/json_fwd.hpp>  // the full header only where JSON is built or read (build time, issue 18)

namespace rover {

/// {"version": git describe, "dependencies": "...", "host": hostname,
///  "started_utc": ISO-8601 time of the call}.
nlohmann::json provenance();

}  // namespace rover
