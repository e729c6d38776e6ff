#pragma once
/// \file Error.hpp
/// The project's exception hierarchy and the exit-status convention.
///
/// Library code throws; executables catch at `main` (see Main.hpp), print one
/// line to stderr and exit with:
///   - 2 for bad input (InputError: a file, flag or parameter is wrong),
///   - 1 for a failed computation (ComputationError: a solver did not converge,
///     a soil cannot carry a load, ...),
///   - 0 for success.

#include <stdexcept>
#include <string>

namespace rover {

/// Base of every error the project throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input. Carries where the fault is: file (may be empty for a command-line
/// value), 1-based line (0 when unknown) and the field or column name.
/// what() is the one-line message "file:line: field 'name': problem".
class InputError : public Error {
 public:
  InputError(std::string file, int line, std::string field, const std::string& problem);
  /// An input error that is not tied to a file (a flag, a --set value, ...).
  explicit InputError(const std::string& message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string field_;
  std::string problem_;
};

/// A computation that could not produce a trustworthy result.
class ComputationError : public Error {
 public:
  using Error::Error;
};

/// Exit status for an exception caught at main: 2 for InputError, 1 otherwise.
int exitStatusFor(const std::exception& e);

}  // namespace rover
