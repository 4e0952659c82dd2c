// Tests of compute/core/atomic_file.h against what a killed run leaves (issue 15 item 10):
// a temporary of a dead process is removed by the next write, one of a live process is not,
// and a SIGTERM during a write removes the temporary being written.
#include "compute/core/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/support/shared.h"

namespace apsis {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p =
      test::build_dir() / "test-artifacts/atomic_file" / std::to_string(::getpid()) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// The pid of a process that has ended (a child that exited and was reaped).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST(AtomicFile, NextWriteRemovesTemporariesOfDeadProcesses) {
  const fs::path dir = scratch("stale");
  const fs::path target = dir / "casi.json";
  const fs::path stale = dir / ("casi.json.tmp-" + std::to_string(dead_pid()));
  const fs::path stale_other = dir / ("leo000001.cdm.tmp-" + std::to_string(dead_pid()));
  const fs::path live = dir / ("casi.json.tmp-" + std::to_string(::getppid()));
  const fs::path unrelated = dir / "notes.tmp-draft";
  for (const fs::path& p : {stale, stale_other, live, unrelated}) std::ofstream(p) << "half";
  write_file_atomically(target.string(), "{}\n");
  EXPECT_FALSE(fs::exists(stale)) << "a dead run's temporary is left";
  EXPECT_FALSE(fs::exists(stale_other)) << "a dead run's temporary is left";
  EXPECT_TRUE(fs::exists(live)) << "a running process's temporary must stay";
  EXPECT_TRUE(fs::exists(unrelated)) << "only NAME.tmp-<pid> names are temporaries";
  EXPECT_TRUE(fs::exists(target));
  EXPECT_EQ(remove_stale_temporaries(dir.string()), 0);
}

// A child blocks inside write_file_atomically: its temporary name is a FIFO that nobody reads,
// so open() waits (deterministically mid-write). SIGTERM must remove it when the handlers are
// installed; without them the temporary stays (the old behaviour, a control that the test can
// fail).
bool sigterm_leaves_temporary(bool install_handlers) {
  const fs::path dir = scratch(install_handlers ? "signal" : "signal-control");
  const fs::path target = dir / "out.json";
  int ready[2];
  if (::pipe(ready) != 0) return true;
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(ready[0]);
    const std::string tmp = target.string() + ".tmp-" + std::to_string(::getpid());
    ::mkfifo(tmp.c_str(), 0600);
    if (install_handlers) remove_temporaries_on_signals();
    (void)!::write(ready[1], "x", 1);
    write_file_atomically(target.string(), "never written");
    ::_exit(3);
  }
  ::close(ready[1]);
  char c = 0;
  (void)!::read(ready[0], &c, 1);
  ::close(ready[0]);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the blocking open()
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM)
      << "the process must still end as SIGTERM ends it (status " << status << ")";
  const fs::path tmp = target.string() + ".tmp-" + std::to_string(child);
  const bool left = fs::exists(fs::symlink_status(tmp));
  fs::remove(tmp);
  return left;
}

TEST(AtomicFile, SigtermRemovesTheTemporaryBeingWritten) {
  EXPECT_TRUE(sigterm_leaves_temporary(false)) << "control: without handlers it stays";
  EXPECT_FALSE(sigterm_leaves_temporary(true)) << "the handler must remove it";
}

}  // namespace
}  // namespace apsis
