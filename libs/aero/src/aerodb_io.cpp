#include "vdt/aero/aerodb_io.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "vdt/aero/error.hpp"
#include "vdt/hash/sha256.hpp"

namespace vdt::aero {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

class CanonicalWriter {
 public:
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void str(std::string_view s) {
    u64(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

// Reads one JSON document with errors that name the file, the table and the key.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& table, const std::string& reason) const {
    throw AeroDbError(source_, table, reason);
  }

  const Json& member(const Json& object, const char* key, const std::string& table,
                     const std::string& where) const {
    if (!object.is_object()) fail(table, where + " must be a JSON object");
    const auto it = object.find(key);
    if (it == object.end()) fail(table, "missing key '" + std::string(key) + "' in " + where);
    return *it;
  }

  std::string string(const Json& object, const char* key, const std::string& table,
                     const std::string& where) const {
    const Json& v = member(object, key, table, where);
    if (!v.is_string()) fail(table, "key '" + std::string(key) + "' in " + where + " must be a string");
    return v.get<std::string>();
  }

  double number(const Json& v, const std::string& table, const std::string& what) const {
    // nlohmann parses an overflowing literal such as 1e999 to infinity, and NaN can only arrive as null.
    if (!v.is_number()) fail(table, what + " is not a number (NaN and Inf are not allowed)");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(table, what + " is not finite (NaN or Inf)");
    return x;
  }

  std::vector<double> numbers(const Json& v, const std::string& table, const std::string& what) const {
    if (!v.is_array()) fail(table, what + " must be an array of numbers");
    std::vector<double> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(number(v[i], table, what + "[" + std::to_string(i) + "]"));
    return out;
  }

  void only_keys(const Json& object, std::initializer_list<const char*> keys, const std::string& table,
                 const std::string& where) const {
    for (const auto& [key, value] : object.items()) {
      bool known = false;
      for (const char* k : keys) known = known || key == k;
      if (!known) fail(table, "unknown key '" + key + "' in " + where);
    }
  }

  const std::string& source() const noexcept { return source_; }

 private:
  std::string source_;
};

// The value of the key "name" at the top level of the JSON object text[begin, end), or "".
std::string object_name(std::string_view text, std::size_t begin, std::size_t end) {
  int depth = 0;
  for (std::size_t j = begin; j < end; ++j) {
    const char c = text[j];
    if (c == '"') {
      const std::size_t close = text.find('"', j + 1);  // keys and names hold no escaped quotes in practice
      if (close == std::string_view::npos || close >= end) return "";
      const std::string_view token = text.substr(j + 1, close - j - 1);
      j = close;
      if (depth != 1 || token != "name") continue;
      const std::size_t colon = text.find_first_not_of(" \t\r\n", close + 1);
      if (colon == std::string_view::npos || text[colon] != ':') continue;
      const std::size_t open = text.find_first_not_of(" \t\r\n", colon + 1);
      if (open == std::string_view::npos || text[open] != '"') return "";
      const std::size_t value_end = text.find('"', open + 1);
      if (value_end == std::string_view::npos || value_end >= end) return "";
      return std::string(text.substr(open + 1, value_end - open - 1));
    }
    if (c == '{' || c == '[') ++depth;
    if (c == '}' || c == ']') --depth;
  }
  return "";
}

// For a syntax error at byte `position`: the name of the table whose object encloses it (whatever the key
// order), so that the message can say which table holds, for example, a NaN literal. "" outside the tables.
std::string table_enclosing(std::string_view text, std::size_t position) {
  const std::size_t key = text.find("\"tables\"");
  if (key == std::string_view::npos || position == std::string_view::npos || position < key) return "";
  const std::size_t array = text.find('[', key);
  if (array == std::string_view::npos) return "";
  int depth = 0;
  std::size_t object = std::string_view::npos;
  for (std::size_t j = array + 1; j < text.size(); ++j) {
    const char c = text[j];
    if (c == '"') {
      for (++j; j < text.size() && text[j] != '"'; ++j) {
        if (text[j] == '\\') ++j;
      }
      continue;
    }
    if (c == '{' || c == '[') {
      if (depth == 0 && c == '{') object = j;
      ++depth;
    } else if (c == '}' || c == ']') {
      if (--depth < 0) return "";
      if (depth == 0 && c == '}') {
        if (object != std::string_view::npos && object <= position && position < j)
          return object_name(text, object, j);
        object = std::string_view::npos;
      }
    }
  }
  // The error left the enclosing table unterminated: its name may still be found in what follows.
  if (object != std::string_view::npos && object <= position) return object_name(text, object, text.size());
  return "";
}

Table read_table(const Reader& r, const Json& j, std::size_t position, int version) {
  const std::string where = "tables[" + std::to_string(position) + "]";
  if (!j.is_object()) r.fail("", where + " must be a JSON object");
  const std::string name = r.string(j, "name", "", where);
  if (version >= 2) {
    r.only_keys(j, {"name", "interpolation", "axes", "data", "variance"}, name, "the table");
  } else {
    r.only_keys(j, {"name", "interpolation", "axes", "data"}, name, "the table (format_version 1 has no variance)");
  }
  const std::string interp = r.string(j, "interpolation", name, "the table");
  Interpolation interpolation = Interpolation::kLinear;
  if (interp == "pchip") {
    interpolation = Interpolation::kPchip;
  } else if (interp != "linear") {
    r.fail(name, "unknown interpolation '" + interp + "' (expected 'linear' or 'pchip')");
  }
  const Json& axes_json = r.member(j, "axes", name, "the table");
  if (!axes_json.is_array()) r.fail(name, "'axes' must be an array");
  std::vector<TableAxis> axes;
  for (std::size_t d = 0; d < axes_json.size(); ++d) {
    const Json& a = axes_json[d];
    const std::string awhere = "axes[" + std::to_string(d) + "]";
    if (!a.is_object()) r.fail(name, awhere + " must be a JSON object");
    r.only_keys(a, {"name", "unit", "breakpoints"}, name, awhere);
    const std::string axis_name = r.string(a, "name", name, awhere);
    const auto kind = parse_axis_kind(axis_name);
    if (!kind) r.fail(name, "unknown axis '" + axis_name + "' (expected alpha, beta, mach or delta)");
    const std::string axis_unit = r.string(a, "unit", name, awhere);
    if (axis_unit != unit(*kind)) {
      r.fail(name, "axis '" + axis_name + "' has unit '" + axis_unit + "'; this format stores it in '" +
                       std::string(unit(*kind)) + "'");
    }
    axes.push_back({*kind, r.numbers(r.member(a, "breakpoints", name, awhere), name,
                                     "axis '" + axis_name + "' breakpoints")});
  }
  std::vector<double> data = r.numbers(r.member(j, "data", name, "the table"), name, "data");
  std::vector<double> variance;
  if (j.contains("variance")) variance = r.numbers(j["variance"], name, "variance");
  try {
    return Table(name, std::move(axes), std::move(data), interpolation, std::move(variance));
  } catch (const AeroDbError& e) {
    throw e.in_file(r.source());
  }
}

OrderedJson table_json(const Table& t) {
  OrderedJson axes = OrderedJson::array();
  for (const auto& axis : t.axes()) {
    axes.push_back(
        OrderedJson{{"name", name(axis.kind)}, {"unit", unit(axis.kind)}, {"breakpoints", axis.breakpoints}});
  }
  OrderedJson j;
  j["name"] = t.name();
  j["interpolation"] = name(t.interpolation());
  j["axes"] = std::move(axes);
  j["data"] = std::vector<double>(t.data().begin(), t.data().end());
  if (t.has_variance()) j["variance"] = std::vector<double>(t.variance().begin(), t.variance().end());
  return j;
}

}  // namespace

int format_version_of(const AeroDb& db) noexcept {
  for (const auto& t : db.tables())
    if (t.has_variance()) return 2;
  return 1;
}

std::vector<std::uint8_t> canonical_bytes(const AeroDb& db) {
  const int version = format_version_of(db);
  CanonicalWriter w;
  w.str(kFormatName);
  w.u64(static_cast<std::uint64_t>(version));
  w.str(db.info().id);
  w.str(db.info().version);
  w.str(db.info().provenance);
  const auto& ref = db.reference();
  w.f64(ref.area_m2);
  w.f64(ref.span_m);
  w.f64(ref.chord_m);
  for (int i = 0; i < 3; ++i) w.f64(ref.moment_reference_point_m[i]);
  w.u64(db.tables().size());
  for (const auto& t : db.tables()) {
    w.str(t.name());
    w.str(name(t.interpolation()));
    w.u64(t.rank());
    for (const auto& axis : t.axes()) {
      w.str(name(axis.kind));
      w.u64(axis.breakpoints.size());
      for (double x : axis.breakpoints) w.f64(x);
    }
    w.u64(t.data().size());
    for (double x : t.data()) w.f64(x);
    if (version >= 2) {
      w.u64(t.variance().size());
      for (double x : t.variance()) w.f64(x);
    }
  }
  return w.take();
}

std::string content_checksum(const AeroDb& db) {
  return hash::sha256_hex(canonical_bytes(db));
}

std::string serialize_aerodb(const AeroDb& db) {
  OrderedJson j;
  j["format"] = kFormatName;
  j["format_version"] = format_version_of(db);
  j["database"] =
      OrderedJson{{"id", db.info().id}, {"version", db.info().version}, {"provenance", db.info().provenance}};
  const auto& ref = db.reference();
  const auto& p = ref.moment_reference_point_m;
  j["reference"] = OrderedJson{{"area_m2", ref.area_m2},
                               {"span_m", ref.span_m},
                               {"chord_m", ref.chord_m},
                               {"moment_reference_point_m", {p.x(), p.y(), p.z()}}};
  OrderedJson tables = OrderedJson::array();
  for (const auto& t : db.tables()) tables.push_back(table_json(t));
  j["tables"] = std::move(tables);
  j["checksum"] = OrderedJson{{"algorithm", "sha256"}, {"value", content_checksum(db)}};
  return j.dump(1) + "\n";
}

AeroDb parse_aerodb(std::string_view text, const std::string& source) {
  const Reader r(source);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    r.fail(table_enclosing(text, e.byte),
           std::string("not valid JSON (NaN and Infinity are not JSON numbers; ") +
               "non-finite values are not allowed): " + e.what());
  } catch (const Json::exception& e) {
    // nlohmann reports an overflowing literal such as 1e999 as out_of_range, quoting the literal.
    const std::string what = e.what();
    const auto open = what.find('\'');
    const auto close = what.rfind('\'');
    std::size_t where = std::string_view::npos;
    if (open != std::string::npos && close > open) where = text.find(what.substr(open + 1, close - open - 1));
    r.fail(table_enclosing(text, where), "a number is not finite (overflows a double): " + what);
  }
  if (!j.is_object()) r.fail("", "the document must be a JSON object");
  const std::string format = r.string(j, "format", "", "the document");
  if (format != kFormatName)
    r.fail("", "format is '" + format + "', expected '" + std::string(kFormatName) + "'");
  const Json& version = r.member(j, "format_version", "", "the document");
  if (!version.is_number_integer() || version.get<std::int64_t>() < kOldestFormatVersion ||
      version.get<std::int64_t>() > kFormatVersion) {
    r.fail("", "unsupported format_version " + version.dump() + " (this reader supports " +
                   std::to_string(kOldestFormatVersion) + " to " + std::to_string(kFormatVersion) + ")");
  }
  const int format_version = static_cast<int>(version.get<std::int64_t>());
  r.only_keys(j, {"format", "format_version", "database", "reference", "tables", "checksum"}, "",
              "the document");

  const Json& database = r.member(j, "database", "", "the document");
  r.only_keys(database, {"id", "version", "provenance"}, "", "'database'");
  DatabaseInfo info{r.string(database, "id", "", "'database'"),
                    r.string(database, "version", "", "'database'"),
                    r.string(database, "provenance", "", "'database'")};

  const Json& reference = r.member(j, "reference", "", "the document");
  r.only_keys(reference, {"area_m2", "span_m", "chord_m", "moment_reference_point_m"}, "", "'reference'");
  ReferenceGeometry ref;
  ref.area_m2 = r.number(r.member(reference, "area_m2", "", "'reference'"), "", "reference area_m2");
  ref.span_m = r.number(r.member(reference, "span_m", "", "'reference'"), "", "reference span_m");
  ref.chord_m = r.number(r.member(reference, "chord_m", "", "'reference'"), "", "reference chord_m");
  const auto point = r.numbers(r.member(reference, "moment_reference_point_m", "", "'reference'"), "",
                               "reference moment_reference_point_m");
  if (point.size() != 3) r.fail("", "reference moment_reference_point_m must have 3 components (x, y, z)");
  ref.moment_reference_point_m = Eigen::Vector3d(point[0], point[1], point[2]);

  const Json& tables_json = r.member(j, "tables", "", "the document");
  if (!tables_json.is_array()) r.fail("", "'tables' must be an array");
  std::vector<Table> tables;
  tables.reserve(tables_json.size());
  for (std::size_t i = 0; i < tables_json.size(); ++i) tables.push_back(read_table(r, tables_json[i], i, format_version));

  const Json& checksum = r.member(j, "checksum", "", "the document");
  r.only_keys(checksum, {"algorithm", "value"}, "", "'checksum'");
  const std::string algorithm = r.string(checksum, "algorithm", "", "'checksum'");
  if (algorithm != "sha256") r.fail("", "unknown checksum algorithm '" + algorithm + "' (expected 'sha256')");
  const std::string stated = r.string(checksum, "value", "", "'checksum'");

  std::optional<AeroDb> db;
  try {
    db.emplace(std::move(info), std::move(ref), std::move(tables));
  } catch (const AeroDbError& e) {
    throw e.in_file(source);
  }
  if (format_version != format_version_of(*db))
    r.fail("", "format_version is " + std::to_string(format_version) + " but the content is version " +
                   std::to_string(format_version_of(*db)) + " (version 2 exactly when a table has a variance)");
  // Checked last, so that a structurally bad file is reported for its actual defect.
  const std::string actual = content_checksum(*db);
  if (stated != actual)
    r.fail("", "checksum mismatch: the file states " + stated + " but the content hashes to " + actual);
  return std::move(*db);
}

AeroDb parse_aerodb_verified(std::string_view text, const std::string& source, std::string_view expected) {
  AeroDb db = parse_aerodb(text, source);
  std::string_view hex = expected;
  if (hex.substr(0, 7) == "sha256:") hex.remove_prefix(7);
  const std::string actual = content_checksum(db);
  if (hex != actual)
    throw AeroDbError(source, "", "checksum mismatch: announced " + std::string(expected) + " but the content hashes to sha256:" + actual);
  return db;
}

AeroDb read_aerodb(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw AeroDbError(path.string(), "", "cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw AeroDbError(path.string(), "", "read error");
  return parse_aerodb(text.str(), path.string());
}

void write_aerodb(const AeroDb& db, const std::filesystem::path& path) {
  const std::string text = serialize_aerodb(db);
  // Write beside the target and rename, so a reader never sees a half-written database.
  const std::filesystem::path temp = path.string() + ".tmp";
  try {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) throw AeroDbError(path.string(), "", "cannot open the file for writing");
      out << text;
      out.flush();
      if (!out) throw AeroDbError(path.string(), "", "write error");
    }
    std::filesystem::rename(temp, path);
  } catch (const std::filesystem::filesystem_error& e) {
    throw AeroDbError(path.string(), "", std::string("cannot write: ") + e.what());
  }
}

}  // namespace vdt::aero
