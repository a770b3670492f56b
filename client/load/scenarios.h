// The factories of the scenarios, one per file (lookup_scenario.cc, ...).
#ifndef CMAPS_CLIENT_LOAD_SCENARIOS_H_
#define CMAPS_CLIENT_LOAD_SCENARIOS_H_

#include <atomic>
#include <memory>

#include "scenario.h"

namespace cmaps::load {

std::unique_ptr<Scenario> MakeLookupScenario(const LoadContext& context,
                                             const std::atomic<Phase>* phase);
std::unique_ptr<Scenario> MakeStreamLookupScenario(const LoadContext& context,
                                                   const std::atomic<Phase>* phase);
std::unique_ptr<Scenario> MakeGetMapScenario(v1::MapLevel level,
                                             const LoadContext& context,
                                             const std::atomic<Phase>* phase);
std::unique_ptr<Scenario> MakeTransferScenario(const LoadContext& context,
                                               const std::atomic<Phase>* phase);
std::unique_ptr<Scenario> MakeCycleStatsScenario(const LoadContext& context,
                                                 const std::atomic<Phase>* phase);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_SCENARIOS_H_
