#pragma once
// The shipped models' functions as generated C, compiled into the build (stride_generated).
#include <string>
#include <string_view>
#include <vector>

#include <stride/codegen/compiled_function.hpp>

namespace stride::catalogue {

/// The generated function `function` of shipped model `model`; throws std::invalid_argument
/// naming both if there is none.
codegen::CompiledFunction generated_function(std::string_view model, std::string_view function);

/// "model/function" for every generated function.
std::vector<std::string> generated_function_names();

}  // namespace stride::catalogue
