// Which spbpm this is: its version and the source's commit, set when it was
// built (renderer/core/build_info.cmake writes build_info.cpp at every build).
#pragma once

namespace spbpm {

/// "0.1.0", the project's version.
const char* spbpmVersion();
/// The commit the source was built from (40 hex digits, "+changes" when the
/// tracked files differed from it), or "unknown" outside a git checkout.
const char* spbpmCommit();

}  // namespace spbpm
