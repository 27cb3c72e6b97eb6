#include "common/dds/trace.hpp"

#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>

namespace walk::dds::detail {

bool traced(const std::string& what) {
  static const std::string list = [] {
    const char* v = std::getenv("WALK_DDS_TRACE");
    return std::string(",") + (v != nullptr ? v : "") + ",";
  }();
  return list.size() > 2 && list.find("," + what + ",") != std::string::npos;
}

void trace(const std::string& what, const std::string& line) {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  std::ostringstream os;
  os << "walk_dds trace " << us / 1000000 << "." << std::setw(6) << std::setfill('0') << us % 1000000 << " " << what
     << ": " << line << "\n";
  std::cerr << os.str() << std::flush;
}

}  // namespace walk::dds::detail
