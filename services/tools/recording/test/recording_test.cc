// The shared recording reader: several files of one run in order, the per-tick table (first
// sample of a tick wins), undecodable samples counted, rosbag2 names, truncated files named.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/dds/types.hpp"
#include "services/tools/recording/recording.hpp"

namespace walk::recording {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".mcap")).string();
}

// A file with ground truth and plant state for ticks [from, to), a CoM plan every 5 ticks with
// time = tick / 1000, and optionally one footstep plan before `from`.
void writeRun(const std::string& path, std::uint64_t from, std::uint64_t to, const mcap::WriterOptions& options = {},
              const std::string& prefix = "", const std::string& type_prefix = "walk::msg::") {
  mcap::McapWriter w;
  w.open(path, options);
  const auto cg = w.addChannel(w.addSchema(type_prefix + "GroundTruth", "omgidl", "-"), prefix + "plant/ground_truth", "cdr");
  const auto cs = w.addChannel(w.addSchema(type_prefix + "PlantState", "omgidl", "-"), prefix + "plant/state", "cdr");
  const auto cp = w.addChannel(w.addSchema(type_prefix + "ComPlan", "omgidl", "-"), prefix + "mpc/com_plan", "cdr");
  const auto cf = w.addChannel(w.addSchema(type_prefix + "FootstepPlan", "omgidl", "-"), prefix + "planner/footstep_plan", "cdr");
  std::uint32_t seq = 0;
  msg::FootstepPlan f;
  f.tick(from);
  const auto fb = dds::encodeCdr(f);
  w.write(cf, seq++, 1, 1, fb.data(), fb.size());
  for (std::uint64_t k = from; k < to; ++k) {
    const std::uint64_t ns = 1'000'000 * k;
    msg::GroundTruth g;
    g.tick(k);
    g.time(1e-3 * static_cast<double>(k));
    g.com_position().y(0.001 * static_cast<double>(k));
    const auto gb = dds::encodeCdr(g);
    w.write(cg, seq++, ns, ns, gb.data(), gb.size());
    msg::PlantState s;
    s.tick(k);
    const auto sb = dds::encodeCdr(s);
    w.write(cs, seq++, ns + 10, ns + 5, sb.data(), sb.size());
    if (k % 5 == 0) {
      msg::ComPlan p;
      p.tick(k);
      p.time(1e-3 * static_cast<double>(k));
      p.horizon().resize(1);
      const auto pb = dds::encodeCdr(p);
      w.write(cp, seq++, ns + 100, ns + 90, pb.data(), pb.size());
    }
  }
  w.close();
}

TEST(Recording, FilesOfOneRunInOrderWithTheirTickTable) {
  const std::string a = tempPath("recording_a"), b = tempPath("recording_b");
  writeRun(a, 0, 100);
  writeRun(b, 95, 200);  // a restarted recorder: its first ticks overlap the first file's last
  const Recording rec = read({a, b});
  ASSERT_EQ(rec.files.size(), 2u);
  EXPECT_FALSE(rec.truncated);
  EXPECT_EQ(rec.truth.size(), 100u + 105u);
  EXPECT_EQ(rec.topics.at("plant/ground_truth").count, 205u);
  EXPECT_EQ(rec.topics.at("plant/ground_truth").type, "walk::msg::GroundTruth");
  EXPECT_EQ(rec.topics.at("mpc/com_plan").count, 20u + 21u);
  EXPECT_EQ(rec.topics.at("planner/footstep_plan").count, 2u);
  // Channels renumbered: the raw messages of the two files keep their own topics.
  EXPECT_EQ(rec.raw.channels.size(), 8u);
  EXPECT_EQ(rec.raw.messages.size(), rec.truth.size() * 2 + rec.plans.size() + rec.footstep_plans.size());
  // One row per tick, 0..199; a tick recorded twice keeps its first sample (the first file's).
  ASSERT_EQ(rec.ticks.size(), 200u);
  const TickRow* r97 = rec.row(97);
  ASSERT_NE(r97, nullptr);
  EXPECT_EQ(r97->truth, 97u);
  EXPECT_EQ(rec.truth[r97->truth].seq < rec.truth[100].seq, true);
  EXPECT_EQ(rec.truthAt(150)->tick(), 150u);
  EXPECT_DOUBLE_EQ(rec.truthAt(150)->com_position().y(), 0.150);
  EXPECT_EQ(rec.stateAt(150)->tick(), 150u);
  EXPECT_EQ(rec.row(150)->command, TickRow::kNone);
  EXPECT_EQ(rec.planOfTick(151), nullptr);
  EXPECT_EQ(rec.planOfTick(150)->tick(), 150u);
  // Recorded order over both files.
  for (std::size_t i = 1; i < rec.truth.size(); ++i) EXPECT_LT(rec.truth[i - 1].seq, rec.truth[i].seq);
  // The plan in force: the last at or before the tick, no older than max_age.
  EXPECT_EQ(rec.planInForce(153, 100)->msg.tick(), 150u);
  EXPECT_EQ(rec.planInForce(155, 100)->msg.tick(), 155u);
  EXPECT_EQ(rec.planInForce(153, 2), nullptr);
  EXPECT_EQ(rec.planInForce(1000, 100), nullptr);
  // The footstep plan before a sample: the first file's before the second file's first sample.
  EXPECT_EQ(rec.footstepPlanBefore(rec.truth[0].seq)->msg.tick(), 0u);
  EXPECT_EQ(rec.footstepPlanBefore(rec.truth.back().seq)->msg.tick(), 95u);
  EXPECT_EQ(rec.footstepPlanBefore(0), nullptr);
  EXPECT_EQ(rec.truth[1].log_ns, 1'000'000u);
  EXPECT_EQ(rec.states[1].publish_ns, 1'000'005u);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(Recording, UndecodableSamplesAreCountedAndLeftOut) {
  const std::string path = tempPath("recording_bad");
  {
    mcap::McapWriter w;
    w.open(path);
    const auto cs = w.addChannel(w.addSchema("walk::msg::PlantState", "omgidl", "-"), "plant/state", "cdr");
    // Ground truth's topic with another type's samples: not decoded as ground truth.
    const auto cg = w.addChannel(w.addSchema("walk::msg::ComState", "omgidl", "-"), "plant/ground_truth", "cdr");
    const auto co = w.addChannel(0, "other/topic", "cdr");
    msg::PlantState s;
    s.tick(7);
    const auto good = dds::encodeCdr(s);
    w.write(cs, 0, 1, 1, good.data(), good.size());
    const std::uint8_t garbage[] = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f, 0x01};
    w.write(cs, 1, 2, 2, garbage, sizeof garbage);
    msg::ComState c;
    c.tick(8);
    const auto cb = dds::encodeCdr(c);
    w.write(cg, 2, 3, 3, cb.data(), cb.size());
    w.write(co, 3, 4, 4, garbage, sizeof garbage);
    w.close();
  }
  const Recording rec = read(path);
  EXPECT_EQ(rec.topics.at("plant/state").count, 2u);
  EXPECT_EQ(rec.topics.at("plant/state").undecodable, 1u);
  ASSERT_EQ(rec.states.size(), 1u);
  EXPECT_EQ(rec.states[0].msg.tick(), 7u);
  EXPECT_EQ(rec.topics.at("plant/ground_truth").undecodable, 1u);
  EXPECT_TRUE(rec.truth.empty());
  // A topic that is not ours is counted, not decoded.
  EXPECT_EQ(rec.topics.at("other/topic").count, 1u);
  EXPECT_EQ(rec.topics.at("other/topic").undecodable, 0u);
  EXPECT_EQ(rec.ticks.size(), 1u);
  std::remove(path.c_str());
}

TEST(Recording, Rosbag2ProfileReadsAsThePlainNames) {
  const std::string path = tempPath("recording_ros2");
  mcap::WriterOptions o;
  o.profile = "ros2";
  writeRun(path, 0, 10, o, "/walk/", "walk_msgs/msg/");
  const Recording rec = read(path);
  EXPECT_EQ(rec.truth.size(), 10u);
  EXPECT_EQ(rec.topics.count("plant/ground_truth"), 1u);
  EXPECT_EQ(rec.topics.at("plant/ground_truth").type, "walk::msg::GroundTruth");
  std::remove(path.c_str());
}

TEST(Recording, TruncatedFileIsNamedAndKeepsWhatArrived) {
  const std::string a = tempPath("recording_cut"), b = tempPath("recording_after");
  writeRun(a, 0, 50);
  writeRun(b, 50, 60);
  const auto full = std::filesystem::file_size(a);
  std::filesystem::resize_file(a, full / 2);
  const Recording rec = read({a, b});
  EXPECT_TRUE(rec.truncated);
  EXPECT_NE(rec.truncation.find(a), std::string::npos) << rec.truncation;
  EXPECT_EQ(rec.truncation.find(b), std::string::npos) << rec.truncation;
  EXPECT_GT(rec.truth.size(), 10u);
  EXPECT_LT(rec.truth.size(), 60u);
  EXPECT_EQ(rec.truth.back().msg.tick(), 59u);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(Recording, NotMcapIsAnErrorNamingTheFile) {
  const std::string path = tempPath("recording_text");
  std::ofstream(path) << "not a recording\n";
  try {
    (void)read(path);
    ADD_FAILURE() << "no error";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)read(path + ".missing"), ReadError);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace walk::recording
