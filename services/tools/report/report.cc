#include "services/tools/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/dds/msg_json.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"

namespace walk::report {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Report analyze(const recording::Recording& rec) {
  Report r;
  for (const auto& path : rec.files) r.file += (r.file.empty() ? "" : ",") + path;
  r.truncated = rec.truncated;
  r.truncation = rec.truncation;
  for (const auto& [topic, info] : rec.topics) {
    TopicStats s;
    static_cast<recording::TopicInfo&>(s) = info;
    s.span_s = static_cast<double>(s.last_ns - s.first_ns) * 1e-9;
    if (s.count >= 2 && s.span_s > 0.0) s.rate_hz = static_cast<double>(s.count - 1) / s.span_s;
    r.topics.push_back(s);
  }
  // From the log time of a tick's first plant/state to the first answer of that tick.
  const auto latency = [&](const char* topic, std::size_t recording::TickRow::*answer, const auto& stream) {
    std::vector<double> lat;
    for (const auto& [tick, row] : rec.ticks) {
      if (row.state == recording::TickRow::kNone || row.*answer == recording::TickRow::kNone) continue;
      const std::uint64_t state_ns = rec.states[row.state].log_ns, answer_ns = stream[row.*answer].log_ns;
      lat.push_back(static_cast<double>(static_cast<std::int64_t>(answer_ns - state_ns)) * 1e-3);
    }
    if (lat.empty()) return;
    LatencyStats l;
    l.topic = topic;
    l.n = lat.size();
    l.median_us = quantile(lat, 0.5);
    l.p99_us = quantile(lat, 0.99);
    l.max_us = *std::max_element(lat.begin(), lat.end());
    r.latency.push_back(l);
  };
  // In the order of the topics' names, as before.
  latency(dds::topics::kComState, &recording::TickRow::estimate, rec.estimates);
  latency(dds::topics::kComPlan, &recording::TickRow::plan, rec.plans);
  latency(dds::topics::kJointCommand, &recording::TickRow::command, rec.commands);
  return r;
}

nlohmann::json toJson(const Report& r) {
  nlohmann::json j;
  j["file"] = r.file;
  j["truncated"] = r.truncated;
  if (r.truncated) j["truncation"] = r.truncation;
  j["topics"] = nlohmann::json::object();
  for (const auto& t : r.topics) {
    j["topics"][t.topic] = {{"type", t.type},         {"count", t.count},   {"rate_hz", t.rate_hz},
                            {"first_log_time_ns", t.first_ns}, {"last_log_time_ns", t.last_ns}, {"span_s", t.span_s},
                            {"undecodable", t.undecodable}};
  }
  j["latency_from_plant_state"] = nlohmann::json::object();
  for (const auto& l : r.latency) {
    j["latency_from_plant_state"][l.topic] = {
        {"n", l.n}, {"median_us", l.median_us}, {"p99_us", l.p99_us}, {"max_us", l.max_us}};
  }
  return j;
}

std::string toText(const Report& r) {
  std::ostringstream os;
  os << r.file << (r.truncated ? "  (TRUNCATED: " + r.truncation + ")" : "") << "\n";
  std::size_t w = 5;
  for (const auto& t : r.topics) w = std::max(w, t.topic.size());
  os << std::left << std::setw(static_cast<int>(w + 2)) << "TOPIC" << std::setw(28) << "TYPE" << std::right
     << std::setw(10) << "COUNT" << std::setw(12) << "RATE_HZ" << std::setw(12) << "SPAN_S" << "\n";
  os << std::fixed;
  for (const auto& t : r.topics) {
    os << std::left << std::setw(static_cast<int>(w + 2)) << t.topic << std::setw(28) << t.type << std::right
       << std::setw(10) << t.count << std::setw(12) << std::setprecision(1) << t.rate_hz << std::setw(12)
       << std::setprecision(3) << t.span_s;
    if (t.undecodable) os << "  (" << t.undecodable << " undecodable)";
    os << "\n";
  }
  if (!r.latency.empty()) {
    os << "\nlatency from plant/state (same tick), log times:\n";
    os << std::left << std::setw(static_cast<int>(w + 2)) << "TOPIC" << std::right << std::setw(8) << "N"
       << std::setw(12) << "MEDIAN_US" << std::setw(12) << "P99_US" << std::setw(12) << "MAX_US" << "\n";
    for (const auto& l : r.latency) {
      os << std::left << std::setw(static_cast<int>(w + 2)) << l.topic << std::right << std::setw(8) << l.n
         << std::setprecision(1) << std::setw(12) << l.median_us << std::setw(12) << l.p99_us << std::setw(12)
         << l.max_us << "\n";
    }
  }
  return os.str();
}

std::vector<std::string> writeCsv(const recording::Recording& rec, const std::string& dir) {
  const mcap::McapFile& f = rec.raw;
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error("--csv: cannot create directory '" + dir + "'");
  std::vector<std::string> written;
  for (const auto& [id, c] : f.channels) {
    const auto meta = c.metadata.find("dds.type_name");
    const std::string type = meta == c.metadata.end() ? std::string() : meta->second;
    if (!dds::isKnownType(type)) continue;
    std::vector<std::string> columns;
    std::map<std::string, std::size_t> index;
    std::vector<std::map<std::size_t, std::string>> rows;
    for (const auto& m : f.messages) {
      if (m.channel_id != id) continue;
      auto j = dds::decodeToJson(type, m.data.data(), m.data.size());
      if (!j) continue;
      std::vector<std::pair<std::string, nlohmann::json>> flat;
      flat.emplace_back("log_time_ns", m.log_time);
      flat.emplace_back("publish_time_ns", m.publish_time);
      dds::flattenJson(*j, "", flat);
      std::map<std::size_t, std::string> row;
      for (const auto& [k, v] : flat) {
        auto it = index.find(k);
        if (it == index.end()) {
          it = index.emplace(k, columns.size()).first;
          columns.push_back(k);
        }
        std::string cell;
        if (v.is_string()) {
          cell = v.get<std::string>();
          if (cell.find_first_of(",\"\n") != std::string::npos) {
            std::string q = "\"";
            for (char ch : cell) q += (ch == '"') ? std::string("\"\"") : std::string(1, ch);
            cell = q + "\"";
          }
        } else {
          cell = v.dump();
        }
        row[it->second] = cell;
      }
      rows.push_back(std::move(row));
    }
    std::string name = c.topic;
    std::replace(name.begin(), name.end(), '/', '_');
    const std::string path = (fs::path(dir) / (name + ".csv")).string();
    std::ofstream out(path);
    if (!out) throw std::runtime_error("--csv: cannot write '" + path + "'");
    for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
    out << "\n";
    for (const auto& row : rows) {
      for (std::size_t i = 0; i < columns.size(); ++i) {
        if (i) out << ",";
        auto it = row.find(i);
        if (it != row.end()) out << it->second;
      }
      out << "\n";
    }
    written.push_back(path);
  }
  return written;
}

LateralSeries lateralSeries(const recording::Recording& rec) {
  LateralSeries s;
  std::vector<double> gt_t, gt_com, gt_cop, est_t, est_com, est_cop;
  for (const auto& g : rec.truth) {
    gt_t.push_back(g.msg.time());
    gt_com.push_back(g.msg.com_position().y());
    gt_cop.push_back(g.msg.cop().y());
  }
  for (const auto& e : rec.estimates) {
    est_t.push_back(e.msg.time());
    est_com.push_back(e.msg.com_position().y());
    est_cop.push_back(e.msg.cop().y());
  }
  const msg::FootstepPlan* plan = rec.footstep_plans.empty() ? nullptr : &rec.footstep_plans.back().msg;
  if (!est_t.empty()) {
    s.t_com = est_t;
    s.com_y = est_com;
    s.com_source = dds::topics::kComState;
  } else {
    s.t_com = gt_t;
    s.com_y = gt_com;
    s.com_source = dds::topics::kGroundTruth;
  }
  if (!gt_t.empty()) {
    s.t_cop = gt_t;
    s.cop_y = gt_cop;
    s.cop_source = dds::topics::kGroundTruth;
  } else {
    s.t_cop = est_t;
    s.cop_y = est_cop;
    s.cop_source = dds::topics::kComState;
  }
  if (plan != nullptr) {
    for (const auto& ph : plan->phases()) {
      s.t_bounds.push_back(ph.t_start());
      s.y_min.push_back(ph.y_min());
      s.y_max.push_back(ph.y_max());
      s.t_bounds.push_back(ph.t_end());
      s.y_min.push_back(ph.y_min());
      s.y_max.push_back(ph.y_max());
    }
  }
  return s;
}

}  // namespace walk::report
