// The hot path does not allocate: parsing (with and without signature verification) and encoding 10k frames
// with a global operator new that counts. The replacement is confined to this test binary.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "mavlink_test_util.hpp"
#include "vdt/mavlink/mavlink.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t /*size*/) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t /*size*/) noexcept {
  std::free(p);
}

namespace vdt::mavlink {
namespace {

struct CountingSink {
  std::size_t* frames;
  std::uint64_t* checksum;
  void operator()(const Frame& f) const {
    ++*frames;
    if (const auto sp = decode<SetPositionTargetLocalNed>(f)) {
      *checksum += sp->type_mask;
    }
  }
};

TEST(MavlinkAlloc, CounterSeesAllocations) {
  const std::size_t before = g_allocations.load();
  auto v = std::make_unique<std::vector<int>>(10);
  EXPECT_GT(g_allocations.load(), before);  // the counter is live, so a zero below means something
}

void run_without_allocation(bool signed_link) {
  test::ManualClock clock;
  const SigningKey key = SigningKey::from_passphrase("alloc");
  std::optional<Signer> signer;
  std::optional<SignatureVerifier> verifier;
  if (signed_link) {
    signer.emplace(key, 0, clock.clock());
    verifier.emplace(key, SigningPolicy{}, clock.clock());
  }
  Sender sender(1, 1, signer);
  StreamParser parser(ParserConfig{}, verifier);
  std::mt19937_64 rng(11);
  std::vector<SetPositionTargetLocalNed> msgs;
  for (int i = 0; i < 64; ++i) {
    msgs.push_back(test::random_message<SetPositionTargetLocalNed>(rng));
  }
  std::array<std::uint8_t, 4 * kMaxFrameLen> datagram{};
  Frame frame;
  std::size_t frames = 0;
  std::uint64_t checksum = 0;

  const std::size_t before = g_allocations.load();
  for (int i = 0; i < 10000; i += 2) {
    // Two frames per datagram, as a bridge batching setpoint and heartbeat would.
    std::size_t n = 0;
    sender.encode(msgs[static_cast<std::size_t>(i) % msgs.size()], frame);
    std::copy(frame.bytes().begin(), frame.bytes().end(), datagram.begin() + static_cast<std::ptrdiff_t>(n));
    n += frame.size;
    sender.encode(Heartbeat{}, frame);
    std::copy(frame.bytes().begin(), frame.bytes().end(), datagram.begin() + static_cast<std::ptrdiff_t>(n));
    n += frame.size;
    parser.feed_datagram(std::span(datagram.data(), n), CountingSink{&frames, &checksum});
  }
  const std::size_t after = g_allocations.load();
  EXPECT_EQ(after - before, 0U);
  EXPECT_EQ(frames, 10000U);
  EXPECT_EQ(parser.stats().errors(), 0U);
  EXPECT_GT(checksum, 0U);
}

TEST(MavlinkAlloc, ParseAndEncode10kFramesWithoutHeap) {
  run_without_allocation(false);
}
TEST(MavlinkAlloc, ParseAndEncode10kSignedFramesWithoutHeap) {
  run_without_allocation(true);
}

}  // namespace
}  // namespace vdt::mavlink
