#include "compute/core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

#include "compute/core/input_error.h"

namespace apsis {

namespace {
std::string os_error(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

// The temporaries being written now, for the signal handler, which may only call
// async-signal-safe functions (unlink, signal, raise): fixed slots of plain characters, claimed
// and released with atomics. A few threads write at once (casi's events); a write that finds
// no free slot still works, it is only not cleaned on a signal (the next run removes it).
constexpr int kSlots = 64;
constexpr size_t kSlotPath = 4096;  // PATH_MAX
char g_slot_path[kSlots][kSlotPath];
std::atomic<int> g_slot_state[kSlots];  // 0 free, 1 being filled or emptied, 2 holds a path

class InFlightTemporary {
 public:
  explicit InFlightTemporary(const std::string& tmp) {
    if (tmp.size() >= kSlotPath) return;
    for (int i = 0; i < kSlots; ++i) {
      int expected = 0;
      if (g_slot_state[i].compare_exchange_strong(expected, 1)) {
        std::memcpy(g_slot_path[i], tmp.c_str(), tmp.size() + 1);
        g_slot_state[i].store(2);
        slot_ = i;
        return;
      }
    }
  }
  ~InFlightTemporary() {
    if (slot_ >= 0) g_slot_state[slot_].store(0);
  }
  InFlightTemporary(const InFlightTemporary&) = delete;
  InFlightTemporary& operator=(const InFlightTemporary&) = delete;

 private:
  int slot_ = -1;
};

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (int i = 0; i < kSlots; ++i) {
    if (g_slot_state[i].load() == 2) ::unlink(g_slot_path[i]);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// The pid of a temporary name "<name>.tmp-<pid>", or 0.
pid_t temporary_pid(const std::string& entry) {
  const size_t at = entry.rfind(".tmp-");
  if (at == std::string::npos || at == 0 || at + 5 >= entry.size()) return 0;
  const char* digits = entry.c_str() + at + 5;
  if (*digits < '0' || *digits > '9') return 0;
  char* end = nullptr;
  const long pid = std::strtol(digits, &end, 10);
  if (*end != '\0' || pid <= 0 || pid > 4194304) return 0;  // Linux's pid_max limit
  return static_cast<pid_t>(pid);
}
}  // namespace

void remove_temporaries_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_reraise;
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

int remove_stale_temporaries(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  int removed = 0;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t pid = temporary_pid(it->path().filename().string());
    // kill(pid, 0) fails with ESRCH when no such process exists (EPERM: it exists, not ours).
    if (pid == 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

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
  {
    // Once a folder a process: `apsis casi` writes thousands of files into one folder, and a
    // scan per file would make that quadratic.
    static std::mutex mu;
    static std::set<std::string> cleaned;
    const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
    std::lock_guard<std::mutex> lock(mu);
    if (cleaned.insert(dir).second) remove_stale_temporaries(dir);
  }
  const fs::path tmp = target.string() + ".tmp-" + std::to_string(::getpid());
  const InFlightTemporary in_flight(tmp.string());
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
