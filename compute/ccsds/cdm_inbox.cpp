#include "compute/ccsds/cdm_inbox.h"

#include <algorithm>
#include <filesystem>

#include "compute/core/input_error.h"

namespace apsis::compute {

bool is_cdm_file_name(const std::string& name) {
  const std::string ext = std::filesystem::path(name).extension().string();
  return ext == ".cdm" || ext == ".xml" || ext == ".kvn" || ext == ".txt";
}

std::vector<std::string> find_cdm_files(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(folder, ec);
  if (ec || !fs::exists(st)) throw InputError(folder, 0, "", "no such folder");
  if (!fs::is_directory(st)) throw InputError(folder, 0, "", "not a folder");
  std::vector<std::string> out;
  // skip_permission_denied: an unreadable sub-folder of a shared inbox must not stop the run.
  fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
  if (ec) throw InputError(folder, 0, "", "cannot read the folder: " + ec.message());
  for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
    if (ec) throw InputError(folder, 0, "", "cannot read the folder: " + ec.message());
    const std::string name = it->path().filename().string();
    if (!name.empty() && name[0] == '.') {
      if (it->is_directory(ec) && !it->is_symlink(ec)) it.disable_recursion_pending();
      continue;
    }
    // symlink_status: a link is never followed, whatever it points to.
    if (it->symlink_status(ec).type() != fs::file_type::regular) continue;
    if (is_cdm_file_name(name)) out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace apsis::compute
