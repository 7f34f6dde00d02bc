#include <gtest/gtest.h>

#include <unistd.h>
#include <bit>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aero_test_db.hpp"
#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero/error.hpp"

namespace vdt::aero {
namespace {

using Json = nlohmann::json;
using test::make_test_db;

bool bitwise_equal(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

void expect_same_content(const AeroDb& a, const AeroDb& b) {
  EXPECT_EQ(a.info().id, b.info().id);
  EXPECT_EQ(a.info().version, b.info().version);
  EXPECT_EQ(a.info().provenance, b.info().provenance);
  EXPECT_EQ(a.reference().moment_reference_point_m, b.reference().moment_reference_point_m);
  ASSERT_EQ(a.tables().size(), b.tables().size());
  for (std::size_t i = 0; i < a.tables().size(); ++i) {
    const Table& x = a.tables()[i];
    const Table& y = b.tables()[i];
    EXPECT_EQ(x.name(), y.name());
    EXPECT_EQ(x.interpolation(), y.interpolation());
    ASSERT_EQ(x.rank(), y.rank());
    for (std::size_t d = 0; d < x.rank(); ++d) {
      EXPECT_EQ(x.axis(d).kind, y.axis(d).kind);
      EXPECT_TRUE(bitwise_equal(x.axis(d).breakpoints, y.axis(d).breakpoints)) << x.name();
    }
    EXPECT_TRUE(bitwise_equal(x.data(), y.data())) << x.name();
  }
}

TEST(AeroIo, TextRoundTripIsExact) {
  for (const auto interp : {Interpolation::kLinear, Interpolation::kPchip}) {
    const AeroDb db = make_test_db(interp);
    const std::string text = serialize_aerodb(db);
    const AeroDb back = parse_aerodb(text, "round-trip");
    expect_same_content(db, back);
    EXPECT_EQ(serialize_aerodb(back), text);
    EXPECT_EQ(content_checksum(back), content_checksum(db));
  }
}

TEST(AeroIo, AwkwardNumbersSurviveBitForBit) {
  auto tables = test::all_required_tables();
  const std::vector<double> awkward{0.1,
                                    1.0 / 3.0,
                                    -0.0,
                                    5e-324,
                                    2.2250738585072014e-308,
                                    1.7976931348623157e308,
                                    -123456789.123456789,
                                    1e-300,
                                    0.30000000000000004,
                                    6.02214076e23,
                                    -2.5e-17,
                                    1.0};
  std::vector<double> data(tables[0].data().begin(), tables[0].data().end());
  for (std::size_t i = 0; i < awkward.size(); ++i) data[i] = awkward[i];
  tables[0] = Table(tables[0].name(), tables[0].axes(), data);
  const AeroDb db({"awkward", "1", ""}, test::test_reference(), std::move(tables));
  const AeroDb back = parse_aerodb(serialize_aerodb(db), "awkward");
  expect_same_content(db, back);
}

TEST(AeroIo, FileRoundTripIsExact) {
  const auto dir = std::filesystem::temp_directory_path() / ("vdt_aero_io_" + std::to_string(::getpid()));
  const auto path = dir / "sub" / "test.aerodb.json";
  const AeroDb db = make_test_db();
  write_aerodb(db, path);
  const AeroDb back = read_aerodb(path);
  expect_same_content(db, back);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), serialize_aerodb(db));
  std::filesystem::remove_all(dir);
}

TEST(AeroIo, CanonicalBytesIgnoreFormattingButNotContent) {
  const AeroDb db = make_test_db();
  const std::string text = serialize_aerodb(db);
  // Reformatted JSON (compact, keys sorted) is the same content and passes the checksum.
  const std::string compact = Json::parse(text).dump();
  EXPECT_NO_THROW((void)parse_aerodb(compact, "compact"));
  // The checksum covers the provenance too.
  AeroDb other({"test", "0.1", "another provenance"}, db.reference(),
               std::vector<Table>(db.tables().begin(), db.tables().end()));
  EXPECT_NE(content_checksum(other), content_checksum(db));
}

// Applies `mutate` to the JSON of a valid database and expects parse_aerodb to reject it naming `table`
// (may be empty) with a reason containing `reason`.
void expect_rejected(const std::function<void(Json&)>& mutate, const std::string& reason,
                     const std::string& table,
                     const std::function<std::string(std::string)>& edit_text = nullptr) {
  Json j = Json::parse(serialize_aerodb(make_test_db()));
  mutate(j);
  std::string text = j.dump(1);
  if (edit_text) text = edit_text(text);
  try {
    (void)parse_aerodb(text, "bad.json");
    FAIL() << "accepted a file that should fail with '" << reason << "'";
  } catch (const AeroDbError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.table(), table) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
  }
}

Json& table_named(Json& j, const std::string& name) {
  for (auto& t : j["tables"]) {
    if (t["name"] == name) return t;
  }
  throw std::runtime_error("no table " + name);
}

TEST(AeroIo, RejectsNonMonotonicBreakpoints) {
  expect_rejected(
      [](Json& j) {
        auto& bp = table_named(j, "Cm_de")["axes"][2]["breakpoints"];
        std::swap(bp[1], bp[2]);
      },
      "axis 'delta' breakpoints are not strictly increasing at index", "Cm_de");
}

TEST(AeroIo, RejectsNonFiniteNumbers) {
  // As nlohmann writes NaN: null.
  expect_rejected([](Json& j) { table_named(j, "CY_r")["data"][3] = nullptr; },
                  "data[3] is not a number (NaN and Inf are not allowed)", "CY_r");
  // As Python's json module writes them: NaN and Infinity literals, which are not JSON.
  auto with_literal = [](const std::string& literal) {
    return [literal](std::string text) {
      const auto at = text.find("424242.5");
      return text.replace(at, 8, literal);
    };
  };
  const auto plant = [](Json& j) { table_named(j, "Cl_p")["data"][1] = 424242.5; };
  expect_rejected(plant, "NaN and Infinity are not JSON numbers", "Cl_p", with_literal("NaN"));
  expect_rejected(plant, "NaN and Infinity are not JSON numbers", "Cl_p", with_literal("-Infinity"));
  // A literal that overflows a double.
  expect_rejected(plant, "not finite (overflows a double)", "Cl_p", with_literal("1e999"));
  expect_rejected([](Json& j) { table_named(j, "CL_0")["axes"][0]["breakpoints"][0] = "x"; },
                  "axis 'alpha' breakpoints[0] is not a number", "CL_0");
}

TEST(AeroIo, RejectsAMissingCoefficient) {
  expect_rejected(
      [](Json& j) {
        auto& tables = j["tables"];
        for (std::size_t i = 0; i < tables.size(); ++i) {
          if (tables[i]["name"] == "Cm_q") tables.erase(i);
        }
      },
      "missing required coefficient table", "Cm_q");
}

TEST(AeroIo, RejectsAShapeMismatch) {
  expect_rejected([](Json& j) { table_named(j, "Cn_0")["data"].erase(0); },
                  "shape mismatch: data has 29 values but the axes (5 x 3 x 2) need 30", "Cn_0");
  expect_rejected([](Json& j) { table_named(j, "Cn_0")["axes"][1]["breakpoints"].push_back(0.9); },
                  "shape mismatch", "Cn_0");
}

TEST(AeroIo, RejectsAnUnknownFormatVersion) {
  expect_rejected([](Json& j) { j["format_version"] = 3; },
                  "unsupported format_version 3 (this reader supports 1 to 2)", "");
  expect_rejected([](Json& j) { j["format_version"] = 0; }, "unsupported format_version 0", "");
  expect_rejected([](Json& j) { j["format_version"] = "1"; }, "unsupported format_version \"1\"", "");
  expect_rejected([](Json& j) { j["format"] = "jsbsim"; }, "format is 'jsbsim', expected 'vdt-aerodb'", "");
}

// The same database with a variance beside the data of one table: version 2.
AeroDb with_variance(const AeroDb& db, const std::string& table, double scale) {
  std::vector<Table> tables;
  for (const auto& t : db.tables()) {
    std::vector<double> variance;
    if (t.name() == table)
      for (std::size_t i = 0; i < t.data().size(); ++i) variance.push_back(scale * static_cast<double>(i));
    tables.emplace_back(t.name(), t.axes(), std::vector<double>(t.data().begin(), t.data().end()),
                        t.interpolation(), std::move(variance));
  }
  return AeroDb(db.info(), db.reference(), std::move(tables));
}

TEST(AeroIo, VarianceRoundTripsAsVersion2AndIsCoveredByTheChecksum) {
  const AeroDb plain = make_test_db();
  const AeroDb db = with_variance(plain, "Cm_0", 1e-6);
  EXPECT_EQ(format_version_of(plain), 1);
  EXPECT_EQ(format_version_of(db), 2);
  const std::string text = serialize_aerodb(db);
  EXPECT_EQ(Json::parse(text)["format_version"], 2);
  const AeroDb back = parse_aerodb(text, "v2");
  const Table* t = back.find(*parse_table_name("Cm_0"));
  ASSERT_NE(t, nullptr);
  ASSERT_TRUE(t->has_variance());
  EXPECT_TRUE(bitwise_equal(t->variance(), db.find(*parse_table_name("Cm_0"))->variance()));
  EXPECT_EQ(serialize_aerodb(back), text);
  // A change of one variance changes the checksum; the version-1 checksum of a plain database is unchanged.
  EXPECT_NE(content_checksum(with_variance(plain, "Cm_0", 2e-6)), content_checksum(db));
  EXPECT_NE(content_checksum(db), content_checksum(plain));
}

TEST(AeroIo, RejectsAVarianceThatDoesNotFitItsVersionOrItsTable) {
  // Version 1 has no variance key.
  expect_rejected([](Json& j) { table_named(j, "CL_0")["variance"] = table_named(j, "CL_0")["data"]; },
                  "unknown key 'variance'", "CL_0");
  const std::string v2 = serialize_aerodb(with_variance(make_test_db(), "CL_0", 1e-4));
  auto parse_edited = [&](const std::function<void(Json&)>& edit, const std::string& reason, const std::string& table) {
    Json j = Json::parse(v2);
    edit(j);
    try {
      (void)parse_aerodb(j.dump(1), "v2.json");
      FAIL() << "accepted a file that should fail with '" << reason << "'";
    } catch (const AeroDbError& e) {
      EXPECT_EQ(e.table(), table) << e.what();
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  };
  parse_edited([](Json& j) { table_named(j, "CL_0")["variance"].erase(0); }, "variance has", "CL_0");
  parse_edited([](Json& j) { table_named(j, "CL_0")["variance"][1] = -1.0; }, "variance[1] is -1", "CL_0");
  parse_edited([](Json& j) { table_named(j, "CL_0").erase("variance"); },
               "format_version is 2 but the content is version 1", "");
  parse_edited([](Json& j) { table_named(j, "CL_0")["variance"][2] = 0.5; }, "checksum mismatch", "");
}

TEST(AeroIo, RejectsAChecksumMismatch) {
  expect_rejected([](Json& j) { j["checksum"]["value"] = std::string(64, '0'); }, "checksum mismatch", "");
  expect_rejected([](Json& j) { j["database"]["version"] = "0.2"; }, "checksum mismatch", "");
  expect_rejected([](Json& j) { j["checksum"]["algorithm"] = "crc32"; }, "unknown checksum algorithm 'crc32'",
                  "");
}

TEST(AeroIo, ChecksumDetectsAOneDigitChange) {
  const std::string text = serialize_aerodb(make_test_db());
  // Change one digit of one data value of one table.
  const auto data = text.find("\"data\"", text.find("\"Cl_dr\""));
  const auto digit = text.find_first_of("123456789", data);
  std::string edited = text;
  edited[digit] = edited[digit] == '9' ? '1' : static_cast<char>(edited[digit] + 1);
  ASSERT_NE(edited, text);
  try {
    (void)parse_aerodb(edited, "edited.json");
    FAIL() << "one-digit change not detected";
  } catch (const AeroDbError& e) {
    EXPECT_NE(e.reason().find("checksum mismatch"), std::string::npos) << e.what();
  }
}

TEST(AeroIo, RejectsSchemaViolations) {
  expect_rejected([](Json& j) { table_named(j, "CL_q")["name"] = "CL_x"; }, "unknown table name", "CL_x");
  expect_rejected([](Json& j) { j["tables"].push_back(table_named(j, "CD_0")); }, "table appears twice",
                  "CD_0");
  expect_rejected([](Json& j) { table_named(j, "Cl_r")["name"] = "CL_r"; },
                  "term 'r' is not part of the buildup", "CL_r");
  expect_rejected([](Json& j) { table_named(j, "CL_q")["axes"][0]["name"] = "beta"; },
                  "axis 'beta' is not allowed for term 'q'", "CL_q");
  expect_rejected([](Json& j) { table_named(j, "CL_0")["axes"][0]["unit"] = "deg"; },
                  "axis 'alpha' has unit 'deg'; this format stores it in 'rad'", "CL_0");
  expect_rejected([](Json& j) { table_named(j, "CL_0")["axes"][0]["name"] = "gamma"; },
                  "unknown axis 'gamma'", "CL_0");
  expect_rejected([](Json& j) { table_named(j, "CL_0")["interpolation"] = "cubic"; },
                  "unknown interpolation 'cubic'", "CL_0");
  expect_rejected([](Json& j) { table_named(j, "CL_0")["dta"] = 1; }, "unknown key 'dta'", "CL_0");
  expect_rejected([](Json& j) { j.erase("reference"); }, "missing key 'reference'", "");
  expect_rejected([](Json& j) { j["reference"]["area_m2"] = -1.0; }, "reference area must be a positive", "");
  expect_rejected(
      [](Json& j) {
        j["reference"]["moment_reference_point_m"] = {0.0, 0.0};
      },
      "must have 3", "");
  expect_rejected([](Json& j) { j["database"]["id"] = ""; }, "database id must not be empty", "");
  expect_rejected([](Json& j) { table_named(j, "CL_de")["axes"].erase(2); }, "shape mismatch", "CL_de");
  expect_rejected([](Json&) {}, "not valid JSON", "",
                  [](std::string t) { return t.substr(0, t.size() / 2); });
}

TEST(AeroIo, UnwritablePathIsATypedError) {
  EXPECT_THROW(write_aerodb(make_test_db(), "/proc/vdt_aero_cannot_write/x.json"), AeroDbError);
}

TEST(AeroIo, MissingFileNamesThePath) {
  try {
    (void)read_aerodb("/nonexistent/dir/kp2.json");
    FAIL();
  } catch (const AeroDbError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/kp2.json");
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
}

// The format is meant to be written by other tools: the reference Python writer in libs/aero/tools must
// produce a file this reader accepts, checksum included.
TEST(AeroIo, ReadsAFileWrittenByThePythonReferenceWriter) {
  if (std::system("python3 -c 'import hashlib, json, struct' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "python3 not available";
  }
  const auto dir = std::filesystem::temp_directory_path() / ("vdt_aero_py_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "from_python.json";
  const std::string script = std::string(VDT_SOURCE_DIR) + "/libs/aero/tools/aerodb_writer.py";
  const std::string command = "python3 '" + script + "' --example '" + path.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const AeroDb db = read_aerodb(path);
  EXPECT_EQ(db.info().id, "python-example");
  // The example writes CL_0 = 0.2 + 4 alpha on a 1-D alpha axis and CL_q = 5 (constant on alpha).
  AeroQuery q;
  q.alpha = 0.05;
  q.q_hat = 0.01;
  EXPECT_NEAR(db.evaluate(q).CL, 0.2 + 4.0 * 0.05 + 5.0 * 0.01, 1e-12);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vdt::aero
