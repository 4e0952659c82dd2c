// compute/core/atomic_file.h: write an output file so that no one ever sees half of it.
#pragma once
#include <string>
#include <string_view>

namespace apsis {

// Writes `bytes` to `path` through "<path>.tmp-<pid>" and a rename (atomic on one file system);
// creates missing parent folders. Throws InputError naming the path when it cannot be written;
// the temporary file is removed on failure. The first write into a folder in a process
// removes the temporaries there of processes that no longer run (a kill -9, a power cut).
void write_file_atomically(const std::string& path, std::string_view bytes);

// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the temporaries being written at
// that moment and then end the process as the signal would have (same status for the shell).
// Called once by the CLI's main; a killed `apsis casi` left *.tmp-<pid> files (issue 15, 10).
void remove_temporaries_on_signals();

// The temporaries in `folder` ("<name>.tmp-<pid>", as write_file_atomically names them) whose
// process is gone, removed; returns how many. write_file_atomically calls it once a folder.
int remove_stale_temporaries(const std::string& folder);

}  // namespace apsis
