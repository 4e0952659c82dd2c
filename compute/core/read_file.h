// compute/core/read_file.h: reading an input file whole, with the checks every reader needs
// before it opens anything: a regular file (a folder, a FIFO without a writer or a device such
// as /dev/zero would otherwise block, loop or mislead), and a size bound.
#pragma once
#include <cstddef>
#include <string>

namespace apsis::compute {

// The bytes of `path`. Throws InputError naming the file, with what is wrong: no such file, a
// folder, not a regular file, larger than max_bytes, or unreadable (with the OS's reason).
// `what` names the content in the messages ("CDM", "decision JSON", "template").
std::string read_input_file(const std::string& path, std::size_t max_bytes, const char* what);

}  // namespace apsis::compute
