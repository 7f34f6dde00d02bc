// DDS Security with the site's PKI (deploy/pki/make-pki.sh, on loopback): a legitimate operator writes
// OperatorCommands and legitimate readers get them; four intruders each fail to write or read what they should
// not, counted at the legitimate side: one without a certificate, one whose certificate another CA signed, one
// with a valid certificate and permissions it signed itself, one with a valid certificate and no grant for the
// topic. Every participant is a real `vdt` process.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "vdt/faults/command.hpp"
#include "vdt/faults/process.hpp"

namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using vdt::faults::must_run;

const fs::path kDir = fs::path(VDT_BINARY_DIR) / "security-test";
const fs::path kPki = kDir / "pki";
const fs::path kProfiles = kDir / "test_profiles.xml";
const fs::path kVdt = fs::path(VDT_BINARY_DIR) / "bin" / "vdt";

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string security_properties(const fs::path& cert, const fs::path& key, const fs::path& permissions) {
  auto prop = [](const std::string& n, const std::string& v) {
    return "<property><name>" + n + "</name><value>" + v + "</value></property>\n";
  };
  return "<propertiesPolicy><properties>\n" + prop("dds.sec.auth.plugin", "builtin.PKI-DH") +
         prop("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + (kPki / "identity_ca.pem").string()) +
         prop("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + cert.string()) +
         prop("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + key.string()) +
         prop("dds.sec.access.plugin", "builtin.Access-Permissions") +
         prop("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + (kPki / "permissions_ca.pem").string()) +
         prop("dds.sec.access.builtin.Access-Permissions.governance", "file://" + (kPki / "governance.p7s").string()) +
         prop("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + permissions.string()) +
         prop("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC") + "</properties></propertiesPolicy>\n";
}

// The transport part of a profile, copied from one that make-pki.sh wrote.
std::string transport_of(const std::string& xml) {
  const auto start = xml.find("<useBuiltinTransports>");
  const auto end = xml.find("<propertiesPolicy>", start);
  return xml.substr(start, end - start);
}

class DdsSecurity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kDir);
    fs::create_directories(kDir);
    must_run({std::string(VDT_SOURCE_DIR) + "/deploy/pki/make-pki.sh", kPki.string(), "--transport", "localhost"});
    const std::string xml = read_file(kPki / "secure_profiles.xml");
    const std::string transport = transport_of(xml);
    // A CA nobody trusts, and a certificate it signed.
    const auto rogue = kDir / "rogue";
    fs::create_directories(rogue);
    must_run({"openssl", "req", "-nodes", "-x509", "-days", "30", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
              "-keyout", (rogue / "ca.key").string(), "-out", (rogue / "ca.pem").string(), "-subj", "/O=AAM-VDT/CN=AAM-VDT Identity CA"});
    must_run({"openssl", "req", "-nodes", "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-keyout",
              (rogue / "key.pem").string(), "-out", (rogue / "req.csr").string(), "-subj", "/O=AAM-VDT/CN=vdt.operator"});
    must_run({"openssl", "x509", "-req", "-in", (rogue / "req.csr").string(), "-CA", (rogue / "ca.pem").string(), "-CAkey",
              (rogue / "ca.key").string(), "-CAcreateserial", "-days", "30", "-out", (rogue / "cert.pem").string()});
    // The observer's real identity with permissions it wrote and signed itself: publish everything.
    const auto obs = kPki / "vdt.observer";
    const auto self = kDir / "self_signed";
    fs::create_directories(self);
    std::string subject = must_run({"openssl", "x509", "-noout", "-subject", "-nameopt", "RFC2253", "-in", (obs / "cert.pem").string()});
    subject = subject.substr(subject.find('=') + 1);
    subject.erase(subject.find_last_not_of("\n ") + 1);
    std::ofstream(self / "permissions.xml")
        << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds><permissions><grant name=\"forged\"><subject_name>" << subject
        << "</subject_name><validity><not_before>2020-01-01T00:00:00</not_before><not_after>2035-01-01T00:00:00</not_after>"
           "</validity><allow_rule><domains><id_range><min>0</min><max>232</max></id_range></domains><publish><topics>"
           "<topic>*</topic></topics></publish><subscribe><topics><topic>*</topic></topics></subscribe></allow_rule>"
           "<default>ALLOW</default></grant></permissions></dds>\n";
    must_run({"openssl", "smime", "-sign", "-in", (self / "permissions.xml").string(), "-text", "-out",
              (self / "permissions.p7s").string(), "-signer", (obs / "cert.pem").string(), "-inkey", (obs / "key.pem").string()});
    // One file with every profile: the legitimate ones and the intruders'.
    std::string extra;
    extra += "<participant profile_name=\"test.no_certificate\"><rtps>" + transport + "</rtps></participant>\n";
    extra += "<participant profile_name=\"test.foreign_ca\"><rtps>" + transport +
             security_properties(rogue / "cert.pem", rogue / "key.pem", kPki / "vdt.operator" / "permissions.p7s") +
             "</rtps></participant>\n";
    extra += "<participant profile_name=\"test.self_signed_permissions\"><rtps>" + transport +
             security_properties(obs / "cert.pem", obs / "key.pem", self / "permissions.p7s") + "</rtps></participant>\n";
    std::string all = xml;
    all.insert(all.rfind("</profiles>"), extra);
    std::ofstream(kProfiles) << all;
  }

  // A `vdt` in the background with a profile of the test file.
  std::unique_ptr<vdt::faults::Process> vdt_bg(const std::string& log, const std::string& profile,
                                               std::vector<std::string> args) {
    vdt::faults::ProcessSpec s;
    s.name = log;
    s.program = kVdt;
    s.args = std::move(args);
    s.environment = {{"VDT_DDS_PROFILES", kProfiles.string()}, {"VDT_DDS_PROFILE", profile}};
    s.log_file = kDir / (log + ".log");
    fs::remove(s.log_file);
    return std::make_unique<vdt::faults::Process>(s);
  }
  // Samples from `operator_id` in a JSON-lines log.
  static int count_from(const std::string& log, const std::string& operator_id) {
    std::ifstream in(kDir / (log + ".log"));
    int n = 0;
    for (std::string line; std::getline(in, line);) {
      auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object()) continue;
      // vdt echo prints the sample; cyclone_observer wraps it as {"event": ..., "data": sample}.
      const auto& sample = j.contains("data") && j["data"].is_object() ? j["data"] : j;
      if (sample.value("operator_id", "") == operator_id) ++n;
    }
    return n;
  }
  static std::string command(const std::string& who) {
    return R"({"vehicle_id":"sec-1","operator_id":")" + who + R"(","kind":"COMMAND_KIND_HOLD"})";
  }
  static std::string log_text(const std::string& log) { return read_file(kDir / (log + ".log")).substr(0, 3000); }
};

TEST_F(DdsSecurity, LegitimateParticipantsTalkAndIntrudersAreRefused) {
  // The legitimate side: the operator writes 10 commands a second; the recorder (twin) and an observer read.
  auto op = vdt_bg("legit-operator", "vdt.secure.vdt.operator",
                   {"pub", "vdt/operator/command", command("legit"), "-r", "10", "-n", "0", "--wait-readers", "0"});
  auto rec = vdt_bg("legit-recorder", "vdt.secure.recorder.twin", {"echo", "vdt/operator/command"});
  auto obs = vdt_bg("legit-observer", "vdt.secure.vdt.observer", {"echo", "vdt/operator/command"});
  ASSERT_TRUE([&] {
    for (int i = 0; i < 150; ++i) {
      if (count_from("legit-recorder", "legit") > 5 && count_from("legit-observer", "legit") > 5) return true;
      std::this_thread::sleep_for(100ms);
    }
    return false;
  }()) << "the legitimate participants never talked:\n"
       << log_text("legit-operator") << log_text("legit-recorder") << log_text("legit-observer");

  struct Intruder {
    std::string name, profile;
  };
  const std::vector<Intruder> writers{{"no-certificate", "test.no_certificate"},
                                      {"foreign-ca", "test.foreign_ca"},
                                      {"self-signed-permissions", "test.self_signed_permissions"},
                                      {"no-grant", "vdt.secure.vdt.observer"}};
  for (const auto& w : writers) {
    SCOPED_TRACE(w.name);
    auto pub = vdt_bg("intruder-pub-" + w.name, w.profile,
                      {"pub", "vdt/operator/command", command("intruder-" + w.name), "-r", "10", "-n", "40", "--wait-readers", "2"});
    auto rc = pub->wait(20s);
    const int at_recorder = count_from("legit-recorder", "intruder-" + w.name);
    const int at_observer = count_from("legit-observer", "intruder-" + w.name);
    std::cout << "intruder " << w.name << " writing: vdt pub exit " << (rc ? std::to_string(*rc) : "timeout")
              << "; samples at the recorder " << at_recorder << ", at the observer " << at_observer << std::endl;
    EXPECT_EQ(at_recorder, 0) << log_text("intruder-pub-" + w.name);
    EXPECT_EQ(at_observer, 0);
  }
  // Reading: no certificate, a foreign CA, a forged grant (to subscribe to everything) and a valid certificate
  // whose role reads nothing (vehicle-sim) all get no operator command.
  const std::vector<Intruder> readers{{"no-certificate", "test.no_certificate"},
                                      {"foreign-ca", "test.foreign_ca"},
                                      {"self-signed-permissions", "test.self_signed_permissions"},
                                      {"no-grant", "vdt.secure.vehicle-sim.gateway"}};
  for (const auto& r : readers) {
    SCOPED_TRACE(r.name);
    auto echo = vdt_bg("intruder-echo-" + r.name, r.profile, {"echo", "vdt/operator/command", "-n", "1", "-t", "8"});
    auto rc = echo->wait(25s);
    const int got = count_from("intruder-echo-" + r.name, "legit");
    std::cout << "intruder " << r.name << " reading: vdt echo exit " << (rc ? std::to_string(*rc) : "timeout") << "; got "
              << got << " legitimate samples" << std::endl;
    EXPECT_EQ(got, 0) << log_text("intruder-echo-" + r.name);
    EXPECT_TRUE(rc && *rc != 0) << "vdt echo must not succeed: " << log_text("intruder-echo-" + r.name);
  }
  // The legitimate side still works after all that.
  const int before = count_from("legit-recorder", "legit");
  std::this_thread::sleep_for(2s);
  EXPECT_GT(count_from("legit-recorder", "legit"), before + 10);
  op->stop(SIGTERM, 5s);
  rec->stop(SIGTERM, 5s);
  obs->stop(SIGTERM, 5s);
}

// A Cyclone DDS observer with its own certificate (CN chosen by make-pki.sh so that Cyclone starts the
// handshake, which Fast DDS 2.9.1 needs) reads the secured operator commands; a Cyclone observer without
// security reads nothing.
TEST_F(DdsSecurity, SecuredCycloneObserverReadsTheBus) {
  const fs::path observer = fs::path(VDT_BINARY_DIR) / "bin" / "cyclone_observer";
  if (!fs::exists(observer)) GTEST_SKIP() << "cyclone_observer is not built (Cyclone DDS missing)";
  const auto id = kPki / "cyclone-observer.observer";
  auto uri = [](const fs::path& p) { return "file://" + p.string(); };
  const std::string general = R"(<General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast></General>
    <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers></Discovery>)";
  std::ofstream(kDir / "cyclone_secure.xml")
      << R"(<?xml version="1.0" encoding="UTF-8" ?><CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">)" << general
      << R"(<Security><Authentication><Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>)"
      << "<IdentityCA>" << uri(kPki / "identity_ca.pem") << "</IdentityCA><IdentityCertificate>" << uri(id / "cert.pem")
      << "</IdentityCertificate><PrivateKey>" << uri(id / "key.pem") << "</PrivateKey></Authentication>"
      << R"(<AccessControl><Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>)"
      << "<PermissionsCA>" << uri(kPki / "permissions_ca.pem") << "</PermissionsCA><Governance>" << uri(kPki / "governance.p7s")
      << "</Governance><Permissions>" << uri(id / "permissions.p7s") << "</Permissions></AccessControl>"
      << R"(<Cryptographic><Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto"/></Cryptographic>)"
      << "</Security></Domain></CycloneDDS>\n";
  std::ofstream(kDir / "cyclone_plain.xml")
      << R"(<?xml version="1.0" encoding="UTF-8" ?><CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">)" << general
      << "</Domain></CycloneDDS>\n";
  auto op = vdt_bg("cyclone-operator", "vdt.secure.vdt.operator",
                   {"pub", "vdt/operator/command", command("legit"), "-r", "10", "-n", "0", "--wait-readers", "0"});
  const char* domain = std::getenv("VDT_DOMAIN_ID");
  auto cyclone = [&](const std::string& log, const fs::path& config) {
    vdt::faults::ProcessSpec s;
    s.name = log;
    s.program = observer;
    s.args = {"--domain", domain ? domain : "0", "--topic", "vdt/operator/command", "--type", "OperatorCommand",
              "--count", "3", "--timeout", "30"};
    s.environment = {{"CYCLONEDDS_URI", "file://" + config.string()}};
    s.log_file = kDir / (log + ".log");
    fs::remove(s.log_file);
    vdt::faults::Process p(s);
    return p.wait(45s);
  };
  const auto secured = cyclone("cyclone-secured", kDir / "cyclone_secure.xml");
  const int got = count_from("cyclone-secured", "legit");
  std::cout << "secured Cyclone observer: exit " << (secured ? std::to_string(*secured) : "timeout") << ", " << got
            << " operator commands read" << std::endl;
  EXPECT_TRUE(secured && *secured == 0) << log_text("cyclone-secured");
  EXPECT_GE(got, 3) << log_text("cyclone-secured");
  const auto plain = cyclone("cyclone-plain", kDir / "cyclone_plain.xml");
  EXPECT_EQ(count_from("cyclone-plain", "legit"), 0) << log_text("cyclone-plain");
  EXPECT_TRUE(plain && *plain != 0) << log_text("cyclone-plain");
  op->stop(SIGTERM, 5s);
}

}  // namespace
