#include "rover/core/Provenance.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <ctime>

#include "rover/core/BuildInfo.hpp"

namespace rover {

nlohmann::json provenance() {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::time_t now = std::time(nullptr);
  char when[32] = {0};
  std::tm utc{};
  // gmtime_r: std::gmtime returns a pointer to one static buffer shared by all threads.
  if (::gmtime_r(&now, &utc)) std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return {{"version", gitDescribe()}, {"dependencies", dependencyVersions()}, {"host", host}, {"started_utc", when}};
}

}  // namespace rover
