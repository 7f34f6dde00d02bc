// Deterministic fuzz runs in the regular suite for the parsers of parser_checks.hpp: seeds that are valid
// inputs (an MCAP recording written here, an AeroDB, the shipped YAML configuration and scenario files), and
// seeded mutations of them (bit flips, random bytes, length fields set to huge values, cuts, inserted,
// duplicated and deleted slices, splices, YAML punctuation), each through the same invariant checks as the
// libFuzzer targets. The seeds are checked to be accepted, so the mutations start from inputs that reach
// deep into each parser.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "aero_test_db.hpp"
#include "parser_checks.hpp"
#include "scenario_config.hpp"
#include "vdt/aero/aerodb_io.hpp"
#include "vdt/config/config.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/writer.hpp"

namespace vdt::fuzz {
namespace {

namespace fs = std::filesystem;
using Input = std::vector<std::uint8_t>;
const fs::path kSource = VDT_SOURCE_DIR;

Input read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
Input bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

std::vector<Input> yaml_files(const std::vector<fs::path>& dirs) {
  std::vector<Input> out;
  for (const auto& d : dirs) {
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.path().extension() == ".yaml") out.push_back(read_bytes(e.path()));
    }
  }
  return out;
}

// A recording like the recorder's: two channels, several zstd chunks, metadata and an attachment.
Input mcap_seed(mcap::Compression compression) {
  const fs::path p = fs::temp_directory_path() / ("fuzz-seed-" + std::to_string(::getpid()) + ".mcap");
  mcap::WriterOptions o;
  o.profile = "vdt";
  o.compression = compression;
  o.chunk_size = 2048;
  {
    mcap::Writer w(p.string(), o);
    const auto schema = w.add_schema("vdt::msg::VehicleState", "omgidl", std::string_view("struct VehicleState { double x; };"));
    const auto a = w.add_channel(schema, "vdt/twin/vehicle_state", "cdr", {{"qos", "stream"}});
    const auto b = w.add_channel(schema, "vdt/physical/vehicle_state", "cdr");
    w.write_metadata({"vdt.recorder.run", {{"host", "fuzz"}, {"pid", "1"}}});
    std::vector<std::uint8_t> data(64);
    for (std::uint32_t i = 0; i < 200; ++i) {
      for (std::size_t k = 0; k < data.size(); ++k) data[k] = static_cast<std::uint8_t>(i * 7 + k);
      w.write(i % 3 == 0 ? b : a, 1'000'000'000ULL + i * 10'000'000ULL, 999'000'000ULL + i * 10'000'000ULL, data);
    }
    mcap::Attachment att;
    att.name = "notes.txt";
    att.media_type = "text/plain";
    att.data = {'h', 'i'};
    w.write_attachment(att);
    w.close();
  }
  Input bytes = read_bytes(p);
  fs::remove(p);
  return bytes;
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed, bool text) : rng_(seed), text_(text) {}

  Input mutate(const std::vector<Input>& seeds) {
    Input in = seeds[pick(seeds.size())];
    const int rounds = 1 + static_cast<int>(pick(4));
    for (int r = 0; r < rounds; ++r) step(in, seeds);
    return in;
  }

 private:
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

  void step(Input& in, const std::vector<Input>& seeds) {
    const std::size_t at = pick(in.size() + 1);
    switch (pick(text_ ? 9 : 8)) {
      case 0:  // flip a bit
        if (!in.empty()) in[pick(in.size())] ^= static_cast<std::uint8_t>(1U << pick(8));
        break;
      case 1:  // a random byte
        if (!in.empty()) in[pick(in.size())] = static_cast<std::uint8_t>(rng_());
        break;
      case 2:  // a length field gone wild: 4 or 8 bytes of 0xFF / 0x7F
        for (std::size_t k = 0; k < (pick(2) ? 4U : 8U) && at + k < in.size(); ++k) {
          in[at + k] = pick(2) ? 0xFF : 0x7F;
        }
        break;
      case 3:  // cut
        in.resize(at);
        break;
      case 4: {  // insert random bytes
        Input junk(1 + pick(16));
        for (auto& b : junk) b = static_cast<std::uint8_t>(rng_());
        in.insert(in.begin() + static_cast<std::ptrdiff_t>(at), junk.begin(), junk.end());
        break;
      }
      case 5: {  // duplicate a slice
        if (in.empty()) break;
        const std::size_t from = pick(in.size()), len = 1 + pick(std::min<std::size_t>(256, in.size() - from));
        const Input slice(in.begin() + static_cast<std::ptrdiff_t>(from), in.begin() + static_cast<std::ptrdiff_t>(from + len));
        in.insert(in.begin() + static_cast<std::ptrdiff_t>(at), slice.begin(), slice.end());
        break;
      }
      case 6: {  // delete a slice
        if (in.empty()) break;
        const std::size_t from = pick(in.size()), len = 1 + pick(std::min<std::size_t>(256, in.size() - from));
        in.erase(in.begin() + static_cast<std::ptrdiff_t>(from), in.begin() + static_cast<std::ptrdiff_t>(from + len));
        break;
      }
      case 7: {  // splice with another seed
        const Input& other = seeds[pick(seeds.size())];
        const std::size_t from = pick(other.size() + 1);
        in.resize(at);
        in.insert(in.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
      case 8: {  // YAML punctuation, anchors, tags, tabs, directives
        static const char* kTokens[] = {"{", "}", "[", "]", ": ", "- ", "&a ", "*a", "*b", "!!binary ", "!!map ",
                                        "\t", "\n", "---\n", "...\n", "\"", "'", "%YAML 1.2\n", "<<: *a\n",
                                        "? ", "|\n", ">-\n", "#", "~", "1e999", "-.inf", ".nan", "0x7FFFFFFFFFFFFFFF"};
        const std::string t = kTokens[pick(std::size(kTokens))];
        in.insert(in.begin() + static_cast<std::ptrdiff_t>(at), t.begin(), t.end());
        break;
      }
    }
  }

  std::mt19937_64 rng_;
  bool text_;
};

// VDT_FUZZ_SEED_DIR set: the seeds are also written to <dir>/<target>/ for the libFuzzer long run
// (tests/fuzz/long-run.sh), which otherwise has to find the MCAP magic and the AeroDB's JSON by itself.
void export_seeds(const char* name, const std::vector<Input>& seeds) {
  const char* dir = std::getenv("VDT_FUZZ_SEED_DIR");
  if (!dir) return;
  const fs::path d = fs::path(dir) / name;
  fs::create_directories(d);
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    std::ofstream(d / ("seed-" + std::to_string(i)), std::ios::binary)
        .write(reinterpret_cast<const char*>(seeds[i].data()), static_cast<std::streamsize>(seeds[i].size()));
  }
}

template <class Check>
void run_corpus(const char* name, const std::vector<Input>& seeds, Check check, int count, bool text,
                std::uint64_t seed) {
  ASSERT_FALSE(seeds.empty()) << name;
  export_seeds(name, seeds);
  for (const Input& s : seeds) {
    const auto problem = check(Bytes(s));
    ASSERT_FALSE(problem) << name << " seed: " << *problem;
  }
  Mutator m(seed, text);
  for (int i = 0; i < count; ++i) {
    const Input in = m.mutate(seeds);
    const auto problem = check(Bytes(in));
    if (problem) {
      const fs::path keep = fs::temp_directory_path() / (std::string(name) + "-crash-" + std::to_string(i));
      std::ofstream(keep, std::ios::binary).write(reinterpret_cast<const char*>(in.data()),
                                                  static_cast<std::streamsize>(in.size()));
      FAIL() << name << " input #" << i << " (" << in.size() << " bytes, saved as " << keep << "): " << *problem;
    }
  }
}

TEST(ParserFuzzCorpus, McapReader) {
  const std::vector<Input> seeds{mcap_seed(mcap::Compression::kZstd), mcap_seed(mcap::Compression::kNone),
                                 mcap_seed(mcap::Compression::kLz4)};
  for (const Input& s : seeds) {  // the seeds read back whole
    const fs::path p = fs::temp_directory_path() / ("fuzz-seed-check-" + std::to_string(::getpid()) + ".mcap");
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(s.data()), static_cast<std::streamsize>(s.size()));
    EXPECT_EQ(mcap::Reader(p.string()).read_messages().size(), 200U);
    fs::remove(p);
  }
  run_corpus("mcap_reader", seeds, check_mcap_reader, 3000, false, 1);
}

TEST(ParserFuzzCorpus, McapRecover) {
  const Input full = mcap_seed(mcap::Compression::kZstd);
  std::vector<Input> seeds{full, Input(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(full.size() / 2)),
                           mcap_seed(mcap::Compression::kNone)};
  run_corpus("mcap_recover", seeds, check_mcap_recover, 1500, false, 2);
}

TEST(ParserFuzzCorpus, AeroDb) {
  const std::vector<Input> seeds{bytes_of(aero::serialize_aerodb(aero::test::make_test_db()))};
  EXPECT_NO_THROW((void)aero::parse_aerodb(std::string(seeds[0].begin(), seeds[0].end()), "seed"));
  run_corpus("aerodb", seeds, check_aerodb, 400, true, 3);
}

TEST(ParserFuzzCorpus, YamlConfig) {
  const std::vector<Input> seeds =
      yaml_files({kSource / "config", kSource / "config" / "scenarios", kSource / "config" / "vehicles"});
  EXPECT_GT(seeds.size(), 10U);
  for (const Input& s : seeds) EXPECT_NO_THROW((void)config::Document::parse(std::string(s.begin(), s.end()), "seed"));
  run_corpus("yaml_config", seeds, check_yaml_config, 4000, true, 4);
}

TEST(ParserFuzzCorpus, ScenarioFile) {
  const std::vector<Input> seeds = yaml_files({kSource / "config" / "scenarios"});
  for (const Input& s : seeds) {  // the shipped scenarios are accepted
    auto doc = config::Document::parse(std::string(s.begin(), s.end()), "seed");
    EXPECT_NO_THROW((void)scenario::read_scenario(doc.root()));
  }
  run_corpus("scenario_file", seeds, check_scenario_file, 3000, true, 5);
}

}  // namespace
}  // namespace vdt::fuzz
