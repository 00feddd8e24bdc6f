/* The C calling convention of every generated stride function (build-time and JIT):
 *   void NAME(const double* const* arg, double* const* res, double* w);
 * arg[i]: input i, dense; res[j]: the nonzeros of output j in compressed-column order, or
 * NULL to skip it, not overlapping any input (an output is stored as soon as it is computed);
 * w: NAME_work_size() doubles of scratch. Sparsity arrays are
 * {rows, cols, colptr[cols + 1], rowind[nnz]}. */
#ifndef STRIDE_CODEGEN_C_ABI_H
#define STRIDE_CODEGEN_C_ABI_H

typedef void (*stride_eval_fn)(const double* const* arg, double* const* res, double* w);

typedef struct stride_function_symbols {
  const char* name;
  stride_eval_fn eval;
  int (*work_size)(void);
  int (*n_in)(void);
  int (*n_out)(void);
  const int* (*sparsity_in)(int i);
  const int* (*sparsity_out)(int i);
} stride_function_symbols;

#endif
