#pragma once
// Validation of incoming samples before a service uses them: "" when valid, otherwise the reason
// naming the field (published on system/status as degraded; the sample is not used).

#include <string>

#include "walk_types.h"

namespace walk::service {

std::string checkComState(const msg::ComState& s);
std::string checkComPlan(const msg::ComPlan& p);
std::string checkPerturbation(const msg::Perturbation& p);
std::string checkWalkCommand(const msg::WalkCommand& c);

}  // namespace walk::service
