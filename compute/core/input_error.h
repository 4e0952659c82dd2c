// compute/core/input_error.h: the one error type for bad input (file, line, keyword, message).
#pragma once
#include <stdexcept>
#include <string>

namespace apsis {

// Raised for any problem with what the user gave us: a file that cannot be read, a keyword
// that is missing or malformed, an inconsistent option. The CLI prints what() and exits 2.
// what() reads "FILE:LINE: KEYWORD: message" with the parts that are known.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string keyword, std::string message);
  explicit InputError(std::string message) : InputError("", 0, "", std::move(message)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when not tied to a line
  const std::string& keyword() const { return keyword_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string keyword_;
  std::string message_;
};

}  // namespace apsis
