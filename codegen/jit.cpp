#include <stride/codegen/jit.hpp>

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <exception>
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

// The first processor's description in /proc/cpuinfo (model, vendor, instruction-set flags or
// features: what -march=native reads), without the lines that change while it runs (clock
// rates); empty where there is no such file.
std::string cpu_identity() {
  std::ifstream in("/proc/cpuinfo");
  std::string identity;
  for (std::string line; std::getline(in, line) && !line.empty();) {
    std::string lower = line;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower.find("mhz") == std::string::npos && lower.find("bogomips") == std::string::npos) identity += line + '\n';
  }
  return identity;
}

// Removes the files of a compile (sources, objects, the unfinished library) when it goes out
// of scope, on every path; after the library is in place only its intermediates.
struct CompileFiles {
  std::vector<fs::path> paths;
  ~CompileFiles() {
    std::error_code ec;
    for (const fs::path& p : paths) fs::remove(p, ec);
  }
};

// Translation units of a JIT compile: the parts of long bodies spread over this many units
// besides the main one, for every machine alike (the cache key does not depend on the core count).
constexpr int kJitUnits = 8;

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
  emit.units = kJitUnits;
  const CSource code = emit_c(functions, prefix, "jit", emit);
  const std::string flags_text = options.flags + (options.native ? " -march=native" : "");
  static const std::string this_cpu = cpu_identity();  // read once per process
  std::string all_code = code.source;
  for (const std::string& unit : code.units) all_code += '\n' + unit;
  const std::string key =
      hex_hash(all_code + '\n' + compiler + ' ' + flags_text + (options.native ? '\n' + this_cpu : ""));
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
    CompileFiles files;
    const fs::path temporary = dir / (unique + ".so.tmp");
    files.paths.push_back(temporary);
    // The translation units: the main source, then the parts of long bodies.
    std::vector<const std::string*> texts{&code.source};
    for (const std::string& unit : code.units) texts.push_back(&unit);
    std::vector<fs::path> sources, objects;
    for (std::size_t u = 0; u < texts.size(); ++u) {
      sources.push_back(dir / (unique + "_" + std::to_string(u) + ".c"));
      objects.push_back(dir / (unique + "_" + std::to_string(u) + ".o"));
      files.paths.push_back(sources.back());
      files.paths.push_back(objects.back());
      std::ofstream out(sources.back());
      out << *texts[u];
      if (!out) throw std::runtime_error("codegen JIT: cannot write " + sources.back().string());
    }
    std::vector<std::string> flag_words;
    std::istringstream flag_stream(flags_text);
    for (std::string flag; flag_stream >> flag;) flag_words.push_back(flag);
    const auto with_flags = [&](std::vector<std::string> argv) {
      argv.insert(argv.end(), {"-std=c99", "-fPIC"});
      argv.insert(argv.end(), flag_words.begin(), flag_words.end());
      return argv;
    };
    // One source: compiled and linked by one command; several: compiled in parallel, then linked
    // (with the same flags: -m32, -fsanitize=… concern the link too).
    std::vector<std::vector<std::string>> compiles;
    std::vector<std::string> link;
    if (texts.size() == 1) {
      compiles.push_back(with_flags(command));
      compiles.back().insert(compiles.back().end(), {"-shared", "-o", temporary.string(), sources[0].string(), "-lm"});
    } else {
      for (std::size_t u = 0; u < texts.size(); ++u) {
        compiles.push_back(with_flags(command));
        compiles.back().insert(compiles.back().end(), {"-c", "-o", objects[u].string(), sources[u].string()});
      }
      link = with_flags(command);
      link.insert(link.end(), {"-shared", "-o", temporary.string()});
      for (const fs::path& o : objects) link.push_back(o.string());
      link.push_back("-lm");
    }
    const std::size_t concurrent = std::min<std::size_t>(
        compiles.size(), options.parallel > 0 ? static_cast<std::size_t>(options.parallel)
                                              : std::max(1u, std::thread::hardware_concurrency()));
    long lines = 0;
    for (const std::string* text : texts) lines += std::count(text->begin(), text->end(), '\n');
    say("stride: JIT: compiling " + describe_functions(functions) + "; " + std::to_string(lines) + " lines of C" +
        (texts.size() > 1 ? " in " + std::to_string(texts.size()) + " units, " + std::to_string(concurrent) + " at once"
                          : "") +
        ") with " + compiler + " " + flags_text + " into " + dir.string() + " (cached for later runs)");
    const auto start = std::chrono::steady_clock::now();
    // Up to `concurrent` compilers at once, each thread taking the next unit; a thread's
    // exception is kept for after the join.
    std::vector<platform::ProcessResult> compiled(compiles.size());
    std::vector<std::exception_ptr> errors(compiles.size());
    {
      std::atomic<std::size_t> next{0};
      const auto work = [&] {
        for (std::size_t u; (u = next++) < compiles.size();) try {
            compiled[u] = platform::run_process(compiles[u]);
          } catch (...) {
            errors[u] = std::current_exception();
          }
      };
      std::vector<std::jthread> threads;  // joined when the block ends, also if a thread cannot start
      for (std::size_t t = 1; t < concurrent; ++t) threads.emplace_back(work);
      work();
    }
    const auto check = [&](const char* what, const std::vector<std::string>& argv, const platform::ProcessResult& r,
                           const std::exception_ptr& error) {
      if (error) try {
          std::rethrow_exception(error);
        } catch (const std::runtime_error& e) {
          throw std::runtime_error(std::string("codegen JIT: ") + what + " failed: " + e.what() +
                                   " (set STRIDE_JIT_CC to a C compiler)");
        }
      if (r.succeeded()) return;
      const std::string how = r.signal ? "killed by signal " + std::to_string(r.signal) : "exit " + std::to_string(r.exit_status);
      throw std::runtime_error(std::string("codegen JIT: ") + what + " failed (" + how + "): " +
                               platform::command_line(argv) + "\n" + r.output);
    };
    for (std::size_t u = 0; u < compiles.size(); ++u) check("compilation", compiles[u], compiled[u], errors[u]);
    if (!link.empty()) {
      platform::ProcessResult linked;
      std::exception_ptr error;
      try {
        linked = platform::run_process(link);
      } catch (...) {
        error = std::current_exception();
      }
      check("linking", link, linked, error);
    }
    result.compile_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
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
