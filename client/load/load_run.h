// A whole cmaps-load run: the server (spawned or given), the collection (built over
// RPC when asked), the warm-up of dense maps, the scenarios under the driver, the
// checks of whole maps after the run, and the report. Returns the exit code.
#ifndef CMAPS_CLIENT_LOAD_LOAD_RUN_H_
#define CMAPS_CLIENT_LOAD_LOAD_RUN_H_

#include "load_options.h"

namespace cmaps::load {

int RunLoad(const LoadOptions& options);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_LOAD_RUN_H_
