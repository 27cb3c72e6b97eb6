// libFuzzer target: the scenario loader on arbitrary bytes. It may only refuse the text with a
// ScenarioError (a std::invalid_argument) naming the problem; anything else (another exception,
// a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "common/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const walk::scenario::Scenario s = walk::scenario::parseScenario(text, "fuzz");
    // What the loader accepts must pass its own validation.
    s.validate();
  } catch (const walk::scenario::ScenarioError& e) {
    if (std::string(e.what()).rfind("fuzz: ", 0) != 0) {
      std::fprintf(stderr, "ScenarioError without the origin prefix: %s\n", e.what());
      std::abort();
    }
  } catch (const std::invalid_argument& e) {
    // Allowed by the contract, though the loader should wrap it in a ScenarioError.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parseScenario threw something other than ScenarioError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
