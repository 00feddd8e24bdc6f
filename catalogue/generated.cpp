#include <stride/catalogue/generated.hpp>

#include <stdexcept>

extern "C" {
extern const stride_function_symbols stride_generated_functions[];
extern const int stride_generated_function_count;
}

namespace stride::catalogue {

codegen::CompiledFunction generated_function(std::string_view model, std::string_view function) {
  const std::string key = std::string(model) + "/" + std::string(function);
  for (int i = 0; i < stride_generated_function_count; ++i)
    if (key == stride_generated_functions[i].name) return codegen::CompiledFunction(stride_generated_functions[i]);
  throw std::invalid_argument("no generated function " + key);
}

std::vector<std::string> generated_function_names() {
  std::vector<std::string> names;
  for (int i = 0; i < stride_generated_function_count; ++i) names.emplace_back(stride_generated_functions[i].name);
  return names;
}

}  // namespace stride::catalogue
