// The one lifecycle of a service on system/status (service/lifecycle.hpp), seen by a reader of
// system/status as walk-launch and the plants see it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/topics.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/matching.hpp"
#include "common/service/process.hpp"
#include "tests/support/test_domain.hpp"

namespace walk::service {
namespace {

using namespace std::chrono_literals;

struct Seen {
  std::vector<std::string> states;
  std::string last_error;
};

// Every state `who` published, in order, until `last` arrived (or 5 s passed).
Seen statesOf(dds::Reader<msg::ServiceStatus>& r, const std::string& who, const std::string& last) {
  Seen seen;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  msg::ServiceStatus s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!r.waitForSample(s, 100ms) || s.who() != who) continue;
    seen.states.push_back(s.state());
    if (!s.last_error().empty()) seen.last_error = s.last_error();
    if (s.state() == last) break;
  }
  return seen;
}

class Lifecycle : public ::testing::Test {
 protected:
  void SetUp() override {
    clearStopRequest();
    domain_ = walk::testing::uniqueTestDomainId();
    pub_ = std::make_unique<dds::Participant>("svc", domain_);
    sub_ = std::make_unique<dds::Participant>("watch", domain_);
    reader_ = std::make_unique<dds::Reader<msg::ServiceStatus>>(*sub_, dds::topics::kStatus, 64);
    status_ = std::make_unique<dds::StatusPublisher>(*pub_, "walk-test");
    ASSERT_TRUE(status_->writer().waitForMatched(1, 5s));
  }
  int domain_ = -1;
  std::unique_ptr<dds::Participant> pub_, sub_;
  std::unique_ptr<dds::Reader<msg::ServiceStatus>> reader_;
  std::unique_ptr<dds::StatusPublisher> status_;
};

TEST_F(Lifecycle, ReadyLoopDoneAfterAStop) {
  int steps = 0;
  bool summary = false;
  Seen before_loop;
  ServiceLoop loop;
  loop.wait_for_peers = [] { return true; };
  loop.step = [&] {
    // system/status keeps one latest state per service: "ready" is there while the loop runs.
    if (steps == 0) before_loop = statesOf(*reader_, "walk-test", dds::status::kReady);
    if (++steps == 3) requestStop();
  };
  loop.on_done = [&] { summary = true; };
  runService(*status_, loop);
  EXPECT_EQ(steps, 3);
  EXPECT_TRUE(summary);
  const Seen seen = statesOf(*reader_, "walk-test", dds::status::kDone);
  ASSERT_FALSE(seen.states.empty());
  EXPECT_EQ(seen.states.back(), dds::status::kDone);
  ASSERT_FALSE(before_loop.states.empty());
  EXPECT_EQ(before_loop.states.back(), dds::status::kReady);
}

TEST_F(Lifecycle, MissingPeersAreFailedWithTheReasonAndThrown) {
  bool stepped = false;
  ServiceLoop loop;
  loop.wait_for_peers = [] { return false; };
  loop.missing_peers = "no plant/state writer within the startup timeout";
  loop.step = [&] { stepped = true; };
  EXPECT_THROW(runService(*status_, loop), std::runtime_error);
  EXPECT_FALSE(stepped);
  const Seen seen = statesOf(*reader_, "walk-test", dds::status::kFailed);
  ASSERT_FALSE(seen.states.empty());
  EXPECT_EQ(seen.states.back(), dds::status::kFailed);
  EXPECT_EQ(std::find(seen.states.begin(), seen.states.end(), std::string(dds::status::kReady)), seen.states.end());
  EXPECT_EQ(seen.last_error, loop.missing_peers);
}

TEST_F(Lifecycle, AnExceptionInTheLoopIsFailedWithItsMessageAndRethrown) {
  ServiceLoop loop;
  loop.step = [] { throw std::runtime_error("joint order differs"); };
  try {
    runService(*status_, loop);
    ADD_FAILURE() << "runService returned";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "joint order differs");
  }
  const Seen seen = statesOf(*reader_, "walk-test", dds::status::kFailed);
  ASSERT_FALSE(seen.states.empty());
  EXPECT_EQ(seen.states.back(), dds::status::kFailed);
  EXPECT_EQ(seen.last_error, "joint order differs");
}

TEST_F(Lifecycle, PublishFailureLeavesACleanBodyAlone) {
  int ran = 0;
  publishFailure(*status_, [&] { ++ran; });
  EXPECT_EQ(ran, 1);
  status_->publish(dds::status::kDone);
  const Seen seen = statesOf(*reader_, "walk-test", dds::status::kDone);
  EXPECT_EQ(std::count(seen.states.begin(), seen.states.end(), std::string(dds::status::kFailed)), 0);
}

// A service is degraded only once it has been ready: a degraded before "ready" goes out as
// "starting" with its error, after it as "degraded".
TEST_F(Lifecycle, DegradedBeforeReadyGoesOutAsStartingWithItsError) {
  status_->publishError(dds::status::kDegraded, "footstep plan 3 rejected");
  Seen seen = statesOf(*reader_, "walk-test", dds::status::kStarting);
  ASSERT_EQ(seen.states, std::vector<std::string>{dds::status::kStarting});
  EXPECT_EQ(seen.last_error, "footstep plan 3 rejected");
  status_->publish(dds::status::kReady);
  status_->publishError(dds::status::kDegraded, "12 malformed samples refused");
  seen = statesOf(*reader_, "walk-test", dds::status::kDegraded);
  EXPECT_EQ(seen.states, (std::vector<std::string>{dds::status::kReady, dds::status::kDegraded}));
  EXPECT_EQ(seen.last_error, "12 malformed samples refused");
}

// A plant that joins late sees only a service's latest status (KEEP_LAST 1). A service that said
// ready and then degraded (walk-mpc under a flood of malformed samples from before its start) is
// ready for it; one that only said degraded before its ready (published as starting) is not.
TEST_F(Lifecycle, APeerSeenLateAsDegradedIsReadyOnlyIfItWasReady) {
  dds::StatusPublisher early(*pub_, "walk-early");
  early.publishError(dds::status::kDegraded, "not ready yet");
  status_->publish(dds::status::kReady);
  status_->publishError(dds::status::kDegraded, "1 malformed estimator/com_state samples refused");
  ASSERT_EQ(statesOf(*reader_, "walk-test", dds::status::kDegraded).states.back(), dds::status::kDegraded);
  dds::Participant late("late-plant", domain_);
  dds::Reader<msg::ServiceStatus> status(late, dds::topics::kStatus, 64);
  EXPECT_NO_THROW(waitForPeers("late-plant", status, {"walk-test"}, 5.0, {}));
  try {
    waitForPeers("late-plant", status, {"walk-early"}, 1.0, {});
    ADD_FAILURE() << "a peer that never said ready was taken as ready";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("peers not ready after 1 s: walk-early"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace walk::service
