#include "common/service/lifecycle.hpp"

#include <exception>
#include <stdexcept>

#include "common/service/process.hpp"

namespace walk::service {

void publishFailure(dds::StatusPublisher& status, const std::function<void()>& body, std::chrono::milliseconds ack) {
  try {
    body();
  } catch (const std::exception& e) {
    status.publishError(dds::status::kFailed, e.what());
    status.writer().waitForAcknowledgments(ack);
    throw;
  }
}

void runService(dds::StatusPublisher& status, const ServiceLoop& loop) {
  publishFailure(status, [&] {
    if (loop.wait_for_peers && !loop.wait_for_peers()) throw std::runtime_error(loop.missing_peers);
    status.publish(dds::status::kReady);
    while (!stopRequested()) loop.step();
    if (loop.on_done) loop.on_done();
    status.publish(dds::status::kDone);
    status.writer().waitForAcknowledgments(std::chrono::milliseconds(300));
  });
}

}  // namespace walk::service
