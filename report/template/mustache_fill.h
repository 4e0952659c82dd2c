// report/template/mustache_fill.h: fill a Markdown template's Mustache fields from JSON.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace apsis::report {

// Renders `tmpl` (Mustache: {{field}}, {{#section}}...{{/section}}, {{^inverted}}) with `data`.
// {{field}} values are escaped for Markdown (so a name with '*' or '|' cannot break the layout);
// {{{field}}} inserts raw Markdown. Numbers print as JSON prints them; templates should use the
// preformatted strings the briefing provides. Throws apsis::InputError naming `name` when the
// template is malformed.
std::string fill_template(const std::string& tmpl, const nlohmann::json& data,
                          const std::string& name);

// Backslash-escapes the characters that Markdown would read as markup.
std::string escape_markdown(const std::string& text);

}  // namespace apsis::report
