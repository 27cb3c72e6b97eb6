#include <cmath>
#include <cstdlib>
#include <unistd.h>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/dds/discovery_monitor.hpp"
#include "common/dds/domain_lock.hpp"
#include "common/dds/mailbox.hpp"
#include "common/dds/naming.hpp"
#include "common/dds/options.hpp"
#include "common/dds/msg_json.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/raw.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "tests/support/test_domain.hpp"

namespace walk::dds {
namespace {

using namespace std::chrono_literals;
using walk::msg::PlantState;
using walk::testing::uniqueTestDomainId;

PlantState makeState(std::uint64_t i) {
  PlantState s;
  s.tick(i);
  s.time(0.001 * static_cast<double>(i));
  std::vector<std::string> names;
  std::vector<double> q;
  std::vector<double> qd;
  for (int j = 0; j < 12; ++j) {
    names.push_back("joint_" + std::to_string(j));
    q.push_back(static_cast<double>(i) + 0.01 * j);
    qd.push_back(-static_cast<double>(i) * 0.5 + j);
  }
  s.joint_names(names);
  s.q(q);
  s.qd(qd);
  s.imu_orientation().w(1.0);
  s.imu_angular_velocity().z(0.25 * static_cast<double>(i));
  s.ankle_left().force().z(100.0 + static_cast<double>(i));
  s.ankle_right().torque().x(-1e-3 * static_cast<double>(i));
  return s;
}

void expectStateEq(const PlantState& a, const PlantState& b) {
  EXPECT_EQ(a.tick(), b.tick());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.joint_names(), b.joint_names());
  EXPECT_EQ(a.q(), b.q());
  EXPECT_EQ(a.qd(), b.qd());
  EXPECT_EQ(a.imu_orientation().w(), b.imu_orientation().w());
  EXPECT_EQ(a.imu_angular_velocity().z(), b.imu_angular_velocity().z());
  EXPECT_EQ(a.ankle_left().force().z(), b.ankle_left().force().z());
  EXPECT_EQ(a.ankle_right().torque().x(), b.ankle_right().torque().x());
}

// Sets or unsets environment variables for one scope and restores what was there before.
class ScopedEnv {
 public:
  ScopedEnv() = default;
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;
  ~ScopedEnv() {
    for (auto it = saved_.rbegin(); it != saved_.rend(); ++it) {
      if (it->second) ::setenv(it->first.c_str(), it->second->c_str(), 1);
      else ::unsetenv(it->first.c_str());
    }
  }
  /// nullptr unsets.
  void set(const std::string& name, const char* value) {
    const char* old = std::getenv(name.c_str());
    saved_.emplace_back(name, old ? std::optional<std::string>(old) : std::nullopt);
    if (value) ::setenv(name.c_str(), value, 1);
    else ::unsetenv(name.c_str());
  }

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

const char* const kOptionVariables[] = {
    "WALK_DOMAIN_ID",    "WALK_QOS_FILE",          "WALK_DDS_INTERFACE", "WALK_DISCOVERY_SERVER",
    "WALK_DDS_NO_SHM",   "WALK_SECURITY_DIR",      "WALK_SECURITY_IDENTITY", "WALK_DDS_SPIN_US",
    "WALK_OWNED_DEADLINE_MS"};

std::string optionsError(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Options, UnsetOrEmptyGivesTheDefaults) {
  for (const char* value : {static_cast<const char*>(nullptr), ""}) {
    ScopedEnv env;
    for (const char* v : kOptionVariables) env.set(v, value);
    const ParticipantOptions o = optionsFromEnvironment();
    const ParticipantOptions d;
    EXPECT_EQ(o.domain_id, d.domain_id);
    EXPECT_EQ(o.qos_file, "");
    EXPECT_EQ(o.interface_address, "");
    EXPECT_EQ(o.discovery_server, "");
    EXPECT_FALSE(o.no_shm);
    EXPECT_EQ(o.security_dir, "");
    EXPECT_EQ(o.security_identity, "");
    EXPECT_EQ(o.spin_us, 0);
    EXPECT_EQ(o.owned_deadline_ms, 0.0);
  }
  ScopedEnv env;
  env.set("WALK_DDS_NAMING", nullptr);
  EXPECT_EQ(namingFromEnvironment(), Naming::kDds);
  env.set("WALK_DDS_NAMING", "");
  EXPECT_EQ(namingFromEnvironment(), Naming::kDds);
}

TEST(Options, GoodValuesParse) {
  ScopedEnv env;
  env.set("WALK_DOMAIN_ID", "17");
  env.set("WALK_QOS_FILE", "/some/qos.xml");
  env.set("WALK_DDS_INTERFACE", "127.0.0.1");
  env.set("WALK_DISCOVERY_SERVER", "127.0.0.1:11811");
  env.set("WALK_DDS_NO_SHM", "1");
  env.set("WALK_SECURITY_DIR", "/some/security");
  env.set("WALK_SECURITY_IDENTITY", "walk-mpc");
  env.set("WALK_DDS_SPIN_US", "250");
  env.set("WALK_OWNED_DEADLINE_MS", "20.000000");  // how walk-launch writes it (std::to_string)
  env.set("WALK_DDS_NAMING", "ros2");
  const ParticipantOptions o = optionsFromEnvironment();
  EXPECT_EQ(o.domain_id, 17);
  EXPECT_EQ(o.qos_file, "/some/qos.xml");
  EXPECT_EQ(o.interface_address, "127.0.0.1");
  EXPECT_EQ(o.discovery_server, "127.0.0.1:11811");
  EXPECT_TRUE(o.no_shm);
  EXPECT_EQ(o.security_dir, "/some/security");
  EXPECT_EQ(o.security_identity, "walk-mpc");
  EXPECT_EQ(o.spin_us, 250);
  EXPECT_EQ(o.owned_deadline_ms, 20.0);
  EXPECT_EQ(namingFromEnvironment(), Naming::kRos2);
  EXPECT_NO_THROW(validate(o));
  env.set("WALK_DDS_NO_SHM", "0");
  env.set("WALK_DDS_SPIN_US", "100000");
  env.set("WALK_DOMAIN_ID", "232");
  const ParticipantOptions p = optionsFromEnvironment();
  EXPECT_FALSE(p.no_shm);
  EXPECT_EQ(p.spin_us, 100000);
  EXPECT_EQ(p.domain_id, 232);
}

// A program's --domain and --no-shm over the environment: the domain replaces WALK_DOMAIN_ID's
// unless it is negative (not given); --no-shm can turn shared memory off, never back on.
TEST(Options, ProgramFlagsOverTheEnvironment) {
  ScopedEnv env;
  env.set("WALK_DOMAIN_ID", "17");
  env.set("WALK_DDS_NO_SHM", "0");
  env.set("WALK_DDS_SPIN_US", "250");
  EXPECT_EQ(optionsFromEnvironment(-1, false).domain_id, 17);
  EXPECT_EQ(optionsFromEnvironment(42, false).domain_id, 42);
  EXPECT_FALSE(optionsFromEnvironment(42, false).no_shm);
  EXPECT_TRUE(optionsFromEnvironment(42, true).no_shm);
  EXPECT_EQ(optionsFromEnvironment(42, true).spin_us, 250);  // the rest from the environment
  env.set("WALK_DDS_NO_SHM", "1");
  EXPECT_TRUE(optionsFromEnvironment(-1, false).no_shm);
  env.set("WALK_DOMAIN_ID", "x");
  EXPECT_NE(optionsError([] { optionsFromEnvironment(42, false); }).find("WALK_DOMAIN_ID"), std::string::npos);
}

// A bad value is an error naming the variable and the value, not a silent default (std::atol
// read "12x" as 12 and "abc" as 0).
TEST(Options, BadValuesNameTheVariable) {
  const std::vector<std::pair<const char*, std::vector<const char*>>> cases = {
      {"WALK_DDS_SPIN_US", {"12x", "-5", "abc", "100001", " ", " 5", "1e3", "99999999999999999999"}},
      {"WALK_DOMAIN_ID", {"abc", "-1", "233", "17x", " 17"}},
      {"WALK_OWNED_DEADLINE_MS", {"abc", "-5", "0", "20ms", "60001", "nan", "inf", " 20"}},
      {"WALK_DDS_NO_SHM", {"yes", "2", "true"}},
      {"WALK_DDS_INTERFACE", {"not-an-ip", "127.0.0"}},
      {"WALK_DISCOVERY_SERVER", {"127.0.0.1", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536", "127.0.0.1:7400x",
                                 "host:7400", "127.0.0.1: 7400"}},
  };
  for (const auto& [name, values] : cases) {
    for (const char* bad : values) {
      ScopedEnv env;
      for (const char* v : kOptionVariables) env.set(v, nullptr);
      env.set(name, bad);
      const std::string err = optionsError([] { optionsFromEnvironment(); });
      EXPECT_NE(err.find(name), std::string::npos) << name << "='" << bad << "' accepted or unnamed: " << err;
      EXPECT_NE(err.find(std::string("'") + bad + "'"), std::string::npos) << err;
    }
  }
  ScopedEnv env;
  env.set("WALK_DDS_NAMING", "ROS2");
  const std::string err = optionsError([] { namingFromEnvironment(); });
  EXPECT_NE(err.find("WALK_DDS_NAMING"), std::string::npos) << err;
}

TEST(Options, ValidateNamesTheField) {
  ParticipantOptions o;
  o.spin_us = -5;
  EXPECT_NE(optionsError([&] { validate(o); }).find("spin_us"), std::string::npos);
  o = {};
  o.owned_deadline_ms = 70000;
  EXPECT_NE(optionsError([&] { validate(o); }).find("owned_deadline_ms"), std::string::npos);
  o = {};
  o.domain_id = 233;
  EXPECT_NE(optionsError([&] { validate(o); }).find("domain id"), std::string::npos);
  o = {};
  o.discovery_server = "127.0.0.1";
  EXPECT_NE(optionsError([&] { validate(o); }).find("discovery_server"), std::string::npos);
  o = {};
  o.interface_address = "nowhere";
  EXPECT_NE(optionsError([&] { validate(o); }).find("interface_address"), std::string::npos);
  EXPECT_THROW(Participant("bad-options", o), std::invalid_argument);
}

// Readers take their polling time from their participant's options (walk-launch --spin-us sets
// WALK_DDS_SPIN_US for its children), read once when the participant is made.
TEST(Mailbox, SpinTimeFromTheParticipant) {
  EXPECT_EQ(Mailbox<int>(4).spinMicroseconds(), 0);
  EXPECT_EQ(Mailbox<int>(4, 250).spinMicroseconds(), 250);
  ParticipantOptions o;
  o.domain_id = uniqueTestDomainId();
  o.spin_us = 250;
  Participant p("spin", o);
  EXPECT_EQ(p.options().spin_us, 250);
  Reader<PlantState> r(p, topics::kPlantState);
  EXPECT_EQ(r.spinMicroseconds(), 250);
  ScopedEnv env;
  env.set("WALK_DDS_SPIN_US", "12x");
  try {
    Participant bad("spin-bad", o.domain_id);
    ADD_FAILURE() << "WALK_DDS_SPIN_US='12x' accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("WALK_DDS_SPIN_US"), std::string::npos) << e.what();
  }
  env.set("WALK_DDS_SPIN_US", "40");
  Participant q("spin-env", o.domain_id);
  Reader<PlantState> s(q, topics::kPlantState);
  EXPECT_EQ(s.spinMicroseconds(), 40);
}

TEST(Mailbox, DropsOldestWhenFull) {
  Mailbox<int> box(3);
  for (int i = 0; i < 5; ++i) box.push(int(i));
  EXPECT_EQ(box.dropped(), 2u);
  EXPECT_EQ(box.received(), 5u);
  int v = -1;
  ASSERT_TRUE(box.take(v));
  EXPECT_EQ(v, 2);
  EXPECT_EQ(*box.latest(), 4);
  ASSERT_TRUE(box.waitForSample(v, 10ms));
  EXPECT_EQ(v, 3);
  ASSERT_TRUE(box.take(v));
  EXPECT_FALSE(box.take(v));
  EXPECT_FALSE(box.waitForSample(v, 10ms));
}

TEST(Codec, RoundTripAndRejectsGarbage) {
  const PlantState s = makeState(42);
  const auto bytes = encodeCdr(s);
  ASSERT_GT(bytes.size(), 4u);
  EXPECT_EQ(bytes[0], 0);
  EXPECT_EQ(bytes[1], 1);  // CDR little endian
  PlantState back;
  ASSERT_TRUE(decodeCdr(bytes, back));
  expectStateEq(s, back);
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + 20);
  EXPECT_FALSE(decodeCdr(cut, back));
}

TEST(Participant, LoopbackTransportsOnly) {
  const int domain = uniqueTestDomainId();
  Participant a("loopback_a", domain);
  Participant b("loopback_b", domain);
  const auto t = a.transports();
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0], "UDPv4 whitelist=127.0.0.1");
  EXPECT_EQ(t[1], "SHM");

  // What a announces, as seen by b: only loopback UDP and shared memory unicast locators.
  std::vector<DiscoveredParticipant> seen;
  for (int i = 0; i < 200 && seen.empty(); ++i) {
    for (const auto& p : b.participants()) {
      if (p.name == "loopback_a") seen.push_back(p);
    }
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(seen.size(), 1u);
  ASSERT_FALSE(seen[0].unicast_locators.empty());
  // (Fast DDS keeps only the shared-memory locators of a same-host peer.)
  for (const auto& l : seen[0].unicast_locators) {
    const bool udp_lo = l.rfind("UDPv4:127.0.0.1:", 0) == 0;
    const bool shm = l.rfind("SHM:", 0) == 0;
    EXPECT_TRUE(udp_lo || shm) << "unexpected locator " << l;
  }
  for (const auto& l : seen[0].multicast_locators) {
    EXPECT_EQ(l.rfind("UDPv4:239.255.0.1:", 0), 0u) << "unexpected multicast locator " << l;
  }
}

TEST(Participant, InterfaceOverride) {
  ::setenv("WALK_DDS_INTERFACE", "127.0.0.1", 1);
  {
    Participant p("iface", uniqueTestDomainId());
    const auto t = p.transports();
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[0], "UDPv4 whitelist=127.0.0.1");
    EXPECT_EQ(t[1], "SHM");
  }
  ::setenv("WALK_DDS_INTERFACE", "not-an-ip", 1);
  EXPECT_THROW(Participant("bad_iface", uniqueTestDomainId()), std::invalid_argument);
  ::unsetenv("WALK_DDS_INTERFACE");
  ::setenv("WALK_DISCOVERY_SERVER", "127.0.0.1", 1);
  EXPECT_THROW(Participant("bad_server", uniqueTestDomainId()), std::invalid_argument);
  ::unsetenv("WALK_DISCOVERY_SERVER");
}

TEST(Participant, MissingQosFileIsAClearError) {
  ::setenv("WALK_QOS_FILE", "/nonexistent/walk_qos.xml", 1);
  try {
    Participant p("noqos", uniqueTestDomainId());
    ::unsetenv("WALK_QOS_FILE");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    ::unsetenv("WALK_QOS_FILE");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/walk_qos.xml"), std::string::npos) << e.what();
  }
}

TEST(Participant, BadDomainFromEnv) {
  ::setenv("WALK_DOMAIN_ID", "abc", 1);
  EXPECT_THROW(domainIdFromEnv(), std::invalid_argument);
  ::setenv("WALK_DOMAIN_ID", "17", 1);
  EXPECT_EQ(domainIdFromEnv(), 17);
  ::unsetenv("WALK_DOMAIN_ID");
  EXPECT_EQ(domainIdFromEnv(), 0);
}

TEST(WriterReader, ThousandStatesNoLoss) {
  const int domain = uniqueTestDomainId();
  Participant pub("pub", domain);
  Participant sub("sub", domain);
  Writer<PlantState> writer(pub, topics::kPlantState);
  Reader<PlantState> reader(sub, topics::kPlantState, 2000);
  ASSERT_TRUE(writer.waitForMatched(1, 5s));
  ASSERT_TRUE(reader.waitForWriters(1, 5s));
  constexpr int kN = 1000;
  // KEEP_LAST 50 keeps every sample only while the writer is less than 50 ahead of the
  // acknowledgements (as in lockstep); the writer waits for them every 25 samples.
  bool writes_ok = true;
  std::thread producer([&] {
    for (int i = 0; i < kN && writes_ok; ++i) {
      writes_ok = writer.write(makeState(static_cast<std::uint64_t>(i)));
      if (i % 25 == 24) writes_ok = writes_ok && writer.waitForAcknowledgments(5s);
    }
  });
  std::vector<PlantState> got;
  PlantState s;
  while (static_cast<int>(got.size()) < kN && reader.waitForSample(s, 5s)) got.push_back(s);
  producer.join();
  EXPECT_TRUE(writes_ok);
  ASSERT_EQ(static_cast<int>(got.size()), kN);
  for (int i = 0; i < kN; ++i) {
    ASSERT_EQ(got[static_cast<std::size_t>(i)].tick(), static_cast<std::uint64_t>(i));
    expectStateEq(got[static_cast<std::size_t>(i)], makeState(static_cast<std::uint64_t>(i)));
  }
  EXPECT_EQ(reader.dropped(), 0u);
  ASSERT_TRUE(reader.latest().has_value());
  EXPECT_EQ(reader.latest()->tick(), static_cast<std::uint64_t>(kN - 1));
}

// Deleting endpoints after another participant of the same process is gone (Fast DDS 2.9's
// intraprocess delivery crashed here; walk_qos.xml turns it off).
TEST(WriterReader, EndpointsOutliveAnotherParticipant) {
  const int domain = uniqueTestDomainId();
  Participant a("a", domain);
  auto b = std::make_unique<Participant>("b", domain);
  auto rb = std::make_unique<Reader<PlantState>>(*b, topics::kPlantState);
  Writer<PlantState> wa(a, topics::kPlantState);
  ASSERT_TRUE(wa.waitForMatched(1, 5s));
  for (int i = 0; i < 5; ++i) {
    Reader<PlantState> ra(a, "test/other_" + std::to_string(i));
    ASSERT_TRUE(wa.write(makeState(1)));
  }
  rb.reset();
  b.reset();
  for (int i = 0; i < 20; ++i) {
    Reader<PlantState> ra(a, "test/after_" + std::to_string(i));
    ASSERT_TRUE(wa.write(makeState(2)));
  }
}

TEST(WriterReader, LateJoinerGetsLatestCommand) {
  const int domain = uniqueTestDomainId();
  Participant pub("pub", domain);
  Writer<walk::msg::WalkCommand> writer(pub, topics::kWalkCommand);
  for (unsigned id = 1; id <= 3; ++id) {
    walk::msg::WalkCommand c;
    c.id(id);
    c.steps(static_cast<int32_t>(id * 2));
    ASSERT_TRUE(writer.write(c));
  }
  Participant sub("late", domain);
  Reader<walk::msg::WalkCommand> reader(sub, topics::kWalkCommand);
  walk::msg::WalkCommand got;
  ASSERT_TRUE(reader.waitForSample(got, 5s));
  EXPECT_EQ(got.id(), 3u);
  EXPECT_EQ(got.steps(), 6);
  EXPECT_FALSE(reader.waitForSample(got, 300ms)) << "got stale command " << got.id();
}

TEST(WriterReader, LateJoinerGetsLatestStatusOfEachService) {
  const int domain = uniqueTestDomainId();
  Participant a("a", domain);
  Participant b("b", domain);
  StatusPublisher sa(a, "svc_a");
  StatusPublisher sb(b, "svc_b");
  sa.publish(status::kStarting);
  sa.publish(status::kReady, 5, 0.005);
  sb.publish(status::kRunning, 6, 0.006);
  sb.publishError(status::kDegraded, "late input", 7, 0.007);
  Participant c("late", domain);
  Reader<walk::msg::ServiceStatus> reader(c, topics::kStatus);
  std::map<std::string, walk::msg::ServiceStatus> latest;
  walk::msg::ServiceStatus st;
  while (latest.size() < 2 && reader.waitForSample(st, 5s)) latest[st.who()] = st;
  ASSERT_EQ(latest.size(), 2u);
  EXPECT_EQ(latest["svc_a"].state(), "ready");
  EXPECT_EQ(latest["svc_a"].tick(), 5u);
  EXPECT_EQ(latest["svc_b"].state(), "degraded");
  EXPECT_EQ(latest["svc_b"].last_error(), "late input");
  EXPECT_EQ(latest["svc_b"].pid(), static_cast<std::uint64_t>(getpid()));
}

TEST(Discovery, MonitorListsRemoteTopic) {
  const int domain = uniqueTestDomainId();
  Participant other("other", domain);
  Participant mine("monitor", domain);
  DiscoveryMonitor monitor(mine);
  Writer<walk::msg::ComState> w(other, "test/com_state_x");
  Reader<walk::msg::ComState> r(other, "test/com_state_x");
  ASSERT_TRUE(monitor.waitForTopic("test/com_state_x", 1, 1, 5s));
  bool found = false;
  for (const auto& t : monitor.topics()) {
    if (t.topic != "test/com_state_x") continue;
    found = true;
    EXPECT_EQ(t.type_name, "walk::msg::ComState");
    EXPECT_EQ(t.writers, 1);
    EXPECT_EQ(t.readers, 1);
  }
  EXPECT_TRUE(found);
  for (const auto& e : monitor.endpoints()) {
    if (e.topic == "test/com_state_x" && e.is_writer) {
      EXPECT_TRUE(e.reliable);
      EXPECT_TRUE(e.transient_local);  // state streams keep their history for late readers
      EXPECT_FALSE(e.keyed);
      EXPECT_FALSE(e.exclusive_ownership);
    }
  }
}

// WALK_OWNED_DEADLINE_MS replaces the QoS file's deadline of the exclusive-ownership plan stream
// (what walk-launch --realtime sets), as other participants discover it; a bad value is refused.
TEST(Discovery, OwnedDeadlineFromTheEnvironment) {
  const int domain = uniqueTestDomainId();
  Participant mine("monitor", domain);
  DiscoveryMonitor monitor(mine);
  auto deadlineOf = [&](int strength) {
    Participant other("other" + std::to_string(strength), domain);
    Writer<walk::msg::ComPlan> w(other, topics::kComPlan, strength);
    double d = -1;
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (d < 0 && std::chrono::steady_clock::now() < until) {
      for (const auto& e : monitor.endpoints())
        if (e.topic == topics::kComPlan && e.is_writer && e.exclusive_ownership) d = e.deadline_s;
      std::this_thread::sleep_for(10ms);
    }
    return d;
  };
  ::unsetenv("WALK_OWNED_DEADLINE_MS");
  EXPECT_NEAR(deadlineOf(10), 0.050, 1e-9);  // deploy/qos/walk_qos.xml
  ASSERT_EQ(::setenv("WALK_OWNED_DEADLINE_MS", "20", 1), 0);
  // The first writer may still be listed until its participant's removal reaches the monitor.
  const auto until = std::chrono::steady_clock::now() + 5s;
  double d = 0;
  while (std::chrono::steady_clock::now() < until) {
    d = deadlineOf(20);
    if (std::fabs(d - 0.020) < 1e-9) break;
  }
  EXPECT_NEAR(d, 0.020, 1e-9);
  for (const char* bad : {"abc", "-5", "0", "20ms"}) {
    ASSERT_EQ(::setenv("WALK_OWNED_DEADLINE_MS", bad, 1), 0);
    EXPECT_THROW(Participant("bad", domain), std::invalid_argument) << bad;
  }
  ::unsetenv("WALK_OWNED_DEADLINE_MS");
}

TEST(Raw, RawReaderBytesDecodeToPublishedValues) {
  const int domain = uniqueTestDomainId();
  Participant pub("pub", domain);
  Participant rec("rec", domain);
  Writer<PlantState> writer(pub, topics::kPlantState);
  DiscoveryMonitor monitor(rec);
  ASSERT_TRUE(monitor.waitForTopic(topics::kPlantState, 1, 0, 5s));
  auto rt = rawTopicFor(monitor.endpoints(), topics::kPlantState);
  ASSERT_TRUE(rt.has_value());
  EXPECT_EQ(rt->type_name, "walk::msg::PlantState");
  RawReader raw(rec, *rt);
  ASSERT_TRUE(raw.waitForWriters(1, 5s));
  ASSERT_TRUE(writer.waitForMatched(1, 5s));
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(writer.write(makeState(static_cast<std::uint64_t>(100 + i))));
  for (int i = 0; i < 20; ++i) {
    RawSample s;
    ASSERT_TRUE(raw.waitForSample(s, 5s)) << i;
    ASSERT_EQ(s.payload, encodeCdr(makeState(static_cast<std::uint64_t>(100 + i))));
    PlantState back;
    ASSERT_TRUE(decodeCdr(s.payload, back));
    expectStateEq(back, makeState(static_cast<std::uint64_t>(100 + i)));
    EXPECT_GT(s.meta.source_time_ns, 1'600'000'000LL * 1'000'000'000LL);
    EXPECT_GE(s.meta.reception_time_ns, s.meta.source_time_ns - 1'000'000);
  }
}

TEST(Raw, ForeignTypeRoundTrip) {
  const int domain = uniqueTestDomainId();
  Participant pub("foreign_pub", domain);
  Participant rec("rec", domain);
  RawWriter writer(pub, "foreign/blob", "foreign::pkg::Blob");
  DiscoveryMonitor monitor(rec);
  ASSERT_TRUE(monitor.waitForTopic("foreign/blob", 1, 0, 5s));
  auto rt = rawTopicFor(monitor.endpoints(), "foreign/blob");
  ASSERT_TRUE(rt.has_value());
  EXPECT_EQ(rt->type_name, "foreign::pkg::Blob");
  RawReader raw(rec, *rt);
  ASSERT_TRUE(writer.waitForMatched(1, 5s));
  ASSERT_TRUE(raw.waitForWriters(1, 5s));
  const std::vector<std::uint8_t> bytes = {0, 1, 0, 0, 5, 0, 0, 0, 'h', 'e', 'l', 'l', 'o', 0, 0, 0};
  ASSERT_TRUE(writer.write(bytes));
  RawSample s;
  ASSERT_TRUE(raw.waitForSample(s, 5s));
  EXPECT_EQ(s.payload, bytes);
}

TEST(Raw, MatchesKeyedExclusiveBestEffortWriter) {
  const int domain = uniqueTestDomainId();
  Participant pub("foreign_pub", domain);
  Participant rec("rec", domain);
  RawWriterOptions o;
  o.keyed = true;
  o.exclusive_ownership = true;
  o.ownership_strength = 10;
  o.best_effort = true;
  RawWriter writer(pub, "foreign/keyed", "foreign::pkg::Keyed", o);
  DiscoveryMonitor monitor(rec);
  ASSERT_TRUE(monitor.waitForTopic("foreign/keyed", 1, 0, 5s));
  auto rt = rawTopicFor(monitor.endpoints(), "foreign/keyed");
  ASSERT_TRUE(rt.has_value());
  EXPECT_TRUE(rt->keyed);
  EXPECT_TRUE(rt->exclusive_ownership);
  EXPECT_FALSE(rt->reliable);
  RawReader raw(rec, *rt);
  ASSERT_TRUE(writer.waitForMatched(1, 5s));
  ASSERT_TRUE(raw.waitForWriters(1, 5s));
  // A reader with the other ownership kind does not match (why the raw reader copies it).
  Participant other("other", domain);
  RawTopic wrong = *rt;
  wrong.exclusive_ownership = false;
  RawReader mismatched(other, wrong);
  const std::vector<std::uint8_t> bytes = {0, 1, 0, 0, 7, 0, 0, 0};
  RawSample s;
  for (int i = 0; i < 50 && raw.pending() == 0; ++i) {
    ASSERT_TRUE(writer.write(bytes));  // best effort: repeat until one arrives
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(raw.waitForSample(s, 1s));
  EXPECT_EQ(s.payload, bytes);
  EXPECT_EQ(mismatched.matched(), 0);
  EXPECT_EQ(mismatched.received(), 0u);
}

TEST(Json, DecodeToJsonHasAllFields) {
  const PlantState s = makeState(3);
  const auto bytes = encodeCdr(s);
  auto j = decodeToJson("walk::msg::PlantState", bytes.data(), bytes.size());
  ASSERT_TRUE(j.has_value());
  EXPECT_EQ((*j)["tick"], 3);
  EXPECT_EQ((*j)["q"].size(), 12u);
  EXPECT_DOUBLE_EQ((*j)["q"][2].get<double>(), 3.02);
  EXPECT_DOUBLE_EQ((*j)["ankle_left"]["force"]["z"].get<double>(), 103.0);
  EXPECT_FALSE(decodeToJson("foreign::Blob", bytes.data(), bytes.size()).has_value());
  std::vector<std::pair<std::string, nlohmann::json>> flat;
  flattenJson(*j, "", flat);
  bool found = false;
  for (const auto& [k, v] : flat) found = found || (k == "ankle_left.force.z" && v.get<double>() == 103.0);
  EXPECT_TRUE(found);
}

// The names ROS 2's rmw layer gives a topic /walk/plant/state of type walk_msgs/msg/PlantState
// (written out by hand from the convention), and back; other types are left alone.
TEST(Naming, Ros2NamesFollowTheRmwConventionAndMapBack) {
  setNaming(Naming::kRos2);
  EXPECT_EQ(wireTopic("plant/state", "walk::msg::PlantState"), "rt/walk/plant/state");
  EXPECT_EQ(wireType("walk::msg::PlantState"), "walk_msgs::msg::dds_::PlantState_");
  EXPECT_EQ(plainTopic("rt/walk/plant/state", "walk_msgs::msg::dds_::PlantState_"), "plant/state");
  EXPECT_EQ(plainType("walk_msgs::msg::dds_::PlantState_"), "walk::msg::PlantState");
  EXPECT_EQ(wireTopic("viz/scene", "foxglove::SceneUpdate"), "viz/scene");
  EXPECT_EQ(wireType("foxglove::SceneUpdate"), "foxglove::SceneUpdate");
  EXPECT_EQ(plainTopic("rt/chatter", "std_msgs::msg::dds_::String_"), "rt/chatter");
  setNaming(Naming::kDds);
  EXPECT_EQ(wireTopic("plant/state", "walk::msg::PlantState"), "plant/state");
  EXPECT_EQ(plainType("walk_msgs::msg::dds_::PlantState_"), "walk_msgs::msg::dds_::PlantState_");
}

// Run domains: a domain this process holds is its own (held again: yes) and refused to another
// process (util-linux flock(1) on the same lock file, an independent implementation); a second
// reservation gives another domain; the range is checked.
TEST(DomainLock, AHeldDomainIsRefusedToAnotherProcessUntilThisOneExits) {
  const int d = reserveDomain(static_cast<unsigned>(getpid()));
  EXPECT_GE(d, kFirstRunDomain);
  EXPECT_LE(d, kLastRunDomain);
  EXPECT_TRUE(holdDomain(d));
  const int e = reserveDomain(static_cast<unsigned>(getpid()));
  EXPECT_NE(e, d);
  const std::string lock = "/tmp/walk-dds-domains/" + std::to_string(d) + ".lock";
  if (std::system("command -v flock > /dev/null 2>&1") != 0) GTEST_SKIP() << "no flock(1) on this machine";
  EXPECT_NE(std::system(("flock -n " + lock + " true").c_str()), 0) << "another process took " << lock;
  // A domain nobody holds is free to another process.
  int free_domain = -1;
  for (int k = kFirstRunDomain; k <= kLastRunDomain && free_domain < 0; ++k) {
    if (k == d || k == e) continue;
    const std::string f = "/tmp/walk-dds-domains/" + std::to_string(k) + ".lock";
    if (std::system(("flock -n " + f + " true").c_str()) == 0) free_domain = k;
  }
  EXPECT_GE(free_domain, 0);
  EXPECT_THROW(holdDomain(kLastRunDomain + 1), std::invalid_argument);
  EXPECT_THROW(holdDomain(-1), std::invalid_argument);
}

}  // namespace
}  // namespace walk::dds
