#include "observer_options.hpp"

#include <cerrno>
#include <cstdlib>
#include <limits>

#include "observer_error.hpp"

namespace vdt::cyclone {
namespace {

long long parse_integer(const std::string& option, const std::string& text, long long min, long long max) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < min || v > max)
    throw ObserverError(option + " '" + text + "': expected an integer in " + std::to_string(min) + ".." +
                        std::to_string(max));
  return v;
}

}  // namespace

std::string usage() {
  return "usage: cyclone_observer --topic NAME --type TYPE [--domain N] [--durability "
         "volatile|transient_local]\n"
         "                        [--depth N] [--count N] [--timeout S] [--publish JSON [--wait-signal]]\n"
         "Observes (or, with --publish, writes --count copies of one sample on) a topic of the AAM-VDT bus through Cyclone "
         "DDS.\n"
         "Prints one JSON line per event: ready, subscription_matched / publication_matched, sample, "
         "written, done.\n"
         "Joins on 127.0.0.1 only unless CYCLONEDDS_URI names another configuration.\n";
}

ObserverOptions parse_options(const std::vector<std::string>& args) {
  ObserverOptions o;
  bool domain_given = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw ObserverError(a + ": missing value");
      return args[++i];
    };
    if (a == "--domain") {
      o.domain = static_cast<int>(parse_integer(a, value(), 0, 232));
      domain_given = true;
    } else if (a == "--topic") {
      o.topic = value();
    } else if (a == "--type") {
      o.type = value();
    } else if (a == "--durability") {
      const auto& v = value();
      if (v == "transient_local")
        o.transient_local = true;
      else if (v != "volatile")
        throw ObserverError("--durability '" + v + "': expected volatile or transient_local");
    } else if (a == "--depth") {
      o.depth = static_cast<int32_t>(parse_integer(a, value(), 1, 100000));
    } else if (a == "--count") {
      o.count = static_cast<uint32_t>(parse_integer(a, value(), 0, std::numeric_limits<uint32_t>::max()));
    } else if (a == "--timeout") {
      o.timeout = std::chrono::seconds(parse_integer(a, value(), 1, 86400));
    } else if (a == "--publish") {
      o.publish = value();
    } else if (a == "--wait-signal") {
      o.wait_signal = true;
    } else {
      throw ObserverError("unknown option '" + a + "'\n" + usage());
    }
  }
  if (!domain_given) {
    if (const char* env = std::getenv("VDT_DOMAIN_ID"); env && *env)
      o.domain = static_cast<int>(parse_integer("VDT_DOMAIN_ID", env, 0, 232));
  }
  if (o.topic.empty()) throw ObserverError("--topic is required\n" + usage());
  if (o.type.empty()) throw ObserverError("--type is required\n" + usage());
  if (o.wait_signal && !o.publish) throw ObserverError("--wait-signal applies only with --publish");
  if (o.publish && o.count == 0) throw ObserverError("--count 0 with --publish: write at least one copy");
  return o;
}

}  // namespace vdt::cyclone
