#include <stride/codegen/jit.hpp>

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <stride/codegen/c_emitter.hpp>
#include <stride/platform/process.hpp>
#include <stride/platform/stopwatch.hpp>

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

// The CPU's model and instruction-set flags, as Linux reports them (empty elsewhere).
std::string cpu_identity() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model, flags;
  while (std::getline(in, line) && (model.empty() || flags.empty())) {
    if (model.empty() && line.starts_with("model name")) model = line;
    if (flags.empty() && line.starts_with("flags")) flags = line;
  }
  return model + '\n' + flags;
}

fs::path default_cache_dir() {
  if (const char* dir = std::getenv("STRIDE_JIT_CACHE"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "stride" / "jit";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "stride" / "jit";
  return fs::temp_directory_path() / "stride-jit";
}

// The compiler's leading words: a program and arguments separated by blanks (no shell quoting,
// "ccache gcc" is {"ccache", "gcc"}) from the options or $STRIDE_JIT_CC; else the configured
// compiler, one path.
std::vector<std::string> compiler_command(const std::string& configured) {
  std::string text = configured;
  if (text.empty())
    if (const char* cc = std::getenv("STRIDE_JIT_CC"); cc && *cc) text = cc;
  if (text.empty()) return {STRIDE_C_COMPILER};
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::mutex messages_mutex;
std::function<void(std::string_view)>& messages() {
  static std::function<void(std::string_view)> sink = [](std::string_view line) { std::cerr << line << std::endl; };
  return sink;
}

void say(const std::string& line) {
  const std::lock_guard<std::mutex> lock(messages_mutex);
  if (messages()) messages()(line);
}

std::string describe_functions(const std::vector<Function>& functions) {
  std::string names;
  for (std::size_t i = 0; i < functions.size() && i < 3; ++i) names += (i ? ", " : "") + functions[i].name();
  if (functions.size() > 3) names += ", …";
  return std::to_string(functions.size()) + (functions.size() == 1 ? " function (" : " functions (") + names;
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

  const platform::CompileScope compiling;  // emitting, compiling, loading: not solve time
  std::vector<std::string> command = compiler_command(options.compiler);
  if (command.empty()) throw std::runtime_error("codegen JIT: no C compiler given (STRIDE_JIT_CC is blank)");
  const std::string compiler = platform::command_line(command);
  const fs::path dir = options.cache_dir.empty() ? default_cache_dir() : options.cache_dir;
  const std::string prefix = "jit_";
  CEmitOptions emit;
  emit.units = options.parallel > 0 ? options.parallel : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const CSource code = emit_c(functions, prefix, "jit", emit);
  const std::string flags_text = options.flags + (options.native ? " -march=native" : "");
  std::string all_code = code.source;
  for (const std::string& unit : code.units) all_code += '\n' + unit;
  const std::string key =
      hex_hash(all_code + '\n' + compiler + ' ' + flags_text + (options.native ? '\n' + cpu_identity() : ""));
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
    const std::string unique = "stride_" + key + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    const fs::path temporary = dir / (unique + ".so.tmp");
    // The translation units: the main source, then the parts of long bodies.
    std::vector<fs::path> sources, objects;
    std::vector<const std::string*> texts{&code.source};
    for (const std::string& unit : code.units) texts.push_back(&unit);
    const auto remove_files = [&] {
      for (const auto* files : {&sources, &objects})
        for (const fs::path& f : *files) fs::remove(f, ec);
    };
    for (std::size_t u = 0; u < texts.size(); ++u) {
      sources.push_back(dir / (unique + "_" + std::to_string(u) + ".c"));
      objects.push_back(dir / (unique + "_" + std::to_string(u) + ".o"));
      std::ofstream out(sources.back());
      out << *texts[u];
      if (!out) {
        remove_files();
        throw std::runtime_error("codegen JIT: cannot write " + sources.back().string());
      }
    }
    std::vector<std::string> base = command;
    base.insert(base.end(), {"-std=c99", "-fPIC"});
    std::istringstream flag_words(flags_text);
    for (std::string flag; flag_words >> flag;) base.push_back(flag);
    // One source: compiled and linked in one command; several: compiled in parallel, then linked.
    std::vector<std::vector<std::string>> compiles;
    std::vector<std::string> link;
    if (texts.size() == 1) {
      compiles.push_back(base);
      compiles.back().insert(compiles.back().end(), {"-shared", "-o", temporary.string(), sources[0].string(), "-lm"});
    } else {
      for (std::size_t u = 0; u < texts.size(); ++u) {
        compiles.push_back(base);
        compiles.back().insert(compiles.back().end(), {"-c", "-o", objects[u].string(), sources[u].string()});
      }
      link = command;
      link.insert(link.end(), {"-shared", "-o", temporary.string()});
      for (const fs::path& o : objects) link.push_back(o.string());
      link.push_back("-lm");
    }
    long lines = 0;
    for (const std::string* text : texts) lines += std::count(text->begin(), text->end(), '\n');
    say("stride: JIT: compiling " + describe_functions(functions) + "; " + std::to_string(lines) + " lines of C" +
        (texts.size() > 1 ? " in " + std::to_string(texts.size()) + " parallel units" : "") + ") with " + compiler +
        " " + flags_text + " into " + dir.string() + " (cached for later runs)");
    const auto start = std::chrono::steady_clock::now();
    std::vector<platform::ProcessResult> compiled(compiles.size());
    std::vector<std::string> errors(compiles.size());
    {
      std::vector<std::thread> threads;
      for (std::size_t u = 0; u < compiles.size(); ++u)
        threads.emplace_back([&, u] {
          try {
            compiled[u] = platform::run_process(compiles[u]);
          } catch (const std::runtime_error& e) {
            errors[u] = e.what();
          }
        });
      for (std::thread& t : threads) t.join();
    }
    const auto fail = [&](const std::vector<std::string>& argv, const platform::ProcessResult& r) {
      remove_files();
      fs::remove(temporary, ec);
      const std::string how = r.signal ? "killed by signal " + std::to_string(r.signal) : "exit " + std::to_string(r.exit_status);
      throw std::runtime_error("codegen JIT: compilation failed (" + how + "): " + platform::command_line(argv) + "\n" +
                               r.output);
    };
    for (std::size_t u = 0; u < compiles.size(); ++u) {
      if (!errors[u].empty()) {
        remove_files();
        throw std::runtime_error("codegen JIT: compilation failed: " + errors[u] + " (set STRIDE_JIT_CC to a C compiler)");
      }
      if (!compiled[u].succeeded()) fail(compiles[u], compiled[u]);
    }
    if (!link.empty()) {
      platform::ProcessResult linked;
      try {
        linked = platform::run_process(link);
      } catch (const std::runtime_error& e) {
        remove_files();
        throw std::runtime_error(std::string("codegen JIT: linking failed: ") + e.what());
      }
      if (!linked.succeeded()) fail(link, linked);
    }
    result.compile_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    remove_files();
    fs::rename(temporary, library);  // atomic: concurrent compilers of the same key agree
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", result.compile_ms / 1000);
    say("stride: JIT: compiled " + library.string() + " in " + seconds + " s");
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

void set_jit_messages(std::function<void(std::string_view line)> sink) {
  const std::lock_guard<std::mutex> lock(messages_mutex);
  messages() = std::move(sink);
}

}  // namespace stride::codegen
