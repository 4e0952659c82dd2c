// bench/bench_flags.h: the benchmarks' own flags (such as --no-scipy), taken out of argv before
// Google Benchmark reads the rest.
#pragma once
#include <string>
#include <vector>

namespace apsis::bench {

// argv without `flag`; *found says whether it was there.
inline std::vector<char*> take_flag(int argc, char** argv, const std::string& flag, bool* found) {
  std::vector<char*> args;
  *found = false;
  for (int i = 0; i < argc; ++i) {
    if (flag == argv[i]) {
      *found = true;
    } else {
      args.push_back(argv[i]);
    }
  }
  return args;
}

}  // namespace apsis::bench
