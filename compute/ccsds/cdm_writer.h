// compute/ccsds/cdm_writer.h: write a CDM as CCSDS 508.0-B-1 KVN or XML. KVN is laid out like
// the standard's examples (keywords in a 32-column field, values, units in brackets); XML
// follows the NDM/XML schema's structure (header, body, relativeMetadataData with its
// relativeStateVector, two segments of metadata and data blocks), units as attributes.
#pragma once
#include <string>

#include "compute/ccsds/cdm.h"

namespace apsis::compute {

// The KVN text of a CDM. Values in CDM units (km, km/s, m, m**2, ...), 16 significant digits for
// states and covariances; absent optional values are left out. The hard-body radius, when
// hbr_comment_m is set, is written as CARA does: "COMMENT HBR = 20.0 [m]".
std::string cdm_to_kvn(const Cdm& cdm);

// The XML text of a CDM, the same values as cdm_to_kvn.
std::string cdm_to_xml(const Cdm& cdm);

// Writes KVN (or XML when `format` is Cdm::Format::xml) to `path` through a temporary file and
// a rename, so that a reader never sees half a file. Throws InputError when it cannot write.
void write_cdm_file(const std::string& path, const Cdm& cdm, Cdm::Format format = Cdm::Format::kvn);

}  // namespace apsis::compute
