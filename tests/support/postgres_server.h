// tests/support/postgres_server.h: a throwaway PostgreSQL cluster for the store's tests and
// bench: Debian's initdb and pg_ctl in a temporary folder, listening only on a unix socket in
// that folder, owned by an unprivileged user when the tests run as root (PostgreSQL refuses to
// run as root). Started on first use, once per process; stopped and removed at the end, also
// when the process dies (a guardian process waits on a pipe and cleans up when it closes).
#pragma once
#include <fcntl.h>
#include <grp.h>
#include <pwd.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace apsis::test {

class PostgresServer {
 public:
  // The one server of this process, started on first call; nullptr (with why_not()) when it
  // cannot start here.
  static PostgresServer* instance() {
    static PostgresServer server;
    return server.ready_ ? &server : nullptr;
  }
  static const std::string& why_not() { return failure(); }

  // A libpq URI of the cluster's "apsis" database, with `search_path` set to `schema` when
  // given (a test gets its own schema: cheaper than a database each).
  std::string url(const std::string& schema = "") const {
    std::string u = "postgresql:///apsis?host=" + dir_ + "&user=apsis";
    if (!schema.empty()) u += "&options=-csearch_path%3D" + schema;
    return u;
  }
  const std::string& socket_dir() const { return dir_; }
  const std::string& bin_dir() const { return bin_; }

  // Runs psql with `sql` on the apsis database; returns whether it succeeded.
  bool psql(const std::string& sql) const {
    return run({bin_ + "/psql", "-X", "-q", "-v", "ON_ERROR_STOP=1", "-h", dir_, "-U", "apsis",
                "-d", "apsis", "-c", sql},
               "") == 0;
  }

  ~PostgresServer() { stop(); }

 private:
  static std::string& failure() {
    static std::string why;
    return why;
  }

  PostgresServer() { start(); }

  void start() {
    bin_ = find_bin_dir();
    if (bin_.empty())
      return fail(
          "PostgreSQL server binaries not found (/usr/lib/postgresql/*/bin/initdb; "
          "scripts/setup installs the postgresql package)");
    if (geteuid() == 0 && !pick_unprivileged_user()) return;
    char templ[] = "/tmp/apsis-pg-XXXXXX";
    if (!mkdtemp(templ)) return fail("cannot make a temporary folder");
    dir_ = templ;
    if (uid_ && chown(dir_.c_str(), *uid_, *gid_) != 0)
      return fail("cannot give " + dir_ + " to the server's user");
    const std::string data = dir_ + "/data", log = dir_ + "/server.log";
    if (run({bin_ + "/initdb", "-D", data, "-U", "apsis", "-A", "trust", "-E", "UTF8", "--locale=C",
             "--no-sync"},
            dir_ + "/initdb.log") != 0)
      return fail("initdb failed: " + slurp(dir_ + "/initdb.log"), true);
    // Unix socket in the folder only, no TCP; fsync off: a test cluster need not survive a
    // power cut.
    if (run({bin_ + "/pg_ctl", "-D", data, "-l", log, "-w", "-t", "60", "-o",
             "-k " + dir_ + " -c listen_addresses='' -c fsync=off -c full_page_writes=off",
             "start"},
            dir_ + "/pg_ctl.log") != 0)
      return fail("pg_ctl start failed: " + slurp(dir_ + "/pg_ctl.log") + slurp(log), true);
    started_ = true;
    start_guardian();
    if (run({bin_ + "/createdb", "-h", dir_, "-U", "apsis", "apsis"}, dir_ + "/createdb.log") != 0)
      return fail("createdb failed: " + slurp(dir_ + "/createdb.log"), true);
    ready_ = true;
  }

  void fail(const std::string& why, bool cleanup = false) {
    failure() = why;
    if (cleanup) stop();
  }

  static std::string find_bin_dir() {
    std::vector<std::string> found;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/usr/lib/postgresql", ec))
      if (std::filesystem::exists(e.path() / "bin" / "initdb")) found.push_back(e.path() / "bin");
    if (found.empty()) return "";
    // The highest major version (names are numbers: compare by length, then text).
    std::sort(found.begin(), found.end(), [](const std::string& a, const std::string& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
    return found.back();
  }

  // As root: the server runs as "nobody" (present on Debian), or as "apsis-pg" made with
  // useradd -r where nobody is missing.
  bool pick_unprivileged_user() {
    for (int attempt = 0; attempt < 2; ++attempt) {
      for (const char* name : {"nobody", "apsis-pg"}) {
        if (const passwd* pw = getpwnam(name)) {
          uid_ = pw->pw_uid;
          gid_ = pw->pw_gid;
          return true;
        }
      }
      if (attempt == 0 &&
          std::system("useradd -r -M -s /usr/sbin/nologin apsis-pg >/dev/null 2>&1") != 0)
        break;
    }
    fail("running as root and no unprivileged user (nobody) to own the test cluster");
    return false;
  }

  // Runs argv (as the server's user when root), output to `log` (or /dev/null); returns the
  // exit status.
  int run(const std::vector<std::string>& argv, const std::string& log) const {
    const pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
      const std::string out = log.empty() ? "/dev/null" : log;
      if (uid_) {
        if (setgroups(0, nullptr) != 0 || setgid(*gid_) != 0 || setuid(*uid_) != 0) _exit(126);
      }
      if (FILE* f = std::fopen(out.c_str(), "a")) {
        dup2(fileno(f), 1);
        dup2(fileno(f), 2);
      }
      // The server's user may not read the working folder (a root-owned build tree).
      if (chdir(dir_.empty() ? "/" : dir_.c_str()) != 0) _exit(126);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  static std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  // A child that blocks reading a pipe whose only writer is this process: when this process
  // ends in any way (even kill -9), the read returns and the child stops the cluster and
  // removes its folder.
  void start_guardian() {
    int fds[2];
    if (pipe(fds) != 0) return;
    const pid_t pid = fork();
    if (pid < 0) return;
    if (pid == 0) {
      close(fds[1]);
      setsid();  // not killed with the test's process group
      signal(SIGINT, SIG_IGN);
      char c;
      while (read(fds[0], &c, 1) != 0 && errno == EINTR) {
      }
      stop_cluster();
      _exit(0);
    }
    close(fds[0]);
    guardian_pipe_ = fds[1];
    // Children the tests fork must not keep the guardian waiting.
    fcntl(guardian_pipe_, F_SETFD, FD_CLOEXEC);
    guardian_ = pid;
  }

  void stop_cluster() {
    if (started_)
      run({bin_ + "/pg_ctl", "-D", dir_ + "/data", "-m", "immediate", "-w", "stop"}, "");
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }

  void stop() {
    if (guardian_ > 0) {
      close(guardian_pipe_);
      int status = 0;
      waitpid(guardian_, &status, 0);
      guardian_ = 0;
      started_ = false;
      dir_.clear();
      return;
    }
    stop_cluster();
    started_ = false;
    dir_.clear();
  }

  std::string bin_, dir_;
  std::optional<uid_t> uid_;
  std::optional<gid_t> gid_;
  bool started_ = false, ready_ = false;
  pid_t guardian_ = 0;
  int guardian_pipe_ = -1;
};

}  // namespace apsis::test
