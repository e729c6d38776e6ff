#include "rover/core/Error.hpp"

namespace rover {
namespace {
std::string formatLocation(const std::string& file, int line, const std::string& field,
                           const std::string& problem) {
  std::string s;
  if (!file.empty()) {
    s.append(file);
    if (line > 0) s.append(1, ':').append(std::to_string(line));
    s.append(": ");
  }
  if (!field.empty()) s.append("field '").append(field).append("': ");
  s.append(problem);
  return s;
}
}  // namespace

InputError::InputError(std::string file, int line, std::string field, const std::string& problem)
    : Error(formatLocation(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      problem_(problem) {}

InputError::InputError(const std::string& message) : Error(message), problem_(message) {}

int exitStatusFor(const std::exception& e) {
  return dynamic_cast<const InputError*>(&e) != nullptr ? 2 : 1;
}

}  // namespace rover
