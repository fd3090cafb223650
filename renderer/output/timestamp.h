// The time now as text, ISO 8601 to the second: in UTC for a render's
// provenance, in local time for the batch's journal, logs and report.
#pragma once
#include <string>

namespace spbpm {

/// "2026-12-25T04:56:07Z".
std::string utcNow();
/// "2026-12-25T05:56:07", the machine's local time.
std::string localTimeNow();

}  // namespace spbpm
