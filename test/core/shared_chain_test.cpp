#include "sar_slam/core/common/shared_chain.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <memory>

namespace sar_slam::core {
namespace {

struct Link {
  std::size_t value = 0;
  mutable std::shared_ptr<const Link> previous;
  ~Link() { ReleaseChain(previous); }
};

std::shared_ptr<const Link> Chain(std::size_t length, std::shared_ptr<const Link> tail = nullptr) {
  for (std::size_t k = 0; k < length; ++k) tail = std::make_shared<const Link>(Link{k, tail});
  return tail;
}

// A million links: more than a recursive release takes on an 8 MB stack in an optimised build
// (about 700 000), and 30 times an unoptimised build's. Released without recursion, this returns.
TEST(ReleaseChain, ALongChainIsReleasedWithoutRecursing) {
  std::shared_ptr<const Link> head = Chain(1000000);
  EXPECT_EQ(head->value, 999999u);
  head.reset();
  SUCCEED();
}

// Two lists sharing a tail: releasing one leaves the shared part whole for the other.
TEST(ReleaseChain, StopsAtALinkAnotherListHolds) {
  const std::shared_ptr<const Link> shared = Chain(100);
  std::shared_ptr<const Link> a = Chain(50, shared);
  const std::shared_ptr<const Link> b = Chain(20, shared);
  a.reset();
  std::size_t length = 0;
  for (const Link* l = b.get(); l != nullptr; l = l->previous.get()) ++length;
  EXPECT_EQ(length, 120u);
  EXPECT_EQ(shared.use_count(), 2);  // this test's and b's
}

}  // namespace
}  // namespace sar_slam::core
