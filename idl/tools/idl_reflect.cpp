// idl_reflect: reads the AAM-VDT IDL files and writes, for each, a header of compile-time reflection
// (field visitors, enum names, type names) plus one source holding the complete OMG IDL schema text of
// every top-level struct. JSON echo, CSV export and MCAP schemas are built on this, so none of them repeats
// the field lists of idl/. It understands the subset of IDL 4 that idl/ uses: modules, enums, @final structs,
// @key members, primitive types, string<N>, sequence<T, N>, fixed arrays and scoped type names.
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Member {
  std::string type;  // IDL type as written (scoped names kept)
  std::string name;
  bool key = false;
};

struct Struct {
  std::string scoped;  // vdt::msg::VehicleState
  std::vector<Member> members;
};

struct Enum {
  std::string scoped;
  std::vector<std::string> values;
};

struct IdlFile {
  std::filesystem::path path;
  std::string stem;
  std::string text;  // without #include lines
  std::vector<std::string> includes;
  std::vector<Struct> structs;
  std::vector<Enum> enums;
};

class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string strip_comments(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 2, "//") == 0) {
      while (i < s.size() && s[i] != '\n') ++i;
      out += '\n';
    } else if (s.compare(i, 2, "/*") == 0) {
      size_t end = s.find("*/", i + 2);
      if (end == std::string::npos) throw ParseError("unterminated /* comment");
      i = end + 1;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::vector<std::string> tokenize(const std::string& s) {
  std::vector<std::string> tokens;
  for (size_t i = 0; i < s.size();) {
    char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '@') {
      size_t j = i + 1;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      tokens.push_back(s.substr(i, j - i));
      i = j;
    } else if (s.compare(i, 2, "::") == 0) {
      tokens.push_back("::");
      i += 2;
    } else {
      tokens.emplace_back(1, c);
      ++i;
    }
  }
  return tokens;
}

class Parser {
 public:
  Parser(std::vector<std::string> tokens, IdlFile& file) : t_(std::move(tokens)), file_(file) {}

  void parse() {
    while (pos_ < t_.size()) declaration();
  }

 private:
  const std::string& peek() const {
    static const std::string end;
    return pos_ < t_.size() ? t_[pos_] : end;
  }
  std::string next() {
    if (pos_ >= t_.size()) throw ParseError("unexpected end of file");
    return t_[pos_++];
  }
  void expect(const std::string& what) {
    std::string got = next();
    if (got != what) throw ParseError("expected '" + what + "' but found '" + got + "'");
  }
  std::string scope_prefix() const {
    std::string p;
    for (const auto& m : scopes_) p += m + "::";
    return p;
  }

  void declaration() {
    std::string tok = next();
    if (tok == "module") {
      scopes_.push_back(next());
      expect("{");
      while (peek() != "}") declaration();
      expect("}");
      expect(";");
      scopes_.pop_back();
    } else if (tok == "@final" || tok == "@appendable" || tok == "@mutable") {
      if (tok != "@final") throw ParseError("only @final structs are allowed (XCDR1 interoperability)");
    } else if (tok == "enum") {
      Enum e{scope_prefix() + next(), {}};
      expect("{");
      while (peek() != "}") {
        e.values.push_back(next());
        if (peek() == ",") next();
      }
      expect("}");
      expect(";");
      file_.enums.push_back(std::move(e));
    } else if (tok == "struct") {
      Struct s{scope_prefix() + next(), {}};
      expect("{");
      while (peek() != "}") s.members.push_back(member());
      expect("}");
      expect(";");
      file_.structs.push_back(std::move(s));
    } else {
      throw ParseError("unsupported declaration starting with '" + tok + "'");
    }
  }

  Member member() {
    Member m;
    if (peek() == "@key") {
      next();
      m.key = true;
    }
    m.type = type_spec();
    m.name = next();
    if (peek() == "[") {
      next();
      m.type += "[" + next() + "]";
      expect("]");
    }
    expect(";");
    return m;
  }

  std::string type_spec() {
    std::string type = next();
    if (type == "unsigned" || (type == "long" && peek() == "long")) type += " " + next();
    while (peek() == "::") type += next() + next();
    if (peek() == "<") {
      next();
      type += "<";
      if (type == "sequence<") {
        type += type_spec();
        if (peek() == ",") type += next() + next();
      } else {
        type += next();
      }
      expect(">");
      type += ">";
    }
    return type;
  }

  std::vector<std::string> t_;
  size_t pos_ = 0;
  IdlFile& file_;
  std::vector<std::string> scopes_;
};

IdlFile read_idl(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ParseError("cannot open " + path.string());
  IdlFile f;
  f.path = path;
  f.stem = path.stem().string();
  std::string line;
  std::ostringstream body;
  while (std::getline(in, line)) {
    if (line.rfind("#include", 0) == 0) {
      auto a = line.find('"'), b = line.rfind('"');
      if (a == std::string::npos || b <= a) throw ParseError(path.string() + ": malformed #include");
      f.includes.push_back(std::filesystem::path(line.substr(a + 1, b - a - 1)).stem().string());
      body << '\n';
    } else {
      body << line << '\n';
    }
  }
  f.text = body.str();
  try {
    Parser(tokenize(strip_comments(f.text)), f).parse();
  } catch (const ParseError& e) {
    throw ParseError(path.string() + ": " + e.what());
  }
  return f;
}

std::string cpp_name(const std::string& scoped) { return "::" + scoped; }

std::string escape_raw(const std::string& s) { return "R\"vdtidl(" + s + ")vdtidl\""; }

void write_header(const IdlFile& f, const std::filesystem::path& out_dir) {
  std::ofstream o(out_dir / (f.stem + "_reflect.hpp"));
  o << "// Generated by idl_reflect from " << f.path.filename().string() << ". Do not edit.\n#pragma once\n\n";
  o << "#include <array>\n#include <concepts>\n#include <optional>\n#include <string_view>\n#include <type_traits>\n\n";
  o << "#include \"" << f.stem << ".h\"\n";
  for (const auto& inc : f.includes) o << "#include \"" << inc << "_reflect.hpp\"\n";
  o << "\nnamespace vdt::msg::reflect {\n\n";
  o << "template <class T> struct EnumInfo;\ntemplate <class T> struct StructInfo;\n\n";
  for (const auto& e : f.enums) {
    o << "template <> struct EnumInfo<" << cpp_name(e.scoped) << "> {\n";
    o << "  static constexpr std::array<std::string_view, " << e.values.size() << "> names{";
    for (size_t i = 0; i < e.values.size(); ++i) o << (i ? ", " : "") << '"' << e.values[i] << '"';
    o << "};\n};\n\n";
  }
  for (const auto& s : f.structs) {
    std::string key;
    for (const auto& m : s.members)
      if (m.key) key = m.name;
    o << "template <> struct StructInfo<" << cpp_name(s.scoped) << "> {\n";
    o << "  static constexpr std::string_view type_name = \"" << s.scoped << "\";\n";
    o << "  static constexpr std::string_view key_field = \"" << key << "\";\n";
    o << "  static std::string_view idl_schema();\n";
    o << "  template <class Self, class Visitor>\n";
    o << "    requires std::same_as<std::remove_cvref_t<Self>, " << cpp_name(s.scoped) << ">\n";
    o << "  static void visit(Self&& m, Visitor&& v) {\n";
    for (const auto& m : s.members) o << "    v(std::string_view{\"" << m.name << "\"}, m." << m.name << "());\n";
    o << "  }\n};\n\n";
  }
  o << "}  // namespace vdt::msg::reflect\n";
}

// The omgidl schema of a type must stand alone: every definition it uses, in dependency order, no #include.
void collect(const std::string& stem, const std::map<std::string, IdlFile>& files, std::set<std::string>& seen,
             std::vector<const IdlFile*>& order) {
  if (seen.count(stem)) return;
  seen.insert(stem);
  auto it = files.find(stem);
  if (it == files.end()) throw ParseError("included file " + stem + ".idl is not among the inputs");
  for (const auto& inc : it->second.includes) collect(inc, files, seen, order);
  order.push_back(&it->second);
}

void write_schemas(const std::map<std::string, IdlFile>& files, const std::filesystem::path& out_dir) {
  std::ofstream o(out_dir / "idl_schemas.cpp");
  o << "// Generated by idl_reflect. Do not edit.\n";
  for (const auto& [stem, f] : files) o << "#include \"" << stem << "_reflect.hpp\"\n";
  o << "\nnamespace vdt::msg::reflect {\n";
  for (const auto& [stem, f] : files) {
    std::set<std::string> seen;
    std::vector<const IdlFile*> order;
    collect(stem, files, seen, order);
    std::string text;
    for (const auto* dep : order) text += dep->text;
    for (const auto& s : f.structs) {
      o << "std::string_view StructInfo<" << cpp_name(s.scoped) << ">::idl_schema() {\n  return "
        << escape_raw(text) << ";\n}\n";
    }
  }
  o << "}  // namespace vdt::msg::reflect\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: idl_reflect OUT_DIR FILE.idl...\n";
    return 2;
  }
  try {
    std::filesystem::path out_dir = argv[1];
    std::filesystem::create_directories(out_dir);
    std::map<std::string, IdlFile> files;
    for (int i = 2; i < argc; ++i) {
      IdlFile f = read_idl(argv[i]);
      files.emplace(f.stem, std::move(f));
    }
    for (const auto& [stem, f] : files) write_header(f, out_dir);
    write_schemas(files, out_dir);
  } catch (const std::exception& e) {
    std::cerr << "idl_reflect: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
