#include "report/template/mustache_fill.h"

#include <kainjow/mustache.hpp>
#include <nlohmann/json.hpp>

#include "compute/core/input_error.h"

namespace apsis::report {

namespace {
namespace mst = kainjow::mustache;

mst::data to_data(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      mst::data d{mst::data::type::object};
      for (auto it = j.begin(); it != j.end(); ++it) d.set(it.key(), to_data(it.value()));
      return d;
    }
    case nlohmann::json::value_t::array: {
      mst::data d{mst::data::type::list};
      for (const auto& v : j) d.push_back(to_data(v));
      return d;
    }
    case nlohmann::json::value_t::boolean:
      return j.get<bool>() ? mst::data{mst::data::type::bool_true}
                           : mst::data{mst::data::type::bool_false};
    case nlohmann::json::value_t::string:
      return mst::data{j.get<std::string>()};
    case nlohmann::json::value_t::null:
      return mst::data{mst::data::type::bool_false};
    default:
      return mst::data{j.dump()};
  }
}
}  // namespace

std::string escape_markdown(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '\\':
      case '`':
      case '*':
      case '_':
      case '[':
      case ']':
      case '<':
      case '>':
      case '|':
      case '~':
      case '#':
      case '!':
      case '&':
        out += '\\';
        [[fallthrough]];
      default:
        out += c;
    }
  }
  return out;
}

std::string fill_template(const std::string& text, const nlohmann::json& data,
                          const std::string& name) {
  mst::mustache tmpl{text};
  if (!tmpl.is_valid()) throw InputError(name, 0, "", "template: " + tmpl.error_message());
  tmpl.set_custom_escape(escape_markdown);
  std::string out = tmpl.render(to_data(data));
  if (!tmpl.is_valid()) throw InputError(name, 0, "", "template: " + tmpl.error_message());
  return out;
}

}  // namespace apsis::report
