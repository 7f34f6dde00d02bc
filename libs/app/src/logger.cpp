#include "vdt/app/logger.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <stdexcept>

namespace vdt::app {
namespace {

spdlog::level::level_enum to_spd(LogLevel l) {
  switch (l) {
    case LogLevel::Trace: return spdlog::level::trace;
    case LogLevel::Debug: return spdlog::level::debug;
    case LogLevel::Info: return spdlog::level::info;
    case LogLevel::Warn: return spdlog::level::warn;
    case LogLevel::Error: return spdlog::level::err;
    case LogLevel::Critical: return spdlog::level::critical;
    case LogLevel::Off: return spdlog::level::off;
  }
  return spdlog::level::info;
}

std::string_view level_word(LogLevel l) {
  switch (l) {
    case LogLevel::Trace: return "trace";
    case LogLevel::Debug: return "debug";
    case LogLevel::Info: return "info";
    case LogLevel::Warn: return "warn";
    case LogLevel::Error: return "error";
    case LogLevel::Critical: return "critical";
    case LogLevel::Off: return "off";
  }
  return "info";
}

void append_json_string(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

bool needs_quotes(std::string_view s) {
  if (s.empty()) return true;
  for (char c : s)
    if (c == ' ' || c == '"' || c == '=' || static_cast<unsigned char>(c) < 0x20) return true;
  return false;
}

std::string iso_time_now() {
  using namespace std::chrono;
  auto now = system_clock::now();
  auto secs = time_point_cast<seconds>(now);
  auto ms = duration_cast<milliseconds>(now - secs).count();
  std::time_t t = system_clock::to_time_t(secs);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

}  // namespace

LogLevel parse_log_level(std::string_view w) {
  for (auto l : {LogLevel::Trace, LogLevel::Debug, LogLevel::Info, LogLevel::Warn, LogLevel::Error,
                 LogLevel::Critical, LogLevel::Off})
    if (level_word(l) == w) return l;
  throw std::invalid_argument("unknown log level '" + std::string(w) +
                              "' (expected trace, debug, info, warn, error, critical or off)");
}

LogFormat parse_log_format(std::string_view w) {
  if (w == "text") return LogFormat::Text;
  if (w == "json") return LogFormat::Json;
  throw std::invalid_argument("unknown log format '" + std::string(w) + "' (expected text or json)");
}

Logger::Logger(std::string service, LogLevel level, LogFormat format)
    : service_(std::move(service)),
      level_(level),
      format_(format),
      // Logs go to stderr so that a program's stdout (vdt echo, reports) stays clean data.
      sink_(std::make_shared<spdlog::logger>(service_, std::make_shared<spdlog::sinks::stderr_sink_mt>())) {
  sink_->set_pattern("%v");
  sink_->set_level(to_spd(level));
  sink_->flush_on(spdlog::level::warn);
}

Logger::~Logger() { flush(); }

void Logger::flush() const { sink_->flush(); }

void Logger::log(LogLevel level, std::string_view event, std::initializer_list<Field> fields) const {
  if (!enabled(level) || level == LogLevel::Off) return;
  std::string line;
  if (format_ == LogFormat::Json) {
    line = "{\"time\":";
    append_json_string(line, iso_time_now());
    line += ",\"level\":";
    append_json_string(line, level_word(level));
    line += ",\"service\":";
    append_json_string(line, service_);
    line += ",\"event\":";
    append_json_string(line, event);
    for (const auto& f : fields) {
      line += ',';
      append_json_string(line, f.key);
      line += ':';
      if (f.literal)
        line += f.value;
      else
        append_json_string(line, f.value);
    }
    line += '}';
  } else {
    line = iso_time_now() + " " + std::string(level_word(level)) + " " + service_ + " " + std::string(event);
    for (const auto& f : fields) {
      line += ' ' + f.key + '=';
      if (!f.literal && needs_quotes(f.value))
        append_json_string(line, f.value);
      else
        line += f.value;
    }
  }
  sink_->log(to_spd(level), "{}", line);
}

}  // namespace vdt::app
