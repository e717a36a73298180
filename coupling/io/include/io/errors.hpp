#pragma once
// The failures of a run, by the exit status the executables give them (command_line.hpp).
#include <stdexcept>
#include <string>

namespace io {

// A run that cannot go on (divergence, non-convergence): exit status 1, results kept.
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Input a run cannot start from (exit status 2): a bad case (CaseError) or a result file that
// --restart cannot continue (checkpoint_file.hpp).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad input. what() is the full one-line message: "FILE: POINTER: expected X, found Y".
class CaseError : public InputError {
 public:
  CaseError(const std::string& file, const std::string& pointer, const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& message() const { return message_; }  // without the file and pointer

 private:
  std::string file_, pointer_, message_;
};

// An I/O failure on the result file (exit status 3 in the executables).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `text` with its control characters (a NUL in a key would cut the printed line) as \u00XX.
std::string printable(const std::string& text);

}  // namespace io
