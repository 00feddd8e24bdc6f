# stride_codegen: tracing scalar, expression graph, AD, interpreter, C emitter, JIT.
add_library(stride_codegen STATIC
  graph.cpp sym.cpp sparsity.cpp function.cpp derivatives.cpp tape.cpp c_emitter.cpp
  compiled_function.cpp jit.cpp)
target_include_directories(stride_codegen PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_codegen PUBLIC stride_platform ${CMAKE_DL_LIBS})
target_compile_definitions(stride_codegen PRIVATE STRIDE_C_COMPILER="${CMAKE_C_COMPILER}")
