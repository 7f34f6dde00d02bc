#include <gtest/gtest.h>

#include <numbers>

#include "vdt/config/config.hpp"

using vdt::config::ConfigError;
using vdt::config::Document;

namespace {

// Runs f and returns the ConfigError it throws; fails the test if it throws nothing.
template <class F>
ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return ConfigError("", 0, 0, "", "");
}

}  // namespace

TEST(Config, ReadsTypedValues) {
  auto doc = Document::parse("rate_hz: 100\nname: kp2-1\nenabled: true\ngains: [1.5, 2, 3e-1]\n", "t.yaml");
  auto root = doc.root();
  EXPECT_EQ(root.get<int>("rate_hz"), 100);
  EXPECT_EQ(root.get<std::string>("name"), "kp2-1");
  EXPECT_TRUE(root.get<bool>("enabled"));
  EXPECT_EQ(root.get<std::vector<double>>("gains"), (std::vector<double>{1.5, 2.0, 0.3}));
  EXPECT_EQ(root.get<double>("missing", 7.5), 7.5);
  EXPECT_NO_THROW(doc.reject_unknown_keys());
}

TEST(Config, SyntaxErrorNamesFileAndLine) {
  auto e = error_of([] { Document::parse("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml"); });
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_GT(e.line(), 1);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
}

TEST(Config, MissingKeyNamesThePath) {
  auto doc = Document::parse("vehicle:\n  mass_kg: 11.8\n", "v.yaml");
  auto e = error_of([&] { doc.root().child("vehicle").get<double>("inertia"); });
  EXPECT_EQ(e.key(), "vehicle");
  EXPECT_NE(e.reason().find("missing required key 'inertia'"), std::string::npos);
  EXPECT_EQ(e.line(), 2);
}

TEST(Config, WrongTypeNamesKeyLineAndValue) {
  auto doc = Document::parse("vehicle:\n  mass_kg: heavy\n", "v.yaml");
  auto e = error_of([&] { doc.root().child("vehicle").get<double>("mass_kg"); });
  EXPECT_EQ(e.key(), "vehicle.mass_kg");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.reason().find("'heavy'"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("v.yaml:2:"), std::string::npos);
}

// YAML allows a list or a mapping as a key; ours never has one. Found by the scenario-file fuzz corpus:
// "{kind: takeoff,[3, 0, 0], duration_s: 8}" made yaml-cpp's BadConversion escape instead of a ConfigError.
TEST(Config, AKeyThatIsAListOrAMappingIsRefusedAtItsPlace) {
  auto doc = Document::parse("steps:\n  - {kind: takeoff,[3, 0, 0], duration_s: 8}\n", "s.yaml");
  const auto step = doc.root().child("steps").elements().at(0);
  auto e = error_of([&] { (void)step.get<double>("duration_s"); });  // looked up past the list key
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.reason().find("a key must be a plain word"), std::string::npos) << e.what();
  auto keys = error_of([&] { (void)step.keys(); });
  EXPECT_EQ(keys.line(), 2);
  auto nested = Document::parse("a:\n  {x: 1}: 2\n", "n.yaml");
  (void)nested.root().find("a");  // read, so the check of unknown keys looks inside it
  auto unknown = error_of([&] { nested.reject_unknown_keys(); });
  EXPECT_EQ(unknown.line(), 2);
  EXPECT_NE(unknown.reason().find("a key must be a plain word"), std::string::npos) << unknown.what();
}

TEST(Config, RejectsNonFiniteAndTrailingGarbage) {
  auto doc = Document::parse("a: .nan\nb: 12abc\nc: 1.5\n", "v.yaml");
  EXPECT_THROW(doc.root().get<double>("a"), ConfigError);
  EXPECT_THROW(doc.root().get<double>("b"), ConfigError);
  EXPECT_THROW(doc.root().get<int>("c"), ConfigError);
}

TEST(Config, RangeAndChoice) {
  auto doc = Document::parse("rate_hz: 5000\nmode: fast\ntilt_deg: 45\n", "v.yaml");
  auto root = doc.root();
  auto e = error_of([&] { root.get_in("rate_hz", 1, 1000); });
  EXPECT_NE(e.reason().find("outside [1, 1000]"), std::string::npos);
  auto c = error_of([&] { root.get_choice("mode", {"realtime", "lockstep"}); });
  EXPECT_NE(c.reason().find("not one of: realtime, lockstep"), std::string::npos);
  EXPECT_DOUBLE_EQ(root.get_degrees("tilt_deg", 0, 90), std::numbers::pi / 4);
}

TEST(Config, UnknownKeysAreReportedWithTheirLines) {
  auto doc = Document::parse("rate_hz: 100\nrate_Hz: 50\nvehicle:\n  mass_kg: 1\n  masss_kg: 2\n", "v.yaml");
  auto root = doc.root();
  root.get<int>("rate_hz");
  root.child("vehicle").get<double>("mass_kg");
  auto unknown = doc.unknown_keys();
  ASSERT_EQ(unknown.size(), 2u);
  EXPECT_EQ(unknown[0], "rate_Hz (line 2)");
  EXPECT_EQ(unknown[1], "vehicle.masss_kg (line 5)");
  auto e = error_of([&] { doc.reject_unknown_keys(); });
  EXPECT_NE(e.reason().find("rate_Hz (line 2), vehicle.masss_kg (line 5)"), std::string::npos);
}

TEST(Config, AcceptedSubtreesAreNotUnknown) {
  auto doc = Document::parse("metadata:\n  anything: 1\n  goes: [2]\n", "v.yaml");
  doc.root().child("metadata").accept_any();
  EXPECT_TRUE(doc.unknown_keys().empty());
}

TEST(Config, ListElementsAreTracked) {
  auto doc = Document::parse("vehicles:\n  - id: a\n    x: 1\n  - id: b\n    y: 2\n", "v.yaml");
  for (const auto& v : doc.root().child("vehicles").elements()) v.get<std::string>("id");
  auto unknown = doc.unknown_keys();
  ASSERT_EQ(unknown.size(), 2u);
  EXPECT_EQ(unknown[0], "vehicles[0].x (line 3)");
}

TEST(Config, MissingFileIsAnError) {
  auto e = error_of([] { Document::load_file("/nonexistent/vdt.yaml"); });
  EXPECT_EQ(e.reason(), "cannot open the file");
}

TEST(Config, TopLevelMustBeAMapping) {
  EXPECT_THROW(Document::parse("- 1\n- 2\n", "list.yaml"), ConfigError);
  EXPECT_NO_THROW(Document::parse("", "empty.yaml"));
}
