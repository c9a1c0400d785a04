// The wall-clock time as the files and the JSON outputs write it: ISO 8601
// in UTC to the second, "2026-12-21T19:14:05Z" (recordings' created_utc,
// calibration dates, the training database's rows).
#pragma once

#include <string>

namespace telenano::core {

std::string utc_now();

}  // namespace telenano::core
