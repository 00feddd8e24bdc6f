#include <stride/codegen/c_emitter.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <stride/codegen/tape.hpp>

namespace stride::codegen {

std::string c_literal(double value) {
  if (std::isnan(value)) return "NAN";
  if (std::isinf(value)) return value > 0 ? "INFINITY" : "(-INFINITY)";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) throw std::logic_error("codegen: cannot format a constant");
  std::string s(buffer, end);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return std::signbit(value) ? "(" + s + ")" : s;
}

std::string c_table_entry(const std::string& name, const std::string& s) {
  return "{\"" + name + "\", " + s + ", " + s + "_work_size, " + s + "_n_in, " + s + "_n_out, " + s + "_sparsity_in, " + s +
         "_sparsity_out}";
}

namespace {

// The linkage of parts in other translation units: the library's, not exported.
constexpr const char* kPartMacro =
    "#if defined(__GNUC__)\n#define STRIDE_PART __attribute__((visibility(\"hidden\")))\n#else\n"
    "#define STRIDE_PART\n#endif\n";

class FunctionWriter {
 public:
  FunctionWriter(const Function& f, std::string symbol) : f_(f), tape_(f), symbol_(std::move(symbol)) {
    // Temporaries live in C locals, which the compiler keeps in registers (no stores to w, no
    // aliasing of w with arg and res to rule out); only a value that one part writes and
    // another reads goes through w. Each output is stored right after the last write of its
    // register, where its value is final.
    const auto& code = tape_.instructions();
    statements_ = code.size();
    for (std::size_t i = 0; i < code.size(); ++i)
      if (code[i].op == Op::Return) statements_ = std::min(statements_, i);
    const std::size_t parts = std::max<std::size_t>(1, (statements_ + kStatementsPerPart - 1) / kStatementsPerPart);
    const auto temporaries = static_cast<std::size_t>(work_size());
    through_w_.assign(parts, std::vector<char>(temporaries, 0));
    used_.assign(parts, std::vector<char>(temporaries, 0));
    std::vector<std::size_t> written_in(temporaries, 0);  // the part of each register's last write
    std::vector<std::int64_t> last_write(temporaries, -1);
    const auto temporary = [&](std::int32_t r) { return r >= tape_.temporary_offset(); };
    const auto index = [&](std::int32_t r) { return static_cast<std::size_t>(r - tape_.temporary_offset()); };
    for (std::size_t i = 0; i < statements_; ++i) {
      const Instruction& in = code[i];
      const std::size_t part = i / kStatementsPerPart;
      const std::int32_t reads[3] = {in.a, arity(in.op) >= 2 ? in.b : in.a, arity(in.op) >= 3 ? in.c : in.a};
      for (const std::int32_t r : reads)
        if (temporary(r)) {
          used_[part][index(r)] = 1;
          if (written_in[index(r)] != part) through_w_[part][index(r)] = through_w_[written_in[index(r)]][index(r)] = 1;
        }
      used_[part][index(in.dst)] = 1;
      written_in[index(in.dst)] = part;
      last_write[index(in.dst)] = static_cast<std::int64_t>(i);
    }
    stores_after_.assign(statements_, {});
    for (int j = 0; j < f_.n_out(); ++j) {
      const auto& regs = tape_.output_registers()[static_cast<std::size_t>(j)];
      for (std::size_t k = 0; k < regs.size(); ++k) {
        const std::int64_t at = temporary(regs[k]) ? last_write[index(regs[k])] : -1;
        if (at >= 0)
          stores_after_[static_cast<std::size_t>(at)].push_back({j, static_cast<int>(k)});
        else
          final_stores_.push_back({j, static_cast<int>(k)});  // an input or a constant
      }
    }
  }

  int work_size() const { return tape_.work_size() - tape_.temporary_offset(); }

  // Register r as C, in part `part` of the body.
  std::string operand(std::int32_t r, std::size_t part) const {
    if (r >= tape_.temporary_offset()) {
      const auto t = static_cast<std::size_t>(r - tape_.temporary_offset());
      std::string name = std::to_string(t);
      return through_w_[part][t] ? "w[" + name + "]" : name.insert(0, 1, 'w');
    }
  if (r >= tape_.constant_offset())
      return c_literal(tape_.constants()[static_cast<std::size_t>(r - tape_.constant_offset())]);
    const auto& offsets = tape_.input_offsets();
    for (std::size_t i = offsets.size(); i-- > 0;)
      if (r >= offsets[i]) return "arg[" + std::to_string(i) + "][" + std::to_string(r - offsets[i]) + "]";
    throw std::logic_error("codegen: register outside the tape");
  }

  void write_sparsity(std::ostream& os) const {
    for (int i = 0; i < f_.n_in(); ++i)
      write_int_array(os, symbol_ + "_sp_in" + std::to_string(i),
                      Sparsity::dense(f_.input(i).size, 1).compressed());
    for (int j = 0; j < f_.n_out(); ++j)
      write_int_array(os, symbol_ + "_sp_out" + std::to_string(j), f_.output(j).sparsity.compressed());
  }

  void write_metadata(std::ostream& os) const {
    os << "int " << symbol_ << "_n_in(void) { return " << f_.n_in() << "; }\n";
    os << "int " << symbol_ << "_n_out(void) { return " << f_.n_out() << "; }\n";
    os << "int " << symbol_ << "_work_size(void) { return " << work_size() << "; }\n";
    write_selector(os, "in", f_.n_in());
    write_selector(os, "out", f_.n_out());
  }

  // Statements per C function: a long straight-line body is split into parts called in order
  // (sharing through w the values one part writes and a later one reads), since compilers
  // optimise one huge function in superlinear time (the chain's RK4 × 2 Jacobian, 200 000
  // statements, took gcc -O2 minutes). The parts are static, or with CEmitOptions::units in
  // other translation units (hidden from the library's exports).
  static constexpr std::size_t kStatementsPerPart = 4000;

  // The statements of each part, each followed by the stores of the outputs it completes, after
  // the declarations of the part's locals.
  std::vector<std::string> parts() const {
    std::vector<std::string> parts(through_w_.size());
    for (std::size_t k = 0; k < parts.size(); ++k) parts[k] = locals(k);
    const auto& code = tape_.instructions();
    for (std::size_t i = 0; i < statements_; ++i) {
      const std::size_t k = i / kStatementsPerPart;
      parts[k] += statement(code[i], k);
      for (const OutputEntry& e : stores_after_[i]) parts[k] += store(e, k);
    }
    return parts;
  }

  static std::string part_declaration(const std::string& name, bool external) {
    return std::string(external ? "STRIDE_PART " : "static ") + "void " + name +
           "(const double* const* arg, double* const* res, double* w)";
  }
  static std::string part_definition(const std::string& name, bool external, const std::string& body) {
    return (external ? part_declaration(name, true) + ";\n" : "") + part_declaration(name, external) +
           " {\n  (void)arg;\n  (void)res;\n  (void)w;\n" + body + "}\n\n";
  }
  std::string part_name(std::size_t k) const { return symbol_ + "_part" + std::to_string(k); }

  // The function; with `units` non-null (and a body of several parts) the parts go there,
  // each to the unit with the least code so far (in characters), and are declared here.
  void write_body(std::ostream& os, std::vector<std::string>* units, std::vector<std::size_t>* unit_sizes) const {
    const std::vector<std::string> body = parts();
    const bool split = body.size() > 1;
    if (split)
      for (std::size_t k = 0; k < body.size(); ++k) {
        if (!units) {
          os << part_definition(part_name(k), false, body[k]);
          continue;
        }
        const auto unit = static_cast<std::size_t>(
            std::min_element(unit_sizes->begin(), unit_sizes->end()) - unit_sizes->begin());
        (*units)[unit] += part_definition(part_name(k), true, body[k]);
        (*unit_sizes)[unit] += body[k].size();
        os << part_declaration(part_name(k), true) << ";\n";
      }
    os << "/* " << f_.name() << ": " << tape_.instructions().size() - 1 << " operations */\n";
    os << "void " << symbol_ << "(const double* const* arg, double* const* res, double* w) {\n";
    os << "  (void)arg;\n  (void)res;\n  (void)w;\n";
    if (split)
      for (std::size_t k = 0; k < body.size(); ++k) os << "  " << part_name(k) << "(arg, res, w);\n";
    else
      os << body.front();
    for (const OutputEntry& e : final_stores_) os << store(e, 0);
    os << "}\n\n";
  }

  // One instruction of part `part` as a C statement (with its indentation and newline).
  std::string statement(const Instruction& in, std::size_t part) const {
    std::ostringstream os;
    const auto operand = [&](std::int32_t r) { return this->operand(r, part); };
    const std::string d = operand(in.dst), a = operand(in.a);
    const std::string b = arity(in.op) >= 2 ? operand(in.b) : "";
    os << "  " << d << " = ";
    switch (in.op) {
      case Op::Add: os << a << " + " << b; break;
      case Op::Sub: os << a << " - " << b; break;
      case Op::Mul: os << a << " * " << b; break;
      case Op::Div: os << a << " / " << b; break;
      case Op::Neg: os << "-" << a; break;
      case Op::Sign: os << "(" << a << " > 0) ? 1.0 : ((" << a << " < 0) ? -1.0 : 0.0)"; break;
      case Op::Lt: os << "(" << a << " < " << b << ") ? 1.0 : 0.0"; break;
      case Op::Le: os << "(" << a << " <= " << b << ") ? 1.0 : 0.0"; break;
      case Op::Eq: os << "(" << a << " == " << b << ") ? 1.0 : 0.0"; break;
      case Op::Ne: os << "(" << a << " != " << b << ") ? 1.0 : 0.0"; break;
      case Op::IfElse: os << "(" << a << " != 0.0) ? " << b << " : " << operand(in.c); break;
      case Op::MulAdd: os << a << " * " << b << " + " << operand(in.c); break;
      case Op::MulSub: os << a << " * " << b << " - " << operand(in.c); break;
      case Op::MulRsub: os << operand(in.c) << " - " << a << " * " << b; break;
      default:
        os << op_name(in.op) << "(" << a;
        if (arity(in.op) == 2) os << ", " << b;
        os << ")";
    }
    os << ";\n";
    return os.str();
  }

  // "/* NAME: arg[0] x[4], ...; res[0] xdot[4x1, nnz 4], ... */": what each pointer holds.
  void write_signature(std::ostream& os) const {
    os << "/* " << f_.name() << "(arg, res, w):\n";
    for (int i = 0; i < f_.n_in(); ++i) {
      const auto& in = f_.inputs()[static_cast<std::size_t>(i)];
      os << " *   arg[" << i << "] " << in.name << ": " << in.size << " double" << (in.size == 1 ? "" : "s") << "\n";
    }
    for (int j = 0; j < f_.n_out(); ++j) {
      const auto& out = f_.outputs()[static_cast<std::size_t>(j)];
      os << " *   res[" << j << "] " << out.name << ": " << out.sparsity.rows << " x " << out.sparsity.cols << ", "
         << out.sparsity.nnz() << " nonzero" << (out.sparsity.nnz() == 1 ? "" : "s") << " (compressed columns)\n";
    }
    os << " *   w: " << symbol_ << "_work_size() doubles */\n";
  }

  std::string table_row(const std::string& prefix) const { return c_table_entry(prefix + f_.name(), symbol_); }

  void write_declarations(std::ostream& os) const {
    write_signature(os);
    os << "void " << symbol_ << "(const double* const* arg, double* const* res, double* w);\n";
    for (const char* what : {"_n_in", "_n_out", "_work_size"}) os << "int " << symbol_ << what << "(void);\n";
    os << "const int* " << symbol_ << "_sparsity_in(int i);\n";
    os << "const int* " << symbol_ << "_sparsity_out(int i);\n";
  }

 private:
  struct OutputEntry {
    int output, index;  // res[output][index]
  };
  // "  if (res[j]) res[j][k] = w12;", in part `part`.
  std::string store(const OutputEntry& e, std::size_t part) const {
    const std::string j = std::to_string(e.output);
    const auto reg = tape_.output_registers()[static_cast<std::size_t>(e.output)][static_cast<std::size_t>(e.index)];
    return "  if (res[" + j + "]) res[" + j + "][" + std::to_string(e.index) + "] = " + operand(reg, part) + ";\n";
  }
  // "  double w0, w3, …;": the locals of part `part`, sixteen to a line.
  std::string locals(std::size_t part) const {
    std::string s;
    int on_line = 0;
    for (std::size_t t = 0; t < used_[part].size(); ++t) {
      if (!used_[part][t] || through_w_[part][t]) continue;
      s += on_line == 0 ? "  double w" : ", w";
      s += std::to_string(t);
      if (++on_line == 16) s += ";\n", on_line = 0;
    }
    return on_line ? s + ";\n" : s;
  }

  static void write_int_array(std::ostream& os, const std::string& name, const std::vector<int>& v) {
    os << "static const int " << name << "[" << v.size() << "] = {";
    for (std::size_t k = 0; k < v.size(); ++k) os << (k ? ", " : "") << v[k];
    os << "};\n";
  }
  void write_selector(std::ostream& os, const std::string& which, int count) const {
    os << "const int* " << symbol_ << "_sparsity_" << which << "(int i) {\n  switch (i) {\n";
    for (int k = 0; k < count; ++k)
      os << "    case " << k << ": return " << symbol_ << "_sp_" << which << k << ";\n";
    os << "    default: return 0;\n  }\n}\n";
  }

  const Function& f_;
  Tape tape_;
  std::string symbol_;
  std::size_t statements_ = 0;                        // instructions before the Return
  // Per part and temporary: used there at all; exchanged with another part through w.
  std::vector<std::vector<char>> used_, through_w_;
  std::vector<std::vector<OutputEntry>> stores_after_;  // per statement: the outputs it completes
  std::vector<OutputEntry> final_stores_;            // outputs that are inputs or constants
};

}  // namespace

CSource emit_c(const std::vector<Function>& functions, const std::string& symbol_prefix,
               const std::string& file_stem, const CEmitOptions& options) {
  std::vector<FunctionWriter> writers;
  writers.reserve(functions.size());
  for (const Function& f : functions) writers.emplace_back(f, symbol_prefix + f.name());

  std::ostringstream decl;
  for (const auto& w : writers) w.write_declarations(decl);
  const std::size_t n_units = options.units > 1 ? static_cast<std::size_t>(options.units) : 0;

  const bool table = !options.table_symbol.empty();
  const std::string table_declaration = table ? "extern const stride_function_symbols " + options.table_symbol +
                                                    "[];\nextern const int " + options.table_symbol + "_count;\n"
                                              : "";
  std::ostringstream c;
  c << "/* " << file_stem << ".c: generated by stride codegen. Do not edit. */\n"
    << "/* Calling convention: see stride codegen/c_abi.h. Outputs must not overlap inputs. */\n"
    << "#include <math.h>\n" << (table ? "#include <stride/codegen/c_abi.h>\n" : "") << "\n"
    << (n_units ? std::string(kPartMacro) : "") << decl.str() << table_declaration << "\n";
  for (const auto& w : writers) w.write_sparsity(c);
  c << "\n";
  std::vector<std::string> units(n_units);
  std::vector<std::size_t> unit_sizes(n_units, 0);
  for (const auto& w : writers) {
    w.write_metadata(c);
    c << "\n";
    w.write_body(c, n_units ? &units : nullptr, &unit_sizes);
  }
  std::vector<std::string> filled;
  for (std::string& unit : units)
    if (!unit.empty())
      filled.push_back("/* " + file_stem + ": parts of long bodies, generated by stride codegen. Do not edit. */\n"
                       "#include <math.h>\n" + std::string(kPartMacro) + "\n" + unit);

  if (table) {
    c << "const stride_function_symbols " << options.table_symbol << "[] = {\n";
    for (const auto& w : writers) c << "  " << w.table_row(options.table_prefix) << ",\n";
    c << "};\nconst int " << options.table_symbol << "_count = " << writers.size() << ";\n";
  }

  std::string guard = "STRIDE_GENERATED_" + file_stem + "_H";
  for (char& ch : guard) ch = (std::isalnum(static_cast<unsigned char>(ch)) ? static_cast<char>(std::toupper(ch)) : '_');
  std::ostringstream h;
  h << "/* " << file_stem << ".h: generated by stride codegen. Do not edit. */\n"
    << "/* Each function: NAME(arg, res, w), see stride codegen/c_abi.h; res[j] must not overlap any arg[i]. */\n"
    << "#ifndef " << guard << "\n#define " << guard << "\n"
    << (table ? "#include <stride/codegen/c_abi.h>\n" : "") << "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n"
    << decl.str() << table_declaration
    << "\n#ifdef __cplusplus\n}\n#endif\n#endif\n";
  return {c.str(), h.str(), std::move(filled)};
}

}  // namespace stride::codegen

#include <cerrno>
#include <cstring>
#include <fstream>

namespace stride::codegen {

void write_c_files(const CSource& code, const std::filesystem::path& dir, const std::string& file_stem) {
  if (!code.units.empty())
    throw std::invalid_argument("write_c_files: the code of " + file_stem + " has " + std::to_string(code.units.size()) +
                                " more translation units; emit it with CEmitOptions::units = 1");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir.string() + ": " + ec.message());
  for (const auto& [extension, text] : {std::pair{".c", &code.source}, std::pair{".h", &code.header}}) {
    const std::filesystem::path path = dir / (file_stem + extension);
    std::ofstream out(path);
    if (out) out << *text;
    if (!out) throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  }
}

}  // namespace stride::codegen
