// tests/fuzz/fuzz_input.h: what every fuzz target shares: the input as text, and the one rule
// of a hostile input: it may be refused with an apsis::InputError (exit 2 in the CLI) and
// nothing else. Any other exception escapes LLVMFuzzerTestOneInput, which terminates the
// process: libFuzzer (and the replay driver under ctest) report it as a crash.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "compute/core/input_error.h"

namespace apsis::fuzz {

inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `read` on the input; an InputError is the expected refusal of bad input.
template <class Read>
int refuse_only_with_input_error(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace apsis::fuzz
