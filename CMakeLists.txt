cmake_minimum_required(VERSION 3.22)
project(spbpm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The Python module links the renderer's static libraries into a shared one.
# GCC otherwise lets every global function of position-independent code be
# interposed, and inlines none across it (clang assumes this already).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()

set(SPBPM_SANITIZE "" CACHE STRING "Build with a sanitizer: address (ASan+UBSan) or thread")
option(SPBPM_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(SPBPM_PYTHON "Build the Python module (renderer/python; not in a sanitizer or fuzzing build)" ON)
set(SPBPM_FUZZ_SANITIZERS "address,undefined" CACHE STRING "The sanitizers of a fuzzing build")

# Every dependency is a Debian 12 package (scripts/install-deps.sh).
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(pugixml REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of a render's files (output/provenance.h)
find_package(Threads REQUIRED)
# FindOpenVDB ships in OpenVDB's own folder on Debian (and needs Boost.Iostreams).
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(PkgConfig REQUIRED)
# OpenColorIO's CMake config on Debian 12 points at /include: take it through pkg-config.
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
# OpenImageIO's CMake config on Debian 12 names its command-line tools, which
# its -dev package does not install: take it through pkg-config too.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
set(SPBPM_BUILD_PYTHON OFF)
if(SPBPM_PYTHON AND NOT SPBPM_SANITIZE AND NOT SPBPM_FUZZ)
  set(SPBPM_BUILD_PYTHON ON)
  # pybind11 through CMake's FindPython: the interpreter found (scripts/build.sh
  # names Debian's) builds the module and runs its tests.
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# A sanitizer's report needs file and line in its stacks, which line tables
# alone give: they build much faster than full debug information.
if(SPBPM_SANITIZE OR SPBPM_FUZZ)
  add_compile_options($<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
endif()
if(SPBPM_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(SPBPM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,${SPBPM_FUZZ_SANITIZERS} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SPBPM_FUZZ_SANITIZERS})
elseif(SPBPM_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()

# Where the shipped OpenColorIO config and queues live (overridable at run time
# with SPBPM_CONFIG_DIR).
set(SPBPM_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/configs")

add_subdirectory(renderer)
add_subdirectory(media)
add_subdirectory(jobs)
add_subdirectory(bench)
if(SPBPM_BUILD_PYTHON)
  add_subdirectory(renderer/python)
endif()

include(CTest)
if(SPBPM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)  # in a fuzzing build too: the test suite under its sanitizers
endif()
