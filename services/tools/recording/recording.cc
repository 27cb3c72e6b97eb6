#include "services/tools/recording/recording.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "common/dds/topics.hpp"

namespace walk::recording {

namespace {

std::string typeOf(const mcap::McapFile& f, const mcap::Channel& c) {
  if (const auto* s = f.schemaOf(c)) return s->name;
  auto it = c.metadata.find("dds.type_name");
  return it == c.metadata.end() ? std::string() : it->second;
}

// Decodes a message of one of our topics into its stream; false if it does not decode (a
// channel that names another type does not decode either; one that names none is tried).
template <class T>
bool decodeInto(std::vector<Sample<T>>& stream, const std::string& type, std::size_t seq, const mcap::Message& m) {
  if (!type.empty() && type != dds::MsgType<T>::kName) return false;
  Sample<T> s;
  if (!dds::decodeCdr(m.data, s.msg)) return false;
  s.seq = seq;
  s.log_ns = m.log_time;
  s.publish_ns = m.publish_time;
  stream.push_back(std::move(s));
  return true;
}

template <class T>
void index(const std::vector<Sample<T>>& stream, std::size_t TickRow::*field, std::map<std::uint64_t, TickRow>& ticks) {
  for (std::size_t i = 0; i < stream.size(); ++i) {
    std::size_t& slot = ticks[stream[i].msg.tick()].*field;
    if (slot == TickRow::kNone) slot = i;
  }
}

template <class T>
const T* at(const std::map<std::uint64_t, TickRow>& ticks, std::uint64_t tick, std::size_t TickRow::*field,
            const std::vector<Sample<T>>& stream) {
  const auto it = ticks.find(tick);
  if (it == ticks.end() || it->second.*field == TickRow::kNone) return nullptr;
  return &stream[it->second.*field].msg;
}

}  // namespace

const TickRow* Recording::row(std::uint64_t tick) const {
  const auto it = ticks.find(tick);
  return it == ticks.end() ? nullptr : &it->second;
}

const msg::GroundTruth* Recording::truthAt(std::uint64_t tick) const { return at(ticks, tick, &TickRow::truth, truth); }
const msg::PlantState* Recording::stateAt(std::uint64_t tick) const { return at(ticks, tick, &TickRow::state, states); }
const msg::ComPlan* Recording::planOfTick(std::uint64_t tick) const { return at(ticks, tick, &TickRow::plan, plans); }

const Sample<msg::ComPlan>* Recording::planInForce(std::uint64_t tick, std::uint64_t max_age) const {
  for (auto it = ticks.upper_bound(tick); it != ticks.begin();) {
    --it;
    if (tick - it->first > max_age) break;
    if (it->second.plan != TickRow::kNone && !plans[it->second.plan].msg.horizon().empty()) return &plans[it->second.plan];
  }
  return nullptr;
}

const Sample<msg::FootstepPlan>* Recording::footstepPlanBefore(std::size_t seq) const {
  const auto it = std::lower_bound(footstep_plans.begin(), footstep_plans.end(), seq,
                                   [](const Sample<msg::FootstepPlan>& s, std::size_t q) { return s.seq < q; });
  return it == footstep_plans.begin() ? nullptr : &*(it - 1);
}

Recording fromFiles(std::vector<mcap::McapFile> files, const std::vector<std::string>& names) {
  Recording rec;
  rec.files = names;
  std::size_t seq = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    mcap::McapFile& part = files[i];
    const std::string name = i < names.size() ? names[i] : "file " + std::to_string(i + 1);
    mcap::usePlainNames(part);
    if (part.truncated) {
      rec.truncated = true;
      rec.truncation += (rec.truncation.empty() ? "" : "; ") + name + ": " + part.truncation;
    }
    for (const auto& w : part.warnings) rec.warnings.push_back(name + ": " + w);
    // Channel ids are per file: renumber this file's channels after the ones seen so far.
    const std::uint16_t offset =
        static_cast<std::uint16_t>(rec.raw.channels.empty() ? 0 : rec.raw.channels.rbegin()->first + 1);
    std::map<std::uint16_t, std::string> type_of;
    for (auto [id, ch] : part.channels) {
      type_of[id] = typeOf(part, ch);
      ch.id = static_cast<std::uint16_t>(id + offset);
      ch.schema_id = 0;
      if (!type_of[id].empty()) ch.metadata["dds.type_name"] = type_of[id];
      rec.raw.channels[ch.id] = ch;
    }
    for (auto& m : part.messages) {
      const auto* ch = part.channel(m.channel_id);
      if (ch == nullptr) continue;
      const std::string& topic = ch->topic;
      const std::string& type = type_of[m.channel_id];
      TopicInfo& info = rec.topics[topic];
      if (info.count == 0) {
        info.topic = topic;
        info.type = type;
        info.first_ns = info.last_ns = m.log_time;
      }
      info.first_ns = std::min(info.first_ns, m.log_time);
      info.last_ns = std::max(info.last_ns, m.log_time);
      ++info.count;
      bool ok = true;
      if (topic == dds::topics::kGroundTruth) ok = decodeInto(rec.truth, type, seq, m);
      else if (topic == dds::topics::kPlantState) ok = decodeInto(rec.states, type, seq, m);
      else if (topic == dds::topics::kComState) ok = decodeInto(rec.estimates, type, seq, m);
      else if (topic == dds::topics::kComPlan) ok = decodeInto(rec.plans, type, seq, m);
      else if (topic == dds::topics::kJointCommand) ok = decodeInto(rec.commands, type, seq, m);
      else if (topic == dds::topics::kWbcDiagnostics) ok = decodeInto(rec.diagnostics, type, seq, m);
      else if (topic == dds::topics::kFootstepPlan) ok = decodeInto(rec.footstep_plans, type, seq, m);
      else if (topic == dds::topics::kPerturbation) ok = decodeInto(rec.perturbations, type, seq, m);
      if (!ok) ++info.undecodable;
      m.channel_id = static_cast<std::uint16_t>(m.channel_id + offset);
      rec.raw.messages.push_back(std::move(m));
      ++seq;
    }
  }
  rec.raw.truncated = rec.truncated;
  rec.raw.truncation = rec.truncation;
  index(rec.truth, &TickRow::truth, rec.ticks);
  index(rec.states, &TickRow::state, rec.ticks);
  index(rec.estimates, &TickRow::estimate, rec.ticks);
  index(rec.plans, &TickRow::plan, rec.ticks);
  index(rec.commands, &TickRow::command, rec.ticks);
  index(rec.diagnostics, &TickRow::diagnostics, rec.ticks);
  return rec;
}

Recording read(const std::vector<std::string>& paths) {
  std::vector<mcap::McapFile> files;
  files.reserve(paths.size());
  for (const auto& path : paths) {
    try {
      files.push_back(mcap::readMcap(path));
    } catch (const mcap::McapError& err) {
      throw ReadError(path + ": not a readable MCAP recording: " + err.what());
    }
  }
  return fromFiles(std::move(files), paths);
}

Recording read(const std::string& path) { return read(std::vector<std::string>{path}); }

}  // namespace walk::recording
