// Reading the router's configuration: the shipped file, defaults, and every kind of bad value rejected with
// file, line, key and reason.

#include <gtest/gtest.h>

#include <string>

#include "vdt/config/config.hpp"
#include "vdt/mavlink_router/address.hpp"
#include "vdt/mavlink_router/config.hpp"

namespace vdt::mavlink_router {
namespace {

RouterConfig read(const std::string& yaml) {
  const auto doc = config::Document::parse(yaml, "test.yaml");
  auto c = read_router_config(doc.root());
  doc.reject_unknown_keys();
  return c;
}

// The ConfigError a document raises, for checks on its fields.
config::ConfigError error_of(const std::string& yaml) {
  try {
    read(yaml);
  } catch (const config::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return config::ConfigError("", 0, 0, "", "");
}

std::string two_endpoints(const std::string& first_extra, const std::string& second = "") {
  return "mavlink_router:\n"
         "  endpoints:\n"
         "    - name: vehicle\n"
         "      mode: server\n"
         "      address: 127.0.0.1\n"
         "      port: 14540\n" +
         first_extra +
         "    - name: gcs\n"
         "      mode: client\n"
         "      address: 127.0.0.1\n"
         "      port: 14550\n" +
         second;
}

TEST(MavlinkRouterAddress, ParsesDottedQuadsOnly) {
  EXPECT_EQ(parse_ipv4("127.0.0.1", 5), loopback(5));
  EXPECT_EQ(parse_ipv4("10.1.2.3")->ip, 0x0A010203U);
  EXPECT_EQ(parse_ipv4("0.0.0.0")->ip, 0U);
  for (const char* bad : {"", "localhost", "127.0.0", "127.0.0.1.2", "256.0.0.1", "127.0.0.01", "1.2.3.-4",
                          "1..2.3", "127.0.0.1 ", "1.2.3.4:80"}) {
    EXPECT_FALSE(parse_ipv4(bad).has_value()) << bad;
  }
  EXPECT_TRUE(loopback(1).is_loopback());
  EXPECT_TRUE(parse_ipv4("127.255.3.4")->is_loopback());
  EXPECT_FALSE(parse_ipv4("128.0.0.1")->is_loopback());
  EXPECT_EQ(to_string(*parse_ipv4("192.168.1.20", 14550)), "192.168.1.20:14550");
}

TEST(MavlinkRouterConfig, ShippedFileIsValidAndLoopbackOnly) {
  const auto doc = config::Document::load_file(std::string(VDT_SOURCE_DIR) + "/config/mavlink-router.yaml");
  const auto c = read_router_config(doc.root());
  EXPECT_NO_THROW(doc.reject_unknown_keys());
  ASSERT_EQ(c.endpoints.size(), 3U);
  for (const auto& e : c.endpoints) {
    EXPECT_TRUE(e.address.is_loopback()) << e.name;
    EXPECT_FALSE(e.allow_remote) << e.name;
  }
  EXPECT_EQ(c.endpoints[2].name, "gcs");
  EXPECT_EQ(c.endpoints[2].mode, EndpointMode::client);
  EXPECT_EQ(c.endpoints[2].address, loopback(14550));
}

TEST(MavlinkRouterConfig, DefaultsEqualTheShippedFile) {
  const auto doc = config::Document::load_file(std::string(VDT_SOURCE_DIR) + "/config/mavlink-router.yaml");
  const auto file = read_router_config(doc.root());
  const auto defaults = read(std::string());
  ASSERT_EQ(file.endpoints.size(), defaults.endpoints.size());
  for (std::size_t i = 0; i < file.endpoints.size(); ++i) {
    EXPECT_EQ(file.endpoints[i].name, defaults.endpoints[i].name);
    EXPECT_EQ(file.endpoints[i].mode, defaults.endpoints[i].mode);
    EXPECT_EQ(file.endpoints[i].address, defaults.endpoints[i].address);
    EXPECT_EQ(file.endpoints[i].peer_timeout, defaults.endpoints[i].peer_timeout);
  }
  EXPECT_EQ(file.stats_period, defaults.stats_period);
}

TEST(MavlinkRouterConfig, ReadsModesFiltersAndTimeouts) {
  const auto c = read(two_endpoints("      peer_timeout_s: 0.5\n      block_msg_ids: [30, 31]\n",
                                    "      allow_msg_ids: [0, 76]\n") +
                      "  stats_period_s: 2\n");
  EXPECT_EQ(c.endpoints[0].mode, EndpointMode::server);
  EXPECT_EQ(c.endpoints[0].peer_timeout, std::chrono::milliseconds(500));
  EXPECT_FALSE(c.endpoints[0].filter.passes(30));
  EXPECT_TRUE(c.endpoints[0].filter.passes(0));
  EXPECT_TRUE(c.endpoints[1].filter.passes(76));
  EXPECT_FALSE(c.endpoints[1].filter.passes(84));
  EXPECT_EQ(c.stats_period, std::chrono::seconds(2));
}

TEST(MavlinkRouterConfig, RemoteAddressNeedsAllowRemote) {
  const std::string remote =
      "mavlink_router:\n"
      "  endpoints:\n"
      "    - name: vehicle\n"
      "      mode: server\n"
      "      address: 127.0.0.1\n"
      "      port: 14540\n"
      "    - name: gcs\n"
      "      mode: client\n"
      "      address: 192.168.1.20\n"
      "      port: 14550\n";
  const auto e = error_of(remote);
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), 9);
  EXPECT_EQ(e.key(), "mavlink_router.endpoints[1].address");
  EXPECT_NE(e.reason().find("allow_remote"), std::string::npos) << e.what();

  const auto c = read(remote + "      allow_remote: true\n");
  EXPECT_EQ(to_string(c.endpoints[1].address), "192.168.1.20:14550");
  EXPECT_TRUE(c.endpoints[1].allow_remote);
  // A server on every interface is remote too.
  EXPECT_NE(error_of(two_endpoints("").replace(two_endpoints("").find("127.0.0.1"), 9, "0.0.0.0"))
                .reason()
                .find("outside 127.0.0.0/8"),
            std::string::npos);
}

TEST(MavlinkRouterConfig, RejectsBadPorts) {
  for (const char* port : {"70000", "-1", "abc", "1.5"}) {
    std::string y = two_endpoints("");
    y.replace(y.find("14550"), 5, port);
    const auto e = error_of(y);
    EXPECT_EQ(e.key(), "mavlink_router.endpoints[1].port") << port;
    EXPECT_EQ(e.line(), 10) << port;
  }
  std::string client_zero = two_endpoints("");
  client_zero.replace(client_zero.find("14550"), 5, "0");
  EXPECT_NE(error_of(client_zero).reason().find("1..65535"), std::string::npos);
  std::string server_zero = two_endpoints("");
  server_zero.replace(server_zero.find("14540"), 5, "0");
  EXPECT_EQ(read(server_zero).endpoints[0].address.port, 0);  // any free port, for tests and tools
}

TEST(MavlinkRouterConfig, RejectsUnknownKeysWhereTheyStand) {
  const auto e = error_of(two_endpoints("      colour: red\n"));
  EXPECT_EQ(e.key(), "mavlink_router.endpoints[0].colour");
  EXPECT_EQ(e.line(), 7);
  EXPECT_NE(e.reason().find("unknown key"), std::string::npos);
  EXPECT_EQ(error_of(two_endpoints("") + "  extra: 1\n").key(), "mavlink_router.extra");
  EXPECT_NE(std::string(error_of(two_endpoints("") + "other_section: 1\n").what()).find("other_section"),
            std::string::npos);
}

TEST(MavlinkRouterConfig, RejectsOtherBadValues) {
  struct Case {
    std::string yaml;
    std::string key;
  };
  std::string dup = two_endpoints("");
  dup.replace(dup.find("name: gcs"), 9, "name: vehicle");
  std::string bad_mode = two_endpoints("");
  bad_mode.replace(bad_mode.find("mode: client"), 12, "mode: tcp");
  std::string host = two_endpoints("");
  host.replace(host.rfind("127.0.0.1"), 9, "localhost");
  std::string bad_name = two_endpoints("");
  bad_name.replace(bad_name.find("name: gcs"), 9, "name: 'g c s'");
  const Case cases[] = {
      {dup, "mavlink_router.endpoints[1].name"},
      {bad_mode, "mavlink_router.endpoints[1].mode"},
      {host, "mavlink_router.endpoints[1].address"},
      {bad_name, "mavlink_router.endpoints[1].name"},
      {two_endpoints("", "      peer_timeout_s: 1\n"), "mavlink_router.endpoints[1].peer_timeout_s"},
      {two_endpoints("      peer_timeout_s: 0\n"), "mavlink_router.endpoints[0].peer_timeout_s"},
      {two_endpoints("      allow_msg_ids: [1]\n      block_msg_ids: [2]\n"),
       "mavlink_router.endpoints[0].block_msg_ids"},
      {two_endpoints("      block_msg_ids: [16777216]\n"), "mavlink_router.endpoints[0].block_msg_ids[0]"},
      {"mavlink_router:\n  endpoints: []\n", "mavlink_router.endpoints"},
      {two_endpoints("") + "  stats_period_s: -1\n", "mavlink_router.stats_period_s"},
  };
  for (const auto& c : cases) {
    const auto e = error_of(c.yaml);
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_FALSE(e.reason().empty());
  }
  // Two servers on one address and port cannot both bind.
  std::string same_bind = two_endpoints("");
  same_bind.replace(same_bind.find("mode: client"), 12, "mode: server");
  same_bind.replace(same_bind.find("14550"), 5, "14540");
  EXPECT_EQ(error_of(same_bind).key(), "mavlink_router.endpoints[1].port");
}

}  // namespace
}  // namespace vdt::mavlink_router
