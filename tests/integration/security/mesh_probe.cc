// walk-security-mesh-probe: one participant that publishes its status and reports, after a
// while, which participants it authenticated and whose statuses it received. Started N times at
// once, it shows whether every pair of secure participants matches.
//   walk-security-mesh-probe NAME DOMAIN SECONDS
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/topics.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s NAME DOMAIN SECONDS\n", argv[0]);
    return 2;
  }
  try {
    const std::string name = argv[1];
    walk::dds::Participant p(name, std::atoi(argv[2]));
    walk::dds::StatusPublisher status(p, name);
    walk::dds::Reader<walk::msg::ServiceStatus> reader(p, walk::dds::topics::kStatus);
    status.publish(walk::dds::status::kReady);
    const auto t0 = std::chrono::steady_clock::now();
    const auto end = t0 + std::chrono::duration<double>(std::atof(argv[3]));
    // Counts are taken at 2/3 of the time, while every probe started together still runs.
    const auto count_at = t0 + std::chrono::duration<double>(std::atof(argv[3]) * 2.0 / 3.0);
    int writers = -1, readers = -1;
    std::size_t participants = 0;
    std::set<std::string> whos;
    walk::msg::ServiceStatus s;
    while (std::chrono::steady_clock::now() < end) {
      if (writers < 0 && std::chrono::steady_clock::now() >= count_at) {
        writers = reader.matched();
        readers = status.writer().matched();
        participants = p.participants().size();
      }
      if (reader.waitForSample(s, std::chrono::milliseconds(50)) && whos.insert(s.who()).second) {
        std::printf("%s: status of %s after %.2f s\n", name.c_str(), s.who().c_str(),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
    }
    std::printf("%s: %zu participants, %d status writers matched, %d readers matched, statuses from",
                name.c_str(), participants, writers, readers);
    for (const auto& w : whos) std::printf(" %s", w.c_str());
    std::printf("\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
}
