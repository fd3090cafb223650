# Writes OUTPUT (build_info.cpp) with VERSION and the commit of SOURCE_DIR, run
# at every build (renderer/CMakeLists.txt); the file changes only when they do,
# so an unchanged commit rebuilds nothing.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse HEAD
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
if(failed OR commit STREQUAL "")
  set(commit "unknown")
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT changes STREQUAL "")
    string(APPEND commit "+changes")
  endif()
endif()
file(WRITE "${OUTPUT}.new" "// Written by renderer/core/build_info.cmake at build time.
#include \"core/build_info.h\"

const char* spbpm::spbpmVersion() { return \"${VERSION}\"; }
const char* spbpm::spbpmCommit() { return \"${commit}\"; }
")
configure_file("${OUTPUT}.new" "${OUTPUT}" COPYONLY)
file(REMOVE "${OUTPUT}.new")
