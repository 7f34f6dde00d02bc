// SETUP_SIGNING as PX4 handles it: accepted on the trusted (USB) link only, the key stored to the aircraft's
// key file with owner-only permissions and used at once by every link of the vehicle; refused elsewhere and
// counted; with signing required and no key yet, the radio link obeys nobody.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "harness.hpp"

namespace vdt::px4sim::testing {
namespace {

using ml::MavCmd;
using ml::MavResult;

constexpr std::uint64_t kNowUs = 1'700'000'000'000'000ULL;

// A fresh folder per test, removed at the end.
struct TempDir {
  TempDir() : path(std::filesystem::temp_directory_path() / ("vdt-signing-setup-" + std::to_string(::getpid()) + "-" +
                                                              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::filesystem::path path;
};

ml::SetupSigning setup(const ml::SigningKey& key) {
  ml::SetupSigning s;
  s.target_system = 1;
  s.target_component = 1;
  std::copy(key.bytes().begin(), key.bytes().end(), s.secret_key.begin());
  s.initial_timestamp = ml::signing_timestamp_from_unix_us(kNowUs);
  return s;
}

ml::Sender signed_gcs(const ml::SigningKey& key, std::uint8_t link_id = 1) {
  return ml::Sender(255, 190, ml::Signer(key, link_id, [] { return kNowUs; }));
}

// Two links of one vehicle (radio and USB) sharing one commander and one key store.
struct Vehicle {
  explicit Vehicle(const std::filesystem::path& key_file, bool required = true)
      : store(std::make_shared<SigningKeyStore>(key_file)),
        commander(Px4Params{}, autopilot),
        radio(commander, SigningOptions(std::nullopt, required, 0, [] { return kNowUs; }, store)),
        usb(commander, SigningOptions(std::nullopt, required, 0, [] { return kNowUs; }, store)) {
    usb.set_trusted_link(true);
    commander.update(ground_state(0.0), 0.01, 0.0);
  }
  std::vector<ml::Frame> to(Px4Node& n, const ml::Frame& f, double now) {
    std::vector<ml::Frame> out;
    n.receive(f.bytes(), now, out);
    return out;
  }
  std::shared_ptr<SigningKeyStore> store;
  FakeAutopilot autopilot;
  Commander commander;
  Px4Node radio;
  Px4Node usb;
};

TEST(Px4SimSigningSetup, KeyProvisionedOverUsbIsStoredOwnerOnlyAndUsedByEveryLink) {
  TempDir dir;
  const auto file = dir.path / "kp2-1.key";
  Vehicle v(file);
  ml::Sender plain(255, 190);
  // Not provisioned, signing required: the radio link obeys nobody, the USB link takes unsigned commands.
  EXPECT_TRUE(v.to(v.radio, plain.encode(command(MavCmd::component_arm_disarm, 1.0F)), 0.0).empty());
  EXPECT_EQ(v.radio.counters().unprovisioned_rejected, 1U);
  EXPECT_FALSE(v.commander.armed());
  EXPECT_FALSE(v.radio.signing_active());

  const ml::SigningKey key = ml::SigningKey::from_passphrase("kp2-1 key");
  const auto replies = v.to(v.usb, plain.encode(setup(key)), 0.1);
  EXPECT_EQ(v.usb.counters().setup_signing_accepted, 1U);
  const auto texts = decoded<ml::Statustext>(replies);
  ASSERT_EQ(texts.size(), 1U);
  EXPECT_EQ(std::string(texts[0].text.data()), "Signing key set");
  EXPECT_TRUE(replies[0].is_signed());

  // Stored: mode 600, 64 hex digits, the same key.
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777U, 0600U);
  const ml::SigningKey stored = ml::read_key_file(file);
  EXPECT_TRUE(std::equal(stored.bytes().begin(), stored.bytes().end(), key.bytes().begin()));
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));

  // Used by the radio link at once: unsigned refused, signed obeyed, telemetry signed with it.
  EXPECT_TRUE(v.to(v.radio, plain.encode(command(MavCmd::component_arm_disarm, 1.0F)), 0.2).empty());
  EXPECT_EQ(v.radio.parser_stats().unsigned_rejected, 1U);
  ml::Sender gcs = signed_gcs(key);
  const auto ack = v.to(v.radio, gcs.encode(command(MavCmd::component_arm_disarm, 1.0F)), 0.3);
  ASSERT_EQ(ack.size(), 1U);
  EXPECT_TRUE(ml::signature_matches(key, ack[0]));
  EXPECT_TRUE(v.commander.armed());

  // A restarted vehicle reads the stored key.
  SigningKeyStore again(file);
  ASSERT_TRUE(again.key().has_value());
  EXPECT_TRUE(std::equal(again.key()->bytes().begin(), again.key()->bytes().end(), key.bytes().begin()));
}

TEST(Px4SimSigningSetup, SetupSigningOnTheRadioLinkIsRefusedAndCounted) {
  TempDir dir;
  const auto file = dir.path / "kp2-1.key";
  const ml::SigningKey key = ml::SigningKey::from_passphrase("the real key");
  ml::write_key_file(file, key);
  Vehicle v(file);
  ASSERT_TRUE(v.radio.signing_active());
  // A stranger tries to replace the key over the radio, unsigned and then signed with his own key.
  const ml::SigningKey theirs = ml::SigningKey::from_passphrase("stranger");
  ml::Sender plain(255, 190);
  EXPECT_TRUE(v.to(v.radio, plain.encode(setup(theirs)), 0.0).empty());
  ml::Sender own = signed_gcs(theirs);
  EXPECT_TRUE(v.to(v.radio, own.encode(setup(theirs)), 0.1).empty());
  // Even a correctly signed SETUP_SIGNING is refused off the trusted link.
  ml::Sender gcs = signed_gcs(key);
  EXPECT_TRUE(v.to(v.radio, gcs.encode(setup(theirs)), 0.2).empty());
  EXPECT_EQ(v.radio.parser_stats().unsigned_rejected, 1U);
  EXPECT_EQ(v.radio.parser_stats().bad_signature, 1U);
  EXPECT_EQ(v.radio.counters().setup_signing_refused, 1U);
  EXPECT_EQ(v.radio.counters().setup_signing_accepted, 0U);
  const ml::SigningKey stored = ml::read_key_file(file);
  EXPECT_TRUE(std::equal(stored.bytes().begin(), stored.bytes().end(), key.bytes().begin()));
  EXPECT_EQ(signing_rejections(v.radio.parser_stats(), v.radio.counters()), 3U);

  // Reported in one STATUSTEXT, then not again until the period passed and more came.
  std::vector<ml::Frame> out;
  v.radio.emit(1.0, {}, {}, out);
  auto texts = decoded<ml::Statustext>(out);
  ASSERT_EQ(texts.size(), 1U);
  EXPECT_EQ(std::string(texts[0].text.data()), "Refused: 1 unsigned, 1 forged, 0 replayed, 1 setup");
  EXPECT_EQ(texts[0].severity, ml::MavSeverity::warning);
  out.clear();
  EXPECT_TRUE(v.to(v.radio, plain.encode(command(MavCmd::nav_land)), 1.5).empty());
  v.radio.emit(2.0, {}, {}, out);
  EXPECT_TRUE(decoded<ml::Statustext>(out).empty());
  v.radio.emit(1.0 + kRejectionReportPeriodS, {}, {}, out);
  EXPECT_EQ(decoded<ml::Statustext>(out).size(), 1U);
}

TEST(Px4SimSigningSetup, ZeroKeyOverUsbTurnsSigningOffAndRemovesTheFile) {
  TempDir dir;
  const auto file = dir.path / "kp2-1.key";
  ml::write_key_file(file, ml::SigningKey::from_passphrase("old"));
  Vehicle v(file, /*required=*/false);
  ml::Sender plain(255, 190);
  const std::array<std::uint8_t, 32> zero{};
  const auto replies = v.to(v.usb, plain.encode(setup(ml::SigningKey(zero))), 0.0);
  const auto texts = decoded<ml::Statustext>(replies);
  ASSERT_EQ(texts.size(), 1U);
  EXPECT_EQ(std::string(texts[0].text.data()), "Signing disabled");
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(v.usb.signing_active());
  // The radio link takes the change with its next datagram.
  EXPECT_EQ(decoded<ml::CommandAck>(v.to(v.radio, plain.encode(command(MavCmd::nav_land)), 0.1)).size(), 1U);
  EXPECT_FALSE(v.radio.signing_active());
}

TEST(Px4SimSigningSetup, WithoutAKeyFileSetupSigningIsRefused) {
  Harness h({}, SigningOptions(ml::SigningKey::from_passphrase("fixed"), true, 0, [] { return kNowUs; }));
  h.node.set_trusted_link(true);
  EXPECT_TRUE(h.send(setup(ml::SigningKey::from_passphrase("new")), 0.0).empty());
  EXPECT_EQ(h.node.counters().setup_signing_refused, 1U);
}

TEST(Px4SimSigningSetup, KeyFileReadableByOthersIsRefusedAtStart) {
  TempDir dir;
  const auto file = dir.path / "open.key";
  ml::write_key_file(file, ml::SigningKey::from_passphrase("k"));
  std::filesystem::permissions(file, std::filesystem::perms::group_read, std::filesystem::perm_options::add);
  EXPECT_THROW(SigningKeyStore{file}, ml::MavlinkError);
  std::ofstream(dir.path / "bad.key") << "not hex\n";
  std::filesystem::permissions(dir.path / "bad.key", std::filesystem::perms::owner_read | std::filesystem::perms::owner_write,
                               std::filesystem::perm_options::replace);
  try {
    SigningKeyStore bad(dir.path / "bad.key");
    FAIL() << "a bad key file was accepted";
  } catch (const ml::MavlinkError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.key"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vdt::px4sim::testing
