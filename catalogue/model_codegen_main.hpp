#pragma once
// The main of the generator stride_add_model_codegen builds (cmake/strideCodegen.cmake):
//   GENERATOR OUT_DIR   writes OUT_DIR/STEM.c and OUT_DIR/STEM.h for model type M.
#include <exception>
#include <iostream>

#include <stride/catalogue/registry.hpp>

namespace stride::catalogue {

template <class M>
int model_codegen_main(int argc, char** argv, const char* stem) {
  if (argc != 2) {
    std::cerr << "usage: " << (argc > 0 ? argv[0] : "generator") << " OUT_DIR  (writes " << stem << ".c and " << stem
              << ".h for " << M::name << ")\n";
    return 2;
  }
  try {
    write_model_code<M>(argv[1], stem);
  } catch (const std::exception& e) {
    std::cerr << "stride_add_model_codegen (" << stem << ", model " << M::name << "): " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace stride::catalogue
