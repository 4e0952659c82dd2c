#include "compute/core/input_error.h"

namespace apsis {
namespace {
std::string compose(const std::string& file, int line, const std::string& keyword,
                    const std::string& message) {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
  }
  if (!keyword.empty()) out += keyword + ": ";
  out += message;
  return out;
}
}  // namespace

InputError::InputError(std::string file, int line, std::string keyword, std::string message)
    : std::runtime_error(compose(file, line, keyword, message)),
      file_(std::move(file)),
      line_(line),
      keyword_(std::move(keyword)),
      message_(std::move(message)) {}

}  // namespace apsis
