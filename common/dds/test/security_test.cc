// DDS Security in the participant: identity lookup, clear errors, and that two participants with
// identities from one CA talk while one without credentials, or from another CA, does not.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "common/dds/types.hpp"
#include "tests/support/test_domain.hpp"
#include <functional>
#include <thread>

namespace fs = std::filesystem;
using walk::dds::Participant;
using namespace std::chrono_literals;

namespace {

class EnvGuard {
 public:
  explicit EnvGuard(const char* name) : name_(name) {
    const char* v = std::getenv(name);
    had_ = v != nullptr;
    if (had_) old_ = v;
  }
  ~EnvGuard() {
    if (had_) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

fs::path tempDir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("walk-security-test-" + tag + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string what(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// Runs make-security.sh into `dir`; false if openssl or the script is missing.
bool makeSecurity(const fs::path& dir) {
  const std::string cmd = std::string("bash '") + WALK_SOURCE_DIR + "/deploy/security/make-security.sh' '" +
                          dir.string() + "' > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace

TEST(SecurityIdentity, LongestPrefixAtDashBoundary) {
  EnvGuard g("WALK_SECURITY_IDENTITY");
  unsetenv("WALK_SECURITY_IDENTITY");
  const fs::path d = tempDir("ids");
  for (const char* id : {"walk-mpc", "walk-mpc-standby", "walk-recorder", "walkctl"})
    fs::create_directories(d / "identities" / id);
  EXPECT_EQ(walk::dds::securityIdentities(d.string()),
            (std::vector<std::string>{"walk-mpc", "walk-mpc-standby", "walk-recorder", "walkctl"}));
  EXPECT_EQ(walk::dds::securityIdentityFor(d.string(), "walk-mpc"), "walk-mpc");
  EXPECT_EQ(walk::dds::securityIdentityFor(d.string(), "walk-mpc-standby"), "walk-mpc-standby");
  EXPECT_EQ(walk::dds::securityIdentityFor(d.string(), "walk-mpc-2"), "walk-mpc");
  EXPECT_EQ(walk::dds::securityIdentityFor(d.string(), "walk-recorder-status"), "walk-recorder");
  // Not at a '-' boundary: no identity.
  const std::string err = what([&] { walk::dds::securityIdentityFor(d.string(), "walk-mpcx"); });
  EXPECT_NE(err.find("'walk-mpcx' has no identity"), std::string::npos) << err;
  EXPECT_NE(err.find("walk-mpc-standby"), std::string::npos) << err;  // lists what exists
  fs::remove_all(d);
}

TEST(SecurityIdentity, EnvOverrideMustExist) {
  EnvGuard g("WALK_SECURITY_IDENTITY");
  const fs::path d = tempDir("env");
  fs::create_directories(d / "identities" / "walk-planner");
  setenv("WALK_SECURITY_IDENTITY", "walk-planner", 1);
  const auto requested = [] { return walk::dds::optionsFromEnvironment().security_identity; };
  EXPECT_EQ(walk::dds::securityIdentityFor(d.string(), "anything", requested()), "walk-planner");
  setenv("WALK_SECURITY_IDENTITY", "walk-root", 1);
  const std::string err = what([&] { walk::dds::securityIdentityFor(d.string(), "anything", requested()); });
  EXPECT_NE(err.find("WALK_SECURITY_IDENTITY='walk-root'"), std::string::npos) << err;
  fs::remove_all(d);
}

TEST(SecurityParticipant, UnknownIdentityAndMissingFilesAreClearErrors) {
  EnvGuard g1("WALK_SECURITY_DIR"), g2("WALK_SECURITY_IDENTITY");
  unsetenv("WALK_SECURITY_IDENTITY");
  const fs::path d = tempDir("files");
  fs::create_directories(d / "identities" / "walk-planner");
  setenv("WALK_SECURITY_DIR", d.c_str(), 1);
  std::string err = what([] { Participant p("foreign-tool", walk::testing::uniqueTestDomainId()); });
  EXPECT_NE(err.find("'foreign-tool' has no identity"), std::string::npos) << err;
  err = what([] { Participant p("walk-planner", walk::testing::uniqueTestDomainId()); });
  EXPECT_NE(err.find("ca.pem"), std::string::npos) << err;
  EXPECT_NE(err.find("make-security.sh"), std::string::npos) << err;
  fs::remove_all(d);
}

TEST(SecurityParticipant, SameCaTalksOtherCaAndNoneDoNot) {
  EnvGuard g1("WALK_SECURITY_DIR"), g2("WALK_SECURITY_IDENTITY");
  unsetenv("WALK_SECURITY_IDENTITY");
  const fs::path ours = tempDir("ours"), theirs = tempDir("theirs");
  if (!makeSecurity(ours) || !makeSecurity(theirs)) GTEST_SKIP() << "make-security.sh failed (openssl?)";
  const int domain = walk::testing::uniqueTestDomainId();
  setenv("WALK_SECURITY_DIR", ours.c_str(), 1);
  Participant plant("walk-lipm-plant", domain);
  Participant estimator("walk-estimator", domain);
  EXPECT_EQ(plant.securityIdentity(), "walk-lipm-plant");
  for (const auto& t : plant.transports()) EXPECT_EQ(t.find("SHM"), std::string::npos) << t;
  walk::dds::Writer<walk::msg::PlantState> w(plant, walk::dds::topics::kPlantState);
  walk::dds::Reader<walk::msg::PlantState> r(estimator, walk::dds::topics::kPlantState);
  // Another CA, and no security at all.
  setenv("WALK_SECURITY_DIR", theirs.c_str(), 1);
  Participant forged("walk-estimator", domain);
  walk::dds::Reader<walk::msg::PlantState> r_forged(forged, walk::dds::topics::kPlantState);
  unsetenv("WALK_SECURITY_DIR");
  Participant anon("anon", domain);
  EXPECT_TRUE(anon.securityIdentity().empty());
  walk::dds::Reader<walk::msg::PlantState> r_anon(anon, walk::dds::topics::kPlantState);

  ASSERT_TRUE(r.waitForWriters(1, 20s));
  walk::msg::PlantState s;
  s.tick(42);
  ASSERT_TRUE(w.write(s));
  walk::msg::PlantState got;
  ASSERT_TRUE(r.waitForSample(got, 5s));
  EXPECT_EQ(got.tick(), 42u);
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(w.matched(), 1);  // the estimator only
  EXPECT_EQ(r_forged.matched(), 0);
  EXPECT_EQ(r_anon.matched(), 0);
  EXPECT_EQ(r_forged.received(), 0u);
  EXPECT_EQ(r_anon.received(), 0u);
  // Access control: the estimator may not publish plant/state.
  const std::string err = what([&] { walk::dds::Writer<walk::msg::PlantState> bad(estimator, walk::dds::topics::kPlantState); });
  EXPECT_NE(err.find("plant/state"), std::string::npos) << err;
  fs::remove_all(ours);
  fs::remove_all(theirs);
}
