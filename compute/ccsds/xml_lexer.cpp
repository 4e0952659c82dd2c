// XML lexer for CDMs (CCSDS 508.0-B-1 annex / NDM XML schema): <cdm> <header> <body>
// <relativeMetadataData> <segment> <metadata> <data> ..., units as attributes. pugixml never
// expands DTD entities (it skips the DOCTYPE), so entity-expansion bombs cannot grow memory.
#include <algorithm>
#include <cstring>
#include <pugixml.hpp>

#include "compute/ccsds/cdm_fields.h"
#include "compute/core/input_error.h"

namespace apsis::compute::cdm_detail {
namespace {

std::string_view local_name(const char* name) {
  std::string_view n(name);
  const size_t colon = n.find(':');
  return colon == std::string_view::npos ? n : n.substr(colon + 1);
}

std::string trim(std::string_view s) {
  while (!s.empty() && std::strchr(" \t\r\n", s.front())) s.remove_prefix(1);
  while (!s.empty() && std::strchr(" \t\r\n", s.back())) s.remove_suffix(1);
  return std::string(s);
}

struct Walker {
  const std::string& file;
  std::vector<size_t> line_starts;  // byte offset of each line start
  Fields out;
  int segments = 0;

  int line_of(ptrdiff_t offset) const {
    if (offset < 0) return 0;
    auto it = std::upper_bound(line_starts.begin(), line_starts.end(), static_cast<size_t>(offset));
    return static_cast<int>(it - line_starts.begin());
  }

  static bool has_element_children(const pugi::xml_node& n) {
    for (auto c : n.children()) {
      if (c.type() == pugi::node_element) return true;
    }
    return false;
  }

  void walk(const pugi::xml_node& node, Section section, int depth) {
    if (depth > 16) {
      throw InputError(file, line_of(node.offset_debug()), std::string(local_name(node.name())),
                       "XML nested too deeply for a CDM");
    }
    for (auto child : node.children()) {
      if (child.type() != pugi::node_element) continue;
      const std::string_view name = local_name(child.name());
      const int line = line_of(child.offset_debug());
      Section s = section;
      if (name == "header") {
        s = Section::header;
      } else if (name == "relativeMetadataData") {
        s = Section::relative;
      } else if (name == "segment") {
        ++segments;
        if (segments > 2) throw InputError(file, line, "segment", "a CDM has two segments");
        s = segments == 1 ? Section::object1 : Section::object2;
      }
      if (s != section || name == "segment") {
        if (out.section_line[static_cast<int>(s)] == 0)
          out.section_line[static_cast<int>(s)] = line;
      }
      if (has_element_children(child)) {
        walk(child, s, depth + 1);
        continue;
      }
      if (name == "COMMENT") {
        out.comments[static_cast<int>(s)].push_back({trim(child.text().get()), line});
        continue;
      }
      const pugi::xml_attribute nil = child.attribute("nil");
      if (nil && (std::strcmp(nil.value(), "true") == 0)) continue;  // xsi:nil: absent
      Field f;
      f.key = std::string(name);
      f.value = trim(child.text().get());
      f.line = line;
      if (const pugi::xml_attribute u = child.attribute("units")) f.unit = trim(u.value());
      if (f.key == "OBJECT" && s == Section::object1 && segments == 1) {
        out.section_line[2] = line;
      }
      out.fields[static_cast<int>(s)].push_back(std::move(f));
    }
  }
};

}  // namespace

Fields lex_xml(std::string_view text, const std::string& file) {
  Walker w{file, {0}, {}, 0};
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') w.line_starts.push_back(i + 1);
  }
  pugi::xml_document doc;
  // parse_default minus parse_escapes? No: predefined and numeric escapes are wanted; DOCTYPE
  // is skipped (parse_doctype is not set), so no entity declarations are ever processed.
  const pugi::xml_parse_result res =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!res) {
    throw InputError(file, w.line_of(res.offset), "XML",
                     std::string("malformed XML: ") + res.description());
  }
  const pugi::xml_node root = doc.document_element();
  if (local_name(root.name()) != "cdm") {
    throw InputError(file, w.line_of(root.offset_debug()), std::string(local_name(root.name())),
                     "not a CDM: the XML root element must be <cdm>");
  }
  const int root_line = w.line_of(root.offset_debug());
  // The version is an attribute of the root: <cdm id="CCSDS_CDM_VERS" version="1.0">.
  Field vers{"CCSDS_CDM_VERS", trim(root.attribute("version").value()), std::nullopt, root_line};
  if (vers.value.empty()) {
    throw InputError(file, root_line, "CCSDS_CDM_VERS",
                     "missing: the <cdm> element needs a version attribute");
  }
  w.out.fields[0].push_back(vers);
  w.out.section_line[0] = root_line;
  w.walk(root, Section::header, 0);
  return std::move(w.out);
}

}  // namespace apsis::compute::cdm_detail
