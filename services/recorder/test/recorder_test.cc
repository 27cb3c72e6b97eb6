#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/dds/participant.hpp"
#include "common/dds/raw.hpp"
#include "common/dds/types.hpp"
#include "common/dds/writer.hpp"
#include "common/mcap/mcap.hpp"
#include "services/recorder/recorder.hpp"
#include "tests/support/test_domain.hpp"

namespace walk::recorder {
namespace {

using namespace std::chrono_literals;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".mcap")).string();
}

template <class Pred>
bool stepUntil(Recorder& r, Pred pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    r.step(5ms);
    if (pred()) return true;
  }
  return false;
}

TEST(Recorder, KnownAndForeignTopicsWithSchemasAndLateWeakerWriter) {
  const int domain = walk::testing::uniqueTestDomainId();
  const std::string out = tempPath("recorder");
  dds::Participant pub("pub", domain);
  dds::Writer<msg::ComState> com(pub, dds::topics::kComState);
  dds::RawWriterOptions tl;
  tl.kind = dds::TopicKind::kPlan;  // TRANSIENT_LOCAL
  dds::RawWriter foreign_tl(pub, "foreign/x", "foreign::X", tl);
  const std::vector<std::uint8_t> b1 = {0, 1, 0, 0, 1, 0, 0, 0};
  const std::vector<std::uint8_t> b2 = {0, 1, 0, 0, 2, 0, 0, 0};
  ASSERT_TRUE(foreign_tl.write(b1));  // before the recorder exists: comes as TRANSIENT_LOCAL history

  RecorderConfig cfg;
  cfg.domain = domain;
  cfg.out = out;
  {
    Recorder rec(cfg);
    rec.start();
    ASSERT_TRUE(stepUntil(rec, [&] { return rec.counts()["foreign/x"] == 1; }));
    ASSERT_TRUE(com.waitForMatched(1, 5s));
    msg::ComState s;
    s.tick(42);
    s.com_position().y(0.05);
    ASSERT_TRUE(com.write(s));
    ASSERT_TRUE(stepUntil(rec, [&] { return rec.counts()[dds::topics::kComState] == 1; }));

    // A second, VOLATILE writer on the same topic: the recorder must subscribe again to match it.
    dds::Participant pub2("pub2", domain);
    dds::RawWriter foreign_vol(pub2, "foreign/x", "foreign::X");
    ASSERT_TRUE(stepUntil(rec, [&] { return foreign_vol.matched() >= 1; }));
    ASSERT_TRUE(foreign_vol.write(b2));
    ASSERT_TRUE(stepUntil(rec, [&] { return rec.counts()["foreign/x"] == 2; }));
    rec.finish();
    EXPECT_EQ(rec.dropped(), 0u);
  }
  const auto f = mcap::readMcap(out);
  EXPECT_FALSE(f.truncated) << f.truncation;
  ASSERT_TRUE(f.statistics.has_value());
  const mcap::Channel* foreign = nullptr;
  const mcap::Channel* known = nullptr;
  for (const auto& [id, c] : f.channels) {
    if (c.topic == "foreign/x") foreign = &c;
    if (c.topic == dds::topics::kComState) known = &c;
  }
  ASSERT_NE(foreign, nullptr);
  ASSERT_NE(known, nullptr);
  EXPECT_EQ(foreign->schema_id, 0);
  EXPECT_EQ(foreign->metadata.at("dds.type_name"), "foreign::X");
  EXPECT_EQ(foreign->message_encoding, "cdr");
  const auto* schema = f.schemaOf(*known);
  ASSERT_NE(schema, nullptr);
  EXPECT_EQ(schema->name, "walk::msg::ComState");
  EXPECT_EQ(schema->encoding, "omgidl");
  const std::string idl(schema->data.begin(), schema->data.end());
  EXPECT_NE(idl.find("struct ComState"), std::string::npos);
  std::vector<std::vector<std::uint8_t>> foreign_payloads;
  for (const auto& m : f.messages) {
    if (m.channel_id == foreign->id) foreign_payloads.push_back(m.data);
    if (m.channel_id == known->id) {
      msg::ComState s;
      ASSERT_TRUE(dds::decodeCdr(m.data, s));
      EXPECT_EQ(s.tick(), 42u);
      EXPECT_EQ(s.com_position().y(), 0.05);
      EXPECT_GE(m.log_time + 1'000'000, m.publish_time);  // reception after the source time
    }
  }
  ASSERT_EQ(foreign_payloads.size(), 2u);
  EXPECT_EQ(foreign_payloads[0], b1);
  EXPECT_EQ(foreign_payloads[1], b2);
  std::remove(out.c_str());
}

TEST(Recorder, TopicFilter) {
  const int domain = walk::testing::uniqueTestDomainId();
  const std::string out = tempPath("recorder_filter");
  dds::Participant pub("pub", domain);
  dds::RawWriter a(pub, "keep/me", "foreign::A");
  dds::RawWriter b(pub, "drop/me", "foreign::B");
  RecorderConfig cfg;
  cfg.domain = domain;
  cfg.out = out;
  cfg.topics = {"keep/me"};
  {
    Recorder rec(cfg);
    rec.start();
    ASSERT_TRUE(stepUntil(rec, [&] { return a.matched() >= 1; }));
    const std::vector<std::uint8_t> bytes = {0, 1, 0, 0, 9, 9, 9, 9};
    ASSERT_TRUE(a.write(bytes));
    ASSERT_TRUE(b.write(bytes));
    ASSERT_TRUE(stepUntil(rec, [&] { return rec.counts()["keep/me"] == 1; }));
    rec.step(50ms);
    EXPECT_EQ(b.matched(), 0);
    EXPECT_EQ(rec.counts().count("drop/me"), 0u);
  }
  const auto f = mcap::readMcap(out);
  for (const auto& [id, c] : f.channels) EXPECT_EQ(c.topic, "keep/me");
  std::remove(out.c_str());
}

TEST(Recorder, Ros2ProfileRecordsTheWalkMsgsTypesUnderRos2Names) {
  const int domain = walk::testing::uniqueTestDomainId();
  const std::string out = tempPath("recorder_ros2");
  dds::Participant pub("pub", domain);
  dds::Writer<msg::ComState> com(pub, dds::topics::kComState);
  dds::RawWriter viz(pub, "viz/scene", "foxglove::SceneUpdate");  // a known type without a walk_msgs definition
  dds::RawWriter foreign(pub, "foreign/x", "foreign::X");
  RecorderConfig cfg;
  cfg.domain = domain;
  cfg.out = out;
  cfg.profile = Profile::kRos2;
  {
    Recorder rec(cfg);
    rec.start();
    ASSERT_TRUE(stepUntil(rec, [&] { return com.matched() >= 1; }));
    msg::ComState s;
    s.tick(7);
    s.com_position().z(0.8);
    s.stance(2);
    ASSERT_TRUE(com.write(s));
    ASSERT_TRUE(stepUntil(rec, [&] { return rec.counts()[dds::topics::kComState] == 1; }));
    rec.step(100ms);
    EXPECT_EQ(viz.matched(), 0);
    EXPECT_EQ(foreign.matched(), 0);
    EXPECT_EQ(rec.counts().size(), 2u);  // estimator/com_state and the recorder's own system/status
  }
  auto f = mcap::readMcap(out);
  EXPECT_EQ(f.profile, "ros2");
  const mcap::Channel* c = nullptr;
  for (const auto& [id, ch] : f.channels) {
    EXPECT_EQ(ch.topic.rfind("/walk/", 0), 0u) << ch.topic;
    if (ch.topic == "/walk/estimator/com_state") c = &ch;
  }
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->message_encoding, "cdr");
  const std::string qos = c->metadata.at("offered_qos_profiles");
  EXPECT_NE(qos.find("  reliability: 1\n  durability: 1\n"), std::string::npos) << qos;
  const auto* schema = f.schemaOf(*c);
  ASSERT_NE(schema, nullptr);
  EXPECT_EQ(schema->name, "walk_msgs/msg/ComState");
  EXPECT_EQ(schema->encoding, "ros2msg");
  const std::string text(schema->data.begin(), schema->data.end());
  EXPECT_NE(text.find("\nint32 stance"), std::string::npos) << text;
  EXPECT_NE(text.find(std::string(80, '=') + "\nMSG: walk_msgs/msg/Vec3\n"), std::string::npos) << text;

  // Our tools read it under the plain names; the payload is our CDR.
  mcap::usePlainNames(f);
  c = nullptr;
  for (const auto& [id, ch] : f.channels)
    if (ch.topic == dds::topics::kComState) c = &ch;
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(f.schemaOf(*c)->name, "walk::msg::ComState");
  int n = 0;
  for (const auto& m : f.messages) {
    if (m.channel_id != c->id) continue;
    msg::ComState got;
    ASSERT_TRUE(dds::decodeCdr(m.data, got));
    EXPECT_EQ(got.tick(), 7u);
    EXPECT_EQ(got.com_position().z(), 0.8);
    ++n;
  }
  EXPECT_EQ(n, 1);
  std::remove(out.c_str());
}

TEST(Recorder, OfferedQosProfilesInRosbag2Form) {
  dds::DiscoveredEndpoint a, b;
  a.reliable = false;
  a.transient_local = false;
  b.reliable = true;
  b.transient_local = true;
  b.deadline_s = 0.05;
  b.lease_s = 5.0;
  const std::string infinite = "    sec: 9223372036\n    nsec: 854775807\n";
  EXPECT_EQ(offeredQosProfilesYaml({a, b}),
            "- history: 3\n  depth: 0\n  reliability: 2\n  durability: 2\n"
            "  deadline:\n" + infinite + "  lifespan:\n" + infinite + "  liveliness: 1\n"
            "  liveliness_lease_duration:\n" + infinite + "  avoid_ros_namespace_conventions: false\n"
            "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 1\n"
            "  deadline:\n    sec: 0\n    nsec: 50000000\n  lifespan:\n" + infinite + "  liveliness: 1\n"
            "  liveliness_lease_duration:\n    sec: 5\n    nsec: 0\n  avoid_ros_namespace_conventions: false\n");
  EXPECT_EQ(parseProfile("ros2"), Profile::kRos2);
  EXPECT_EQ(parseProfile("omgidl"), Profile::kOmgIdl);
  EXPECT_THROW(parseProfile("rosbag"), std::invalid_argument);
}

}  // namespace
}  // namespace walk::recorder
