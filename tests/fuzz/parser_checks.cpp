#include "parser_checks.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string_view>

#include "scenario_config.hpp"
#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero/error.hpp"
#include "vdt/config/config.hpp"
#include "vdt/mcap/error.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/recover.hpp"

namespace vdt::fuzz {
namespace {

// The MCAP code reads files: one scratch file per process (and per purpose), rewritten for each input.
std::filesystem::path scratch(const char* what) {
  const char* dir = std::getenv("VDT_FUZZ_SCRATCH");
  const std::filesystem::path base = dir ? dir : std::filesystem::temp_directory_path();
  return base / ("vdt-fuzz-" + std::to_string(::getpid()) + "-" + what + ".mcap");
}

void write_file(const std::filesystem::path& p, Bytes input) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(input.data()), static_cast<std::streamsize>(input.size()));
}

std::string_view text_of(Bytes input) {
  return {reinterpret_cast<const char*>(input.data()), input.size()};
}

std::string escaped(const std::exception& e, const char* where) {
  return std::string(where) + ": an exception other than the parser's typed error escaped: " + e.what();
}

// Reads everything a reader offers; McapError is the only allowed refusal.
std::optional<std::string> read_all(const std::string& path, const char* where) {
  try {
    mcap::Reader r(path);
    (void)r.header();
    (void)r.statistics();
    (void)r.metadata();
    (void)r.attachments();
    std::uint64_t n = 0;
    r.for_each_message({}, [&](const mcap::MessageView&) { ++n; });
    r.verify();
  } catch (const mcap::McapError&) {
    return std::nullopt;
  } catch (const std::exception& e) {
    return escaped(e, where);
  }
  return std::nullopt;
}

// Every key of an accepted document can be read as text or walked. Only the first few refusals of a document
// are provoked: each builds its message and unwinds, and documents of thousands of nulls (",,,,") had the YAML
// target spend a third of its time there, at a quarter of its rate.
constexpr int kRefusalsPerDocument = 16;

void walk(const config::Node& n, int depth, int& refusals) {
  if (depth > 64) return;
  if (n.is_map()) {
    for (const auto& k : n.keys()) walk(n.child(k), depth + 1, refusals);
  } else if (n.is_sequence()) {
    for (const auto& e : n.elements()) walk(e, depth + 1, refusals);
  } else if (refusals < kRefusalsPerDocument) {
    try {
      (void)n.as<std::string>();
    } catch (const config::ConfigError&) {
      ++refusals;  // a null or other non-scalar: refused with a typed error, as it should be
    }
  }
}

}  // namespace

std::optional<std::string> check_mcap_reader(Bytes input) {
  const auto path = scratch("read");
  write_file(path, input);
  return read_all(path.string(), "mcap::Reader");
}

std::optional<std::string> check_mcap_recover(Bytes input) {
  const auto in = scratch("cut"), out = scratch("recovered");
  write_file(in, input);
  std::filesystem::remove(out);
  // Chunks of 64 KiB in the recovered copy, not the default 1 MiB: the writer reserves a chunk's buffer up
  // front, and under ASan allocating, poisoning and quarantining 1 MiB per input took half of each run.
  mcap::RecoverOptions options;
  options.writer.emplace();
  options.writer->chunk_size = 64 * 1024;
  mcap::RecoveryReport report;
  try {
    report = mcap::recover(in.string(), out.string(), options);
  } catch (const mcap::McapError&) {
    return std::nullopt;  // not an MCAP file at all (no magic): refused, nothing written
  } catch (const std::exception& e) {
    return escaped(e, "mcap::recover");
  }
  // What recover wrote must be a valid, complete file holding exactly the messages it reports as kept.
  try {
    mcap::Reader r(out.string());
    r.verify();
    std::uint64_t n = 0;
    r.for_each_message({}, [&](const mcap::MessageView&) { ++n; });
    if (n != report.messages_kept) {
      return "recover reported " + std::to_string(report.messages_kept) + " messages kept, the output holds " +
             std::to_string(n);
    }
    if (report.bytes_kept > report.input_bytes) return std::string("recover kept more bytes than it was given");
  } catch (const std::exception& e) {
    return std::string("the recovered file does not read back: ") + e.what();
  }
  return std::nullopt;
}

std::optional<std::string> check_aerodb(Bytes input) {
  try {
    const aero::AeroDb db = aero::parse_aerodb(text_of(input), "fuzz");
    // Accepted: it must survive its own round trip.
    const aero::AeroDb again = aero::parse_aerodb(aero::serialize_aerodb(db), "fuzz round trip");
    if (aero::content_checksum(again) != aero::content_checksum(db)) {
      return std::string("an accepted AeroDB does not round-trip to the same content");
    }
  } catch (const aero::AeroDbError&) {
    return std::nullopt;
  } catch (const std::exception& e) {
    return escaped(e, "aero::parse_aerodb");
  }
  return std::nullopt;
}

std::optional<std::string> check_yaml_config(Bytes input) {
  try {
    auto doc = config::Document::parse(std::string(text_of(input)), "fuzz.yaml");
    int refusals = 0;
    walk(doc.root(), 0, refusals);
  } catch (const config::ConfigError&) {
    return std::nullopt;
  } catch (const std::exception& e) {
    return escaped(e, "config::Document::parse");
  }
  return std::nullopt;
}

std::optional<std::string> check_scenario_file(Bytes input) {
  try {
    auto doc = config::Document::parse(std::string(text_of(input)), "fuzz-scenario.yaml");
    (void)scenario::read_scenario(doc.root());
    doc.reject_unknown_keys();
  } catch (const config::ConfigError&) {
    return std::nullopt;
  } catch (const std::exception& e) {
    return escaped(e, "scenario::read_scenario");
  }
  return std::nullopt;
}

}  // namespace vdt::fuzz
