// compute/core/toml_fields.h: reading the fields of a TOML input file (toml++) so that every
// mistake is an InputError "FILE:LINE: KEY: message", shared by the study readers (CASI, MAV).
#pragma once
#include <toml++/toml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace apsis::compute::toml_fields {

// 1-based line of a node in its file.
int line_of(const toml::node& n);

// The node's value, or an InputError naming src, the node's line and key.
double number(const toml::node& n, const std::string& src, const std::string& key);
int64_t integer(const toml::node& n, const std::string& src, const std::string& key, int64_t lo,
                int64_t hi);
// A bool: `require_nominal = 0` or "false" in quotes is a mistake to report, not a true.
bool boolean(const toml::node& n, const std::string& src, const std::string& key);
std::string text(const toml::node& n, const std::string& src, const std::string& key);

// Every key of t is one of `known`, else an InputError naming prefix + the key.
void only_fields(const toml::table& t, const std::vector<std::string>& known,
                 const std::string& src, const std::string& prefix);

}  // namespace apsis::compute::toml_fields
