// Moved to cmaps/base/progress.h (initial/ needs it and sits below pipeline/). This
// forwarding header keeps includes written before the move compiling; it goes once
// nothing includes it.
#ifndef CMAPS_PIPELINE_PROGRESS_H_
#define CMAPS_PIPELINE_PROGRESS_H_

#include "cmaps/base/progress.h"

#endif  // CMAPS_PIPELINE_PROGRESS_H_
