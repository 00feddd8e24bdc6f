#include <stride/solvers/ipopt/ipopt_options_file.hpp>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace stride::solvers {

namespace {

std::string at(const std::string& source, const YAML::Mark& mark) {
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": ";
}

// A plain scalar that is an integer literal → int, a number → double, else a string; a quoted
// scalar is always a string.
void set_from_scalar(IpoptOptions& options, const std::string& name, const YAML::Node& value,
                     const std::string& where) {
  const std::string& text = value.Scalar();
  if (value.Tag() != "!") {  // plain (unquoted)
    errno = 0;
    char* end = nullptr;
    const long integer = std::strtol(text.c_str(), &end, 10);
    if (!text.empty() && *end == '\0') {
      if (errno == ERANGE || integer < std::numeric_limits<int>::min() || integer > std::numeric_limits<int>::max())
        throw std::invalid_argument(where + name + ": " + text + " is out of the range of an integer option");
      options.set(name, static_cast<int>(integer));
      return;
    }
    const double real = std::strtod(text.c_str(), &end);
    if (!text.empty() && *end == '\0') {
      options.set(name, real);
      return;
    }
  }
  options.set(name, text);
}

}  // namespace

void parse_ipopt_options(std::string_view yaml, const std::string& source, IpoptOptions& options) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::ParserException& e) {
    throw std::invalid_argument(at(source, e.mark) + "cannot parse the Ipopt options: " + e.msg);
  }
  if (root.IsNull()) return;  // an empty file: no options
  if (!root.IsMap())
    throw std::invalid_argument(at(source, root.Mark()) +
                                "Ipopt options must be a mapping of NAME: VALUE, e.g. 'tol: 1e-10'");
  std::set<std::string> seen;
  for (const auto& entry : root) {
    const std::string where = at(source, entry.first.Mark());
    if (!entry.first.IsScalar()) throw std::invalid_argument(where + "an option name must be a plain name");
    const std::string name = entry.first.Scalar();
    if (!seen.insert(name).second) throw std::invalid_argument(where + name + ": given twice");
    const YAML::Node& value = entry.second;
    if (value.IsNull()) throw std::invalid_argument(where + name + ": has no value");
    if (!value.IsScalar())
      throw std::invalid_argument(where + name + ": needs a single value (a number or a word), not a list or mapping");
    set_from_scalar(options, name, value, where);
  }
}

void read_ipopt_options(const std::filesystem::path& file, IpoptOptions& options) {
  std::error_code error;
  if (!std::filesystem::exists(file, error))
    throw std::invalid_argument(file.string() + ": cannot read the Ipopt options: no such file");
  if (std::filesystem::is_directory(file, error))
    throw std::invalid_argument(file.string() + ": cannot read the Ipopt options: it is a directory");
  std::ifstream in(file);
  if (!in.is_open()) throw std::invalid_argument(file.string() + ": cannot open the Ipopt options file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(file.string() + ": cannot read the Ipopt options file");
  parse_ipopt_options(text.str(), file.string(), options);
}

}  // namespace stride::solvers
