#pragma once
// One field of a CSV row, for the tool's CSV outputs (qp_results.csv, tuning.csv).
#include <string>

namespace stride::apps {

// A CSV field (RFC 4180): quoted, with quotes doubled, when it holds a comma, quote or line break.
inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

}  // namespace stride::apps
