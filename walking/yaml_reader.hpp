#pragma once
// Strict reading of the YAML files of scenarios/: every error is a ScenarioError whose message
// starts with "FILE:LINE:COLUMN: KEY: " (the key a dotted path such as "references[2].vx"), and
// unknown or repeated keys, wrong types, quoted numbers and non-finite values are errors. Used by
// the loaders of walking/ (chapter 2) and walking3d/ (chapter 4); include only from .cpp files
// that link yaml-cpp.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <stride/walking/scenario_error.hpp>

namespace stride::walking::yaml {

inline std::string str(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// Where the keys of a scenario were written: "FILE:LINE:COLUMN: " prefixes for the errors and
/// warnings of a scenario read from a file; no prefix at all for one built in code.
class KeyLocations {
 public:
  KeyLocations() = default;
  explicit KeyLocations(std::filesystem::path file) : file_(std::move(file)) {}

  void record(const std::string& key, const YAML::Mark& mark) {
    if (!mark.is_null()) marks_[key] = mark;
  }

  /// The position of `key`, else of its closest recorded parent ("references[2].vx" →
  /// "references[2]" → "references" → the document), else of the file alone.
  std::string prefix(std::string key) const {
    if (file_.empty()) return "";
    for (;;) {
      if (const auto it = marks_.find(key); it != marks_.end()) {
        return file_.string() + ":" + std::to_string(it->second.line + 1) + ":" +
               std::to_string(it->second.column + 1) + ": ";
      }
      if (key.empty()) return file_.string() + ": ";
      const auto cut = key.find_last_of(".[");
      key = cut == std::string::npos ? std::string() : key.substr(0, cut);
    }
  }

  /// The key of item i of `list` (e.g. "references") as the file numbers it, `.field` appended
  /// unless empty. An item the loader inserted before the file's own ones (an implicit default)
  /// is counted by index_offset(list), which shifts the numbering back.
  std::string item_key(const std::string& list, std::size_t i, std::string_view field) const {
    const auto it = index_offsets_.find(list);
    const long offset = it == index_offsets_.end() ? 0 : it->second;
    const long in_file = static_cast<long>(i) - offset;
    std::string key = list + "[" + std::to_string(std::max(in_file, 0L)) + "]";
    if (!field.empty()) key += "." + std::string(field);
    return key;
  }
  void set_index_offset(const std::string& list, long offset) { index_offsets_[list] = offset; }

 private:
  std::filesystem::path file_;
  std::map<std::string, YAML::Mark> marks_;
  std::map<std::string, long> index_offsets_;
};

[[noreturn]] inline void fail(const KeyLocations& at, const std::string& key, const std::string& what) {
  // The file's top level has no key: "FILE:1:1: what".
  throw ScenarioError(at.prefix(key) + (key.empty() ? what : key + ": " + what));
}

/// The scenario name names the default output folder results/<name>: it must stay inside it.
inline void check_plain_name(const KeyLocations& at, const std::string& name) {
  if (name.empty()) fail(at, "name", "must not be empty");
  if (name.find('/') != std::string::npos || name == "." || name == "..")
    fail(at, "name", "'" + name + "' must be a plain name without '/' (it names the default output folder results/<name>)");
}

// ---- value rules ----

inline void check_finite(const KeyLocations& at, const std::string& key, double value) {
  if (!std::isfinite(value)) fail(at, key, "must be a finite number, not " + str(value));
}

inline void check_positive(const KeyLocations& at, const std::string& key, double value) {
  check_finite(at, key, value);
  if (value <= 0) fail(at, key, "must be positive, not " + str(value));
}

/// A value and its default, for check_pendulum_time_constant.
struct Scaled {
  std::string key;
  double value, default_value;
  double log_distance() const { return std::abs(std::log(value / default_value)); }
};

/// The pendulum's time constant √(l/g) against the sample time T: within [T/100, 100 T] the
/// controller samples its dynamics; beyond, the unstable mode grows by e^100 per sample or is
/// invisible over any horizon, and the QPs lose their conditioning (issue 14: com_height 1e12
/// made 175 of 200 samples infeasible, gravity 1e-300 fixed every control). Names the one of
/// the three keys farthest from its default (log scale). Call after all are checked positive.
inline void check_pendulum_time_constant(const KeyLocations& at, const Scaled& length, const Scaled& gravity,
                                         const Scaled& sample_time) {
  const double time_constant = std::sqrt(length.value / gravity.value), T = sample_time.value;
  if (time_constant >= T / 100 && time_constant <= 100 * T) return;
  const Scaled* culprit = &length;
  for (const Scaled* s : {&gravity, &sample_time})
    if (s->log_distance() > culprit->log_distance()) culprit = s;
  fail(at, culprit->key,
       "the pendulum's time constant sqrt(" + length.key + " / " + gravity.key + ") = sqrt(" + str(length.value) +
           " / " + str(gravity.value) + ") = " + str(time_constant) + " s must lie within [T/100, 100 T] for " +
           sample_time.key + " T = " + str(T) + " s: beyond, the MPC cannot sample its dynamics");
}

inline void check_non_negative(const KeyLocations& at, const std::string& key, double value) {
  check_finite(at, key, value);
  if (value < 0) fail(at, key, "must not be negative, not " + str(value));
}

// ---- reading YAML ----


inline std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar: {
      // Text as written; a binary file's bytes are not echoed to the terminal.
      const std::string& text = node.Scalar();
      const bool binary = std::any_of(text.begin(), text.end(), [](char c) {
        const auto byte = static_cast<unsigned char>(c);
        return (byte < 0x20 && c != '\t' && c != '\n') || byte == 0x7f;
      });
      if (binary) return "binary data (" + std::to_string(text.size()) + " bytes, not text)";
      return "'" + (text.size() > 200 ? text.substr(0, 200) + "…" : text) + "'";
    }
    default:
      return "nothing";
  }
}

using FieldReader = std::function<void(const YAML::Node& value, const std::string& key)>;
using Fields = std::vector<std::pair<std::string_view, FieldReader>>;

/// Reads the nodes of one file strictly: every error names the file, the position and the key.
class Reader {
 public:
  explicit Reader(KeyLocations& at) : at_(at) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    yaml::fail(at_, key, what);
  }

  /// Reads the map `node` at `key` entry by entry; unknown and repeated keys are errors. A
  /// missing section (null) reads as an empty one.
  void map(const YAML::Node& node, const std::string& key, const Fields& fields) {
    if (node.IsNull()) return;
    if (!node.IsMap()) fail(key, "expected a map, got " + describe(node));
    std::vector<std::string> seen;
    for (auto entry = node.begin(); entry != node.end(); ++entry) {
      // Copies: the iterator's pair is a temporary (references to it dangle).
      const YAML::Node name_node = entry->first;
      const YAML::Node value = entry->second;
      const std::string name = name_node.IsScalar() ? name_node.Scalar() : describe(name_node);
      const std::string path = key.empty() ? name : key + "." + name;
      at_.record(path, name_node.Mark());
      const auto field = std::find_if(fields.begin(), fields.end(),
                                      [&](const auto& f) { return f.first == name; });
      if (field == fields.end()) {
        std::string expected;
        for (const auto& f : fields)
          expected += (expected.empty() ? "" : ", ") + std::string(f.first);
        fail(path, "unknown key '" + name + "' (expected one of: " + expected + ")");
      }
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
        fail(path, "the key '" + name + "' is given twice");
      }
      seen.push_back(name);
      // A null value's mark is where the next token starts; keep the key's position for it.
      if (!value.IsNull()) at_.record(path, value.Mark());
      field->second(value, path);
    }
  }

  /// Calls `read_item(item, "key[i]")` for each entry of the list `node`; null reads as empty.
  void list(const YAML::Node& node, const std::string& key,
            const std::function<void(const YAML::Node&, const std::string&)>& read_item) {
    if (node.IsNull()) return;
    if (!node.IsSequence()) fail(key, "expected a list, got " + describe(node));
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string path = key + "[" + std::to_string(i) + "]";
      at_.record(path, node[i].Mark());
      read_item(node[i], path);
    }
  }

  double number(const YAML::Node& node, const std::string& key) const {
    locate(node, key);
    const std::string what = "expected a number, got ";
    if (!node.IsScalar()) fail(key, what + describe(node));
    // Quoted scalars (tag "!") are strings, even "0.3".
    if (node.Tag() != "?") fail(key, what + "the string \"" + node.Scalar() + "\"");
    double value = 0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, what + describe(node));
    }
    if (!std::isfinite(value)) fail(key, "must be a finite number, not " + node.Scalar());
    return value;
  }

  int integer(const YAML::Node& node, const std::string& key) const {
    const std::string what = "expected a whole number, got ";
    if (!node.IsScalar()) fail(key, what + describe(node));
    if (node.Tag() != "?") fail(key, what + "the string \"" + node.Scalar() + "\"");
    // Decimal digits only: YAML readers disagree on 010 (8 in YAML 1.1, 10 in 1.2), 0x10, 1e3.
    const std::string& text = node.Scalar();
    const std::size_t first_digit = !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
    const char* begin = text.data() + first_digit;
    const char* end = text.data() + text.size();
    int value = 0;
    const auto [stop, error] = std::from_chars(begin, end, value, 10);
    if (begin == end || stop != end || (error != std::errc() && error != std::errc::result_out_of_range))
      fail(key, what + describe(node));
    if (error == std::errc::result_out_of_range) fail(key, text + " is out of the range of a whole number");
    if (end - begin > 1 && *begin == '0')
      fail(key, text + " has a leading zero: write it without (YAML readers disagree on whether 010 is 8 or 10)");
    return text[0] == '-' ? -value : value;
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    const std::string what = "expected true or false, got ";
    if (!node.IsScalar() || node.Tag() != "?") fail(key, what + describe(node));
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, what + describe(node));
    }
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a text, got " + describe(node));
    return node.Scalar();
  }

  /// One of `choices`; returns its index.
  std::size_t choice(const YAML::Node& node, const std::string& key,
                     std::initializer_list<std::string_view> choices) const {
    std::string listed;
    for (const auto c : choices) listed += (listed.empty() ? "" : " or ") + std::string(c);
    if (node.IsScalar()) {
      const auto it = std::find(choices.begin(), choices.end(), node.Scalar());
      if (it != choices.end()) return static_cast<std::size_t>(it - choices.begin());
    }
    fail(key, "expected " + listed + ", got " + describe(node));
  }

  FieldReader into(double& target) {
    return [this, &target](const YAML::Node& v, const std::string& k) { target = number(v, k); };
  }
  FieldReader into(int& target) {
    return [this, &target](const YAML::Node& v, const std::string& k) { target = integer(v, k); };
  }
  FieldReader into(bool& target) {
    return [this, &target](const YAML::Node& v, const std::string& k) { target = boolean(v, k); };
  }

 private:
  /// Points `key` at `node` itself (list items and point coordinates have no key of their own).
  void locate(const YAML::Node& node, const std::string& key) const {
    if (node.IsDefined() && !node.IsNull()) at_.record(key, node.Mark());
  }

  KeyLocations& at_;
};

/// The text of a scenario file; a missing file, a directory or a read error is a ScenarioError.
inline std::string read_text(const std::filesystem::path& file) {
  std::error_code error;
  const auto status = std::filesystem::status(file, error);
  if (!std::filesystem::exists(status)) {
    throw ScenarioError(file.string() + ": cannot read the scenario file: no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw ScenarioError(file.string() + ": cannot read the scenario file: it is a directory");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in.is_open()) throw ScenarioError(file.string() + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(file.string() + ": cannot read the scenario file");
  return text.str();
}

/// The document of `file`; a syntax error names the line and column.
inline YAML::Node load_document(const std::filesystem::path& file) {
  const std::string text = read_text(file);
  try {
    // Every document is parsed (a broken later one is an error too); a scenario is one.
    const std::vector<YAML::Node> documents = YAML::LoadAll(text);
    if (documents.size() > 1) {
      const YAML::Mark mark = documents[1].Mark();
      throw ScenarioError(file.string() + (mark.is_null() ? std::string() : ":" + std::to_string(mark.line + 1)) +
                          ": a second YAML document (after '---'): a scenario file holds exactly one");
    }
    return documents.empty() ? YAML::Node() : documents.front();
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file.string() + ": cannot parse the scenario file: " + e.what());
  }
}

}  // namespace stride::walking::yaml
