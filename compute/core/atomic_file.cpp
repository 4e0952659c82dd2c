#include "compute/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "compute/core/input_error.h"

namespace apsis {

namespace {
std::string os_error(const char* what) { return std::string(what) + ": " + std::strerror(errno); }
}  // namespace

// POSIX calls rather than a stream: an ofstream reports nothing of what its close (the final
// flush) meets, so a full disk left an empty or short file renamed into place as if complete.
// Every call is checked, the data and the folder are synced before and after the rename, and
// the temporary is removed on every failure path.
void write_file_atomically(const std::string& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    throw InputError(path, 0, "", "is a folder: give a file name to write the output to");
  }
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const fs::path tmp = target.string() + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path, 0, "", os_error("cannot write the output file"));
  auto fail = [&](const char* what) {
    const std::string message = os_error(what);
    ::close(fd);
    fs::remove(tmp, ec);
    throw InputError(path, 0, "", message);
  };
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot write the output file");
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot write the output file (sync)");
  if (::close(fd) != 0) {
    const std::string message = os_error("cannot write the output file (close)");
    fs::remove(tmp, ec);
    throw InputError(path, 0, "", message);
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string message = os_error("cannot write the output file (rename)");
    fs::remove(tmp, ec);
    throw InputError(path, 0, "", message);
  }
  // The rename itself is durable once the folder is synced (best effort: some file systems
  // refuse to open a folder for syncing).
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace apsis
