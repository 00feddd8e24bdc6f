#include "codegen/jit.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <stdexcept>
#include <sys/wait.h>

#include "codegen/c_emitter.hpp"

#ifndef STRIDE_C_COMPILER
#define STRIDE_C_COMPILER "cc"
#endif

namespace stride::codegen {

namespace fs = std::filesystem;

namespace {

std::string hex_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ull;
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

fs::path default_cache_dir() {
  if (const char* dir = std::getenv("STRIDE_JIT_CACHE"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "stride" / "jit";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "stride" / "jit";
  return fs::temp_directory_path() / "stride-jit";
}

std::string default_compiler() {
  if (const char* cc = std::getenv("STRIDE_JIT_CC"); cc && *cc) return cc;
  return STRIDE_C_COMPILER;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Runs a command, returning its exit status and combined output.
std::pair<int, std::string> run(const std::string& command) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("codegen JIT: cannot run: " + command);
  std::string output;
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

template <class T>
T symbol(void* handle, const std::string& name, const fs::path& library) {
  void* p = ::dlsym(handle, name.c_str());
  if (!p) throw std::runtime_error("codegen JIT: symbol " + name + " missing in " + library.string());
  return reinterpret_cast<T>(p);
}

}  // namespace

JitResult jit_compile(const std::vector<Function>& functions, const JitOptions& options) {
  std::set<std::string> names;
  for (const Function& f : functions)
    if (!names.insert(f.name()).second)
      throw std::invalid_argument("codegen JIT: two functions are named " + f.name());

  const std::string compiler = options.compiler.empty() ? default_compiler() : options.compiler;
  const fs::path dir = options.cache_dir.empty() ? default_cache_dir() : options.cache_dir;
  const std::string prefix = "jit_";
  const CSource code = emit_c(functions, prefix, "jit");
  const std::string key = hex_hash(code.source + '\n' + compiler + ' ' + options.flags);
  const fs::path library = dir / ("stride_" + key + ".so");

  JitResult result;
  result.library = library;
  result.from_cache = fs::exists(library);
  if (!result.from_cache) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || ::access(dir.c_str(), W_OK) != 0)
      throw std::runtime_error("codegen JIT: cache folder " + dir.string() +
                               " cannot be created or written (set STRIDE_JIT_CACHE)");
    static std::atomic<int> counter{0};
    const std::string unique = std::to_string(::getpid()) + "_" + std::to_string(counter++);
    const fs::path source = dir / ("stride_" + key + "_" + unique + ".c");
    const fs::path temporary = dir / ("stride_" + key + "_" + unique + ".so.tmp");
    {
      std::ofstream out(source);
      out << code.source;
      if (!out) throw std::runtime_error("codegen JIT: cannot write " + source.string());
    }
    const std::string command = compiler + " -std=c99 -fPIC -shared " + options.flags + " -o " +
                                shell_quote(temporary.string()) + " " + shell_quote(source.string()) + " -lm";
    const auto [status, output] = run(command);
    fs::remove(source, ec);
    if (status != 0) {
      fs::remove(temporary, ec);
      throw std::runtime_error("codegen JIT: compilation failed (exit " + std::to_string(status) +
                               "): " + command + "\n" + output);
    }
    fs::rename(temporary, library);  // atomic: concurrent compilers of the same key agree
  }

  void* handle = ::dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw std::runtime_error(std::string("codegen JIT: cannot load ") + library.string() + ": " + ::dlerror());
  std::shared_ptr<void> owner(handle, [](void* h) { ::dlclose(h); });
  for (const Function& f : functions) {
    const std::string s = prefix + f.name();
    stride_function_symbols symbols{
        f.name().c_str(),
        symbol<stride_eval_fn>(handle, s, library),
        symbol<int (*)(void)>(handle, s + "_work_size", library),
        symbol<int (*)(void)>(handle, s + "_n_in", library),
        symbol<int (*)(void)>(handle, s + "_n_out", library),
        symbol<const int* (*)(int)>(handle, s + "_sparsity_in", library),
        symbol<const int* (*)(int)>(handle, s + "_sparsity_out", library)};
    result.functions.emplace_back(symbols, owner);
  }
  return result;
}

}  // namespace stride::codegen
