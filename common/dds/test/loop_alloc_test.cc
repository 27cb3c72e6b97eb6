// What a 1 kHz loop thread allocates in the DDS layer, lockstep style (write one sample, take
// it on the other side, 2000 times, after 5100 to warm up: the writer's history full), with a robot-sized PlantState (30
// joints, names beyond the small-string buffer): the loop thread's Reader::take moves the sample
// out of the mailbox (nothing allocated: asserted); Writer::write (Fast DDS's serialization and
// history) is measured and printed. The deserialization of each sample happens on Fast DDS's
// listener thread, which the counter does not see (tests/support/alloc_counter.hpp counts the
// calling thread only).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_domain.hpp"

namespace walk::dds {
namespace {

using namespace std::chrono_literals;
using walk::testing::AllocationCount;
using walk::testing::CountAllocations;

TEST(LoopAllocations, TakeMovesTheSampleWriteIsMeasured) {
  const int domain = walk::testing::uniqueTestDomainId();
  Participant pub("pub", domain);
  Participant sub("sub", domain);
  Writer<msg::PlantState> writer(pub, topics::kPlantState);
  Reader<msg::PlantState> reader(sub, topics::kPlantState, 4096);
  ASSERT_TRUE(writer.waitForMatched(1, 5s));
  ASSERT_TRUE(reader.waitForWriters(1, 5s));
  msg::PlantState out, in;
  std::vector<std::string> names;
  for (int j = 0; j < 30; ++j) names.push_back("a_robot_joint_named_" + std::to_string(j));
  out.joint_names(names);
  out.q().assign(30, 0.0);
  out.qd().assign(30, 0.0);
  constexpr int kWarmup = 5100, kCounted = 2000;  // past the history's depth (KEEP_LAST 5000)
  AllocationCount write, take, scratch;
  int received = 0;
  for (int k = 0; k < kWarmup + kCounted; ++k) {
    out.tick(static_cast<std::uint64_t>(k));
    for (std::size_t j = 0; j < 30; ++j) out.q()[j] = 1e-3 * k + static_cast<double>(j);
    const bool counting = k >= kWarmup;
    bool wrote = false, got = false;
    {
      CountAllocations c(counting ? write : scratch);
      wrote = writer.write(out);
    }
    ASSERT_TRUE(wrote) << "write " << k;
    ASSERT_TRUE(reader.waitFor(5s)) << "sample " << k;
    {
      CountAllocations c(counting ? take : scratch);
      got = reader.take(in);
    }
    ASSERT_TRUE(got) << "take " << k;
    ASSERT_EQ(in.tick(), static_cast<std::uint64_t>(k));
    ASSERT_EQ(in.q().size(), 30u);
    received += counting;
  }
  EXPECT_EQ(received, kCounted);
  std::printf("per sample on the loop thread: write %.2f allocations (%.0f bytes), take %.2f\n",
              static_cast<double>(write.total()) / kCounted, static_cast<double>(write.bytes) / kCounted,
              static_cast<double>(take.total()) / kCounted);
  EXPECT_EQ(take.total(), 0u) << "Reader::take: " << take.new_calls << " operator new, " << take.malloc_calls
                              << " malloc in " << kCounted << " takes";
}

}  // namespace
}  // namespace walk::dds
