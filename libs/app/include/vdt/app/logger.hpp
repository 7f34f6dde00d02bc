// Structured logging: every line is an event name plus key=value fields, as text for people or as JSON lines
// for machines (--log-format). Thread-safe; one Logger per process, passed to what needs it.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace spdlog {
class logger;
}

namespace vdt::app {

enum class LogLevel { Trace, Debug, Info, Warn, Error, Critical, Off };
enum class LogFormat { Text, Json };

LogLevel parse_log_level(std::string_view word);  // throws std::invalid_argument naming the word
LogFormat parse_log_format(std::string_view word);

// A field value is kept as text, with whether it is a number so JSON can write it unquoted.
struct Field {
  Field(std::string_view k, std::string_view v) : key(k), value(v) {}
  Field(std::string_view k, const char* v) : key(k), value(v) {}
  Field(std::string_view k, const std::string& v) : key(k), value(v) {}
  Field(std::string_view k, bool v) : key(k), value(v ? "true" : "false"), literal(true) {}
  template <class N>
    requires std::is_arithmetic_v<N>
  Field(std::string_view k, N v) : key(k), value(std::to_string(v)), literal(true) {}

  std::string key;
  std::string value;
  bool literal = false;
};

class Logger {
 public:
  Logger(std::string service, LogLevel level, LogFormat format);
  ~Logger();
  Logger(const Logger&) = delete;
  Logger& operator=(const Logger&) = delete;

  void log(LogLevel level, std::string_view event, std::initializer_list<Field> fields = {}) const;
  void trace(std::string_view event, std::initializer_list<Field> fields = {}) const {
    log(LogLevel::Trace, event, fields);
  }
  void debug(std::string_view event, std::initializer_list<Field> fields = {}) const {
    log(LogLevel::Debug, event, fields);
  }
  void info(std::string_view event, std::initializer_list<Field> fields = {}) const {
    log(LogLevel::Info, event, fields);
  }
  void warn(std::string_view event, std::initializer_list<Field> fields = {}) const {
    log(LogLevel::Warn, event, fields);
  }
  void error(std::string_view event, std::initializer_list<Field> fields = {}) const {
    log(LogLevel::Error, event, fields);
  }

  bool enabled(LogLevel level) const { return level >= level_; }
  void flush() const;

 private:
  std::string service_;
  LogLevel level_;
  LogFormat format_;
  std::shared_ptr<spdlog::logger> sink_;
};

}  // namespace vdt::app
