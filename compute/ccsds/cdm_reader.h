// compute/ccsds/cdm_reader.h: read a CCSDS 508.0-B-1 CDM in KVN or XML (told apart by content).
#pragma once
#include <string>
#include <string_view>

#include "compute/ccsds/cdm.h"

namespace apsis::compute {

struct CdmReadOptions {
  // Real files carry units of the wrong dimension on keys apsis recomputes from the states
  // (CARA's original Alfano and Omitron CDMs write RELATIVE_VELOCITY_* in [m]). By default that
  // is an error, as the standard and Orekit have it; when lenient, such a value is dropped with
  // a warning. Mandatory keys (states, covariance, TCA, MISS_DISTANCE) are never lenient.
  bool lenient_units = false;
};

// Largest CDM file apsis reads [bytes]; a CDM is a few kilobytes.
inline constexpr size_t kMaxCdmBytes = 16u << 20;
// Longest KVN line apsis reads [characters]; the standard allows 254.
inline constexpr size_t kMaxKvnLine = 65536;

// Reads and checks a CDM file. Throws apsis::InputError "FILE:LINE: KEYWORD: what is wrong".
Cdm read_cdm_file(const std::string& path, const CdmReadOptions& options = {});

// Parses CDM text; `name` is used in messages.
Cdm parse_cdm(std::string_view text, const std::string& name, const CdmReadOptions& options = {});

}  // namespace apsis::compute
