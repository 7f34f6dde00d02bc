// vdt export FILE --csv DIR | --sqlite FILE.db: every decodable topic of a recording as a table, one row per
// sample: log_time, publish_time, then the sample's fields flattened (position_ned_m.x,
// actuators.rotor_throttle[0], enums as names). CSV: one file per topic; SQLite: one typed table per topic.
#include <sqlite3.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "vdt/recorder/cdr.hpp"
#include "vdt/recorder/decode.hpp"
#include "vdt/recorder/glob.hpp"

namespace vdt::cli {
namespace {

namespace flat = msg::flat;

struct ExportOptions {
  std::string file;
  std::string csv_dir;
  std::string sqlite_file;
  std::vector<std::string> topics;
  bool force = false;
};

// vdt/twin/vehicle_state -> vdt_twin_vehicle_state: a file and table name without quoting surprises.
std::string table_name(const std::string& topic) {
  std::string s = topic;
  for (auto& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  return s;
}

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos && (s.empty() || (s.front() != ' ' && s.back() != ' ')))
    return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_cell(const flat::Value& v) {
  if (auto d = std::get_if<double>(&v)) {
    if (!std::isfinite(*d)) return std::isnan(*d) ? "nan" : (*d > 0 ? "inf" : "-inf");
    char buf[40];
    auto r = std::to_chars(buf, buf + sizeof buf, *d);  // shortest text that reads back to the same double
    return std::string(buf, r.ptr);
  }
  if (auto i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (auto u = std::get_if<uint64_t>(&v)) return std::to_string(*u);
  return csv_quote(std::get<std::string>(v));
}

// A table writer per output format; rows arrive topic by topic interleaved, in log-time order.
class TableSink {
 public:
  virtual ~TableSink() = default;
  virtual void begin(const recorder::DecodedChannel& c) = 0;
  virtual void row(const recorder::DecodedChannel& c, uint64_t log_time, uint64_t publish_time,
                   const std::vector<flat::Value>& cells) = 0;
  virtual void finish() = 0;
};

class CsvSink final : public TableSink {
 public:
  CsvSink(std::filesystem::path dir, bool force) : dir_(std::move(dir)), force_(force) {
    std::filesystem::create_directories(dir_);
  }
  void begin(const recorder::DecodedChannel& c) override {
    const auto path = dir_ / (table_name(c.topic) + ".csv");
    if (!force_ && std::filesystem::exists(path))
      throw std::invalid_argument("vdt export: " + path.string() + " exists; use --force to overwrite it");
    auto& out = files_[c.id];
    out.open(path, std::ios::trunc);
    if (!out) throw std::runtime_error("vdt export: cannot write " + path.string());
    out << "log_time,publish_time";
    for (const auto& col : c.columns) out << ',' << csv_quote(col.name);
    out << '\n';
    paths_[c.id] = path;
  }
  void row(const recorder::DecodedChannel& c, uint64_t log_time, uint64_t publish_time,
           const std::vector<flat::Value>& cells) override {
    auto& out = files_.at(c.id);
    out << log_time << ',' << publish_time;
    for (const auto& v : cells) out << ',' << csv_cell(v);
    out << '\n';
  }
  void finish() override {
    for (auto& [id, f] : files_) {
      f.close();
      if (!f) throw std::runtime_error("vdt export: error writing " + paths_[id].string());
    }
  }

 private:
  std::filesystem::path dir_;
  bool force_;
  std::map<uint16_t, std::ofstream> files_;
  std::map<uint16_t, std::filesystem::path> paths_;
};

class SqliteSink final : public TableSink {
 public:
  SqliteSink(const std::filesystem::path& file, bool force) : file_(file) {
    if (std::filesystem::exists(file)) {
      if (!force)
        throw std::invalid_argument("vdt export: " + file.string() + " exists; use --force to overwrite it");
      std::filesystem::remove(file);
    }
    sqlite3* db = nullptr;
    if (sqlite3_open(file.c_str(), &db) != SQLITE_OK) {
      std::string why = db ? sqlite3_errmsg(db) : "out of memory";
      sqlite3_close(db);
      throw std::runtime_error("vdt export: cannot create " + file.string() + ": " + why);
    }
    db_.reset(db);
    exec("PRAGMA journal_mode=OFF; PRAGMA synchronous=OFF; BEGIN");
  }
  void begin(const recorder::DecodedChannel& c) override {
    const std::string table = "\"" + table_name(c.topic) + "\"";
    std::string create =
        "CREATE TABLE " + table + " (\"log_time\" INTEGER NOT NULL, \"publish_time\" INTEGER";
    std::string insert = "INSERT INTO " + table + " VALUES (?, ?";
    for (const auto& col : c.columns) {
      create += ", \"" + col.name + "\" " + std::string(flat::type_name(col.type));
      insert += ", ?";
    }
    exec(create + ")");
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_.get(), (insert + ")").c_str(), -1, &st, nullptr) != SQLITE_OK)
      fail("preparing the insert into " + table);
    statements_[c.id].reset(st);
  }
  void row(const recorder::DecodedChannel& c, uint64_t log_time, uint64_t publish_time,
           const std::vector<flat::Value>& cells) override {
    sqlite3_stmt* st = statements_.at(c.id).get();
    sqlite3_reset(st);
    sqlite3_bind_int64(st, 1, static_cast<sqlite3_int64>(log_time));
    sqlite3_bind_int64(st, 2, static_cast<sqlite3_int64>(publish_time));
    int i = 3;
    for (const auto& v : cells) {
      if (auto d = std::get_if<double>(&v)) {
        // SQLite has no NaN: NULL says "no number" without corrupting averages.
        if (std::isnan(*d))
          sqlite3_bind_null(st, i);
        else
          sqlite3_bind_double(st, i, *d);
      } else if (auto n = std::get_if<int64_t>(&v)) {
        sqlite3_bind_int64(st, i, *n);
      } else if (auto u = std::get_if<uint64_t>(&v)) {
        // Beyond INT64_MAX: kept exactly as text rather than wrapped negative.
        const std::string text = std::to_string(*u);
        sqlite3_bind_text(st, i, text.c_str(), -1, SQLITE_TRANSIENT);
      } else {
        const auto& s = std::get<std::string>(v);
        sqlite3_bind_text(st, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
      }
      ++i;
    }
    if (sqlite3_step(st) != SQLITE_DONE) fail("inserting into the table of " + c.topic);
  }
  void finish() override {
    statements_.clear();
    exec("COMMIT");
  }

 private:
  struct CloseDb {
    void operator()(sqlite3* db) const { sqlite3_close(db); }
  };
  struct Finalize {
    void operator()(sqlite3_stmt* st) const { sqlite3_finalize(st); }
  };
  [[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error("vdt export: " + file_.string() + ": " + what + ": " +
                             sqlite3_errmsg(db_.get()));
  }
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      std::string why = err ? err : "unknown error";
      sqlite3_free(err);
      throw std::runtime_error("vdt export: " + file_.string() + ": " + why + " (in: " + sql.substr(0, 80) +
                               ")");
    }
  }
  std::filesystem::path file_;
  std::unique_ptr<sqlite3, CloseDb> db_;
  std::map<uint16_t, std::unique_ptr<sqlite3_stmt, Finalize>> statements_;
};

int export_file(const ExportOptions& o) {
  if (o.csv_dir.empty() == o.sqlite_file.empty())
    throw std::invalid_argument("vdt export: give exactly one of --csv DIR or --sqlite FILE.db");
  recorder::TopicSelection selection;
  if (!o.topics.empty()) selection.include = o.topics;
  for (const auto& p : selection.include) recorder::check_pattern(p);

  mcap::Reader reader(o.file);
  std::vector<recorder::ChannelProblem> problems;
  auto channels = recorder::decodable_channels(reader, &problems);
  for (auto it = channels.begin(); it != channels.end();)
    it = selection.selects(it->second.topic) ? std::next(it) : channels.erase(it);
  for (const auto& p : problems)
    if (selection.selects(p.topic))
      std::cerr << "vdt export: skipping " << p.topic << ": " << p.reason << "\n";
  if (channels.empty())
    throw std::invalid_argument("vdt export: " + o.file + " has no decodable topic selected");

  std::unique_ptr<TableSink> sink;
  if (!o.csv_dir.empty())
    sink = std::make_unique<CsvSink>(o.csv_dir, o.force);
  else
    sink = std::make_unique<SqliteSink>(o.sqlite_file, o.force);
  for (const auto& [id, c] : channels) sink->begin(c);

  std::map<uint16_t, uint64_t> rows;
  mcap::MessageFilter filter;
  for (const auto& [id, c] : channels) filter.topics.insert(c.topic);
  reader.for_each_message(filter, [&](const mcap::MessageView& m) {
    const auto it = channels.find(m.channel.id);
    if (it == channels.end()) return;
    try {
      sink->row(it->second, m.log_time, m.publish_time, it->second.decode(m.data));
    } catch (const recorder::CdrError& e) {
      throw std::runtime_error("vdt export: " + o.file + ": " + m.channel.topic + " message at log time " +
                               std::to_string(m.log_time) + ": " + e.what());
    }
    ++rows[m.channel.id];
  });
  sink->finish();
  for (const auto& [id, c] : channels)
    std::cout << c.topic << ": " << rows[id] << " rows, " << c.columns.size() + 2 << " columns -> "
              << (o.csv_dir.empty()
                      ? o.sqlite_file + " table " + table_name(c.topic)
                      : (std::filesystem::path(o.csv_dir) / (table_name(c.topic) + ".csv")).string())
              << "\n";
  return 0;
}

}  // namespace

void register_export(CLI::App& root, Shared& shared) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = root.add_subcommand(
      "export", "export a recording as CSV files or an SQLite database, one table per topic");
  cmd->add_option("file", o->file, "the MCAP recording")->required()->check(CLI::ExistingFile);
  cmd->add_option("--csv", o->csv_dir, "directory for one <topic>.csv per topic");
  cmd->add_option("--sqlite", o->sqlite_file, "SQLite database to create, one table per topic");
  cmd->add_option("--topics", o->topics, "only topics matching these patterns (e.g. 'vdt/*/vehicle_state')");
  cmd->add_flag("--force", o->force, "overwrite existing output");
  cmd->callback([&shared, o] { shared.exit_code = export_file(*o); });
}

}  // namespace vdt::cli
