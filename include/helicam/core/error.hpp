#pragma once
/// \file Typed errors and the diagnostic record every input problem is reported as.

#include <stdexcept>
#include <string>
#include <vector>

namespace helicam::core {

/// One problem with the user's input: where it is, what was written, and what is allowed.
struct Diagnostic {
  std::string file;     ///< input file the problem is in; empty when the input did not come from a file
  std::string key;      ///< dotted key path such as "design.lambda"; empty for file-level problems
  int line = 0;         ///< 1-based line of the key in the file, 0 when unknown
  int column = 0;       ///< 1-based column, 0 when unknown
  std::string value;    ///< the offending value as written; empty when the key is missing
  std::string message;  ///< what is wrong and what is allowed
};

/// A number as diagnostics print it: the shortest text that reads back to the same double.
std::string format_number(double value);

/// A problem with the option or field `key` (no file yet; a job reader adds it), value formatted.
Diagnostic problem(std::string key, double value, std::string message);

/// "file:line:col: key = value: message", leaving out the parts that are unknown.
std::string format(const Diagnostic& diagnostic);

/// The input breaks a documented rule. Carries every problem found, not only the first.
class InvalidInput : public std::runtime_error {
 public:
  explicit InvalidInput(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const noexcept { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// A file could not be read or written.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace helicam::core
