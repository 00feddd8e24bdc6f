#pragma once
// The C99 emitter: a self-contained source file (it includes only <math.h>; with
// CEmitOptions::units, it and its extra units together) with, for each
// function NAME, `void NAME(const double* const* arg, double* const* res, double* w)` and
// NAME_n_in, NAME_n_out, NAME_work_size, NAME_sparsity_in, NAME_sparsity_out (see c_abi.h).
#include <string>
#include <vector>

#include <stride/codegen/function.hpp>

namespace stride::codegen {

struct CSource {
  std::string source;  // the .c file
  std::string header;  // declarations, C and C++ (extern "C")
  /// With CEmitOptions::units > 1: more translation units holding the parts of long bodies,
  /// which `source` calls; compiled apart (in parallel) and linked with it.
  std::vector<std::string> units;
};

struct CEmitOptions {
  /// If set, the files also define `const stride_function_symbols TABLE[]` and
  /// `const int TABLE_count` (c_abi.h) listing every function, for compiled_functions(); the
  /// source then includes <stride/codegen/c_abi.h>, else only <math.h>.
  std::string table_symbol;
  /// Prepended to each function's name in the table (e.g. "cart_pole/").
  std::string table_prefix;
  /// The parts a long body is split into (4000 statements each) go to up to this many more
  /// translation units (CSource::units), balanced by size, so that a compiler can build
  /// them in parallel; 1: everything in `source`, the parts static.
  int units = 1;
};

/// `symbol_prefix` is prepended to each function's name (e.g. "stride_cart_pole_").
/// `file_stem` names the header guard and the comment at the top. The header documents each
/// function's arguments and outputs by name and size.
CSource emit_c(const std::vector<Function>& functions, const std::string& symbol_prefix,
               const std::string& file_stem, const CEmitOptions& options = {});

/// One row of a c_abi.h function table: {"NAME", SYMBOL, SYMBOL_work_size, SYMBOL_n_in, …}.
std::string c_table_entry(const std::string& name, const std::string& symbol);

/// A C literal that reads back to exactly `value` (INFINITY/NAN from math.h where needed).
std::string c_literal(double value);

}  // namespace stride::codegen

#include <filesystem>

namespace stride::codegen {

/// Writes DIR/STEM.c and DIR/STEM.h (creating DIR). Throws std::runtime_error naming the
/// path if it cannot be written; std::invalid_argument for code of several units (CSource::units).
void write_c_files(const CSource& code, const std::filesystem::path& dir, const std::string& file_stem);

}  // namespace stride::codegen
