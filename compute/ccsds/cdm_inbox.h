// compute/ccsds/cdm_inbox.h: which files of a folder are CDMs (the nightly job's inbox, and the
// folders `--history DIR` stands for).
#pragma once
#include <string>
#include <vector>

namespace apsis::compute {

// Whether a file name has a CDM extension: .cdm, .xml, .kvn, .txt (KVN and XML are told apart
// by content when read).
bool is_cdm_file_name(const std::string& name);

// The CDM files under `folder`, recursively: regular files only (symbolic links, FIFOs and
// devices are left alone, so a link cannot pull a file from outside the inbox in or loop),
// hidden names (".*", e.g. a half-transferred ".x.cdm.part" or an editor's file) skipped, the
// paths sorted bytewise so that every machine sees the same order. Throws InputError naming the
// folder when it is missing or not a folder.
std::vector<std::string> find_cdm_files(const std::string& folder);

}  // namespace apsis::compute
