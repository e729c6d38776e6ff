#include "rover/core/JsonFile.hpp"

#include <algorithm>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"

namespace rover {

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  const std::string text = readTextFile(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based and may point one past the end on a truncated file.
    const auto upto = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
    throw InputError(path.string(), line, "", "not valid JSON: " + std::string(e.what()));
  }
}

}  // namespace rover
