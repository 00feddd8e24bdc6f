#pragma once
// The interpreter: a Function flattened into straight-line instructions over one register
// file (the work array). Registers hold, in order: the inputs (copied in), the constants,
// then temporaries, which are reused once their last reader has run. The C emitter prints
// the same instructions, so interpreted and generated results agree to the last bit.
#include <cstdint>
#include <vector>

#include <stride/codegen/function.hpp>

namespace stride::codegen {

struct Instruction {
  Op op;
  std::int32_t dst, a, b, c;  // registers
};

class Tape {
 public:
  explicit Tape(const Function& f);

  /// Calling convention shared with generated code: arg[i] points at input i (dense, all
  /// required), res[j] at the nonzeros of output j (may be null: output skipped), w at
  /// work_size() doubles.
  void eval(const double* const* arg, double* const* res, double* w) const;

  int work_size() const { return work_size_; }
  int n_in() const { return static_cast<int>(input_offset_.size()); }
  int n_out() const { return static_cast<int>(output_registers_.size()); }
  const std::vector<Sparsity>& output_sparsity() const { return output_sparsity_; }
  const std::vector<int>& input_sizes() const { return input_size_; }

  // For the C emitter.
  const std::vector<Instruction>& instructions() const { return code_; }
  const std::vector<double>& constants() const { return constants_; }
  int constant_offset() const { return constant_offset_; }
  int temporary_offset() const { return temporary_offset_; }
  const std::vector<int>& input_offsets() const { return input_offset_; }
  const std::vector<std::vector<std::int32_t>>& output_registers() const { return output_registers_; }

 private:
  std::vector<Instruction> code_;
  std::vector<double> constants_;
  std::vector<int> input_offset_, input_size_;
  std::vector<std::vector<std::int32_t>> output_registers_;
  std::vector<Sparsity> output_sparsity_;
  int constant_offset_ = 0, temporary_offset_ = 0, work_size_ = 0;
};

}  // namespace stride::codegen
