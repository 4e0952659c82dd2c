// compute/core/atomic_file.h: write an output file so that no one ever sees half of it.
#pragma once
#include <string>
#include <string_view>

namespace apsis {

// Writes `bytes` to `path` through "<path>.tmp-<pid>" and a rename (atomic on one file system);
// creates missing parent folders. Throws InputError naming the path when it cannot be written;
// the temporary file is removed on failure.
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace apsis
