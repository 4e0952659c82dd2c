#include "compute/core/read_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "compute/core/input_error.h"

namespace apsis::compute {

std::string read_input_file(const std::string& path, std::size_t max_bytes, const char* what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw InputError(path, 0, "",
                     std::string("cannot open the ") + what + ": " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) {
    throw InputError(path, 0, "", std::string("is a folder; give a ") + what + " file");
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path, 0, "",
                     std::string("is not a regular file (a FIFO, socket or device); "
                                 "give a ") +
                         what + " file");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > max_bytes) {
    throw InputError(path, 0, "",
                     "file is " + std::to_string(size) + " bytes; a " + what + " is limited to " +
                         std::to_string(max_bytes) + " bytes");
  }
  const std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    throw InputError(path, 0, "",
                     std::string("cannot open the ") + what + ": " + std::strerror(errno));
  }
  std::string text(size, '\0');
  const std::size_t got = size ? std::fread(text.data(), 1, size, f.get()) : 0;
  if (got != size || std::ferror(f.get())) {
    throw InputError(path, 0, "",
                     std::string("cannot read the ") + what + ": " +
                         (errno ? std::strerror(errno) : "short read"));
  }
  return text;
}

}  // namespace apsis::compute
