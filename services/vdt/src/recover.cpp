// vdt recover IN OUT: turns a recording cut by a crash (kill -9, power loss) into a valid indexed MCAP file,
// keeping every complete chunk, and says what was kept and what was lost.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/recover.hpp"
#include "vdt/recorder/config.hpp"

namespace vdt::cli {
namespace {

struct RecoverOptions {
  std::string input;
  std::string output;
  std::string compression;
  bool force = false;
};

std::string span_text(const std::optional<mcap::TimeRange>& r) {
  if (!r) return "none";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.3f s (log time %llu .. %llu ns)",
                static_cast<double>(r->end - r->start) * 1e-9, static_cast<unsigned long long>(r->start),
                static_cast<unsigned long long>(r->end));
  return buf;
}

int recover(const RecoverOptions& o) {
  if (o.input == o.output)
    throw std::invalid_argument("vdt recover: OUT must differ from IN (" + o.input + ")");
  if (!o.force && std::filesystem::exists(o.output))
    throw std::invalid_argument("vdt recover: " + o.output + " exists; use --force to overwrite it");
  mcap::RecoverOptions ro;
  if (!o.compression.empty()) {
    mcap::WriterOptions w;
    w.compression = recorder::parse_compression(o.compression);
    ro.writer = w;
  }
  const auto r = mcap::recover(o.input, o.output, ro);
  mcap::Reader check(o.output);
  check.verify();  // the output must be a valid file whatever the input was
  std::cout << "recovered " << o.input << " -> " << o.output << "\n"
            << "  input:  " << r.input_bytes << " bytes, "
            << (r.input_was_complete ? "complete" : "cut (no footer)")
            << (r.stop_reason.empty() ? "" : "; scan stopped: " + r.stop_reason) << "\n"
            << "  kept:   " << r.messages_kept << " messages in " << r.chunks_kept << " chunks, " << r.schemas
            << " schemas, " << r.channels << " channels, " << r.metadata_kept << " metadata, "
            << r.attachments_kept << " attachments; " << r.bytes_kept << " bytes; time span "
            << span_text(r.kept_time) << "\n"
            << "  lost:   " << r.messages_lost << " messages (at least) in " << r.chunks_dropped
            << " chunks; " << r.bytes_lost << " bytes; time span " << span_text(r.lost_time) << "\n"
            << "  output: " << check.statistics().message_count << " messages, verified\n";
  return 0;
}

}  // namespace

void register_recover(CLI::App& root, Shared& shared) {
  auto o = std::make_shared<RecoverOptions>();
  auto* cmd =
      root.add_subcommand("recover", "make a valid MCAP file out of a cut recording; report what was lost");
  cmd->add_option("input", o->input, "the cut recording")->required()->check(CLI::ExistingFile);
  cmd->add_option("output", o->output, "the recovered file to write")->required();
  cmd->add_option("--compression", o->compression, "zstd | lz4 | none (default: as the input)");
  cmd->add_flag("--force", o->force, "overwrite OUT if it exists");
  cmd->callback([&shared, o] { shared.exit_code = recover(*o); });
}

}  // namespace vdt::cli
