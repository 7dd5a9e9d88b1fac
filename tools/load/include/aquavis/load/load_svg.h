// The run's pictures: latency_histogram.svg (measured calls, logarithmic latency bins, one bar
// series per status code) and latency_over_time.svg (each call's latency against its intended
// start, coloured by status; the warm-up shaded). Axes in milliseconds and seconds, a title, a
// legend.
#pragma once

#include <string>

#include "aquavis/load/load_report.h"
#include "aquavis/status/status.h"

namespace aquavis::load {

/// Writes both files into `dir` (created if missing). Errors name `field`.
Status WriteSvgs(const std::string& field, const std::string& dir, const Report& report,
                 const LoadResult& result);

}  // namespace aquavis::load
