cmake_minimum_required(VERSION 3.15...3.31)
project(sphsand VERSION ${SKBUILD_PROJECT_VERSION} LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(SPHSAND_NATIVE "Compile with -march=native (local or cluster builds only, never wheels)" OFF)

set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# cmeel-eigen installs under <site-packages>/cmeel.prefix; HINTS are searched before the system
# prefixes, so a system Eigen (libeigen3-dev) is only the fallback.
set(_cmeel_hints "")
foreach(_p IN LISTS CMAKE_PREFIX_PATH)
  list(APPEND _cmeel_hints "${_p}/cmeel.prefix")
endforeach()
find_package(Eigen3 3.3 CONFIG REQUIRED HINTS ${_cmeel_hints})
message(STATUS "Eigen3 ${Eigen3_VERSION} from ${Eigen3_DIR}")

add_library(sphsand_core STATIC
  core/src/neighbours.cpp
  core/src/walls.cpp
  core/src/simulation.cpp
  core/src/simulation_rates.cpp
  core/src/simulation_walls.cpp
  core/src/simsand.cpp
  core/src/simsand_return.cpp
  core/src/simsand_block.cpp
  core/src/simsand_cutting_plane.cpp
  core/src/element_driver.cpp)
target_include_directories(sphsand_core PUBLIC core/include)
target_link_libraries(sphsand_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
set_target_properties(sphsand_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(sphsand_core PRIVATE -Wall -Wextra)
# sqrt without the errno branch (the engine never reads errno): the interleaved SIMSAND return's
# square roots can share vector instructions; IEEE sqrt is correctly rounded either way, so the
# results are the same to the last bit
target_compile_options(sphsand_core PRIVATE -fno-math-errno)

# the engine's git revision, baked in at build time (the run record carries it)
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SPHSAND_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no -- core bindings CMakeLists.txt
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _dirty ERROR_QUIET)
if(NOT SPHSAND_GIT_REVISION)
  set(SPHSAND_GIT_REVISION "unknown")
elseif(_dirty)
  set(SPHSAND_GIT_REVISION "${SPHSAND_GIT_REVISION}-dirty")
endif()

pybind11_add_module(_core MODULE
  bindings/module.cpp
  bindings/convert.cpp
  bindings/register_simulation.cpp
  bindings/register_models.cpp
  bindings/register_tools.cpp)
target_link_libraries(_core PRIVATE sphsand_core)

# the engine's identity: a hash of its sources and build options (cmake/engine_identity.cmake),
# recomputed at every build; checkpoints and the workflow's jobs are keyed by it
file(GLOB_RECURSE SPHSAND_ENGINE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/core/*.hpp ${CMAKE_SOURCE_DIR}/core/*.cpp
     ${CMAKE_SOURCE_DIR}/bindings/*.hpp ${CMAKE_SOURCE_DIR}/bindings/*.cpp)
list(APPEND SPHSAND_ENGINE_SOURCES ${CMAKE_SOURCE_DIR}/CMakeLists.txt)
set(SPHSAND_BUILD_OPTIONS "${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION};${CMAKE_BUILD_TYPE};${CMAKE_CXX_FLAGS};${CMAKE_CXX_FLAGS_RELEASE};native=${SPHSAND_NATIVE};ipo=${CMAKE_INTERPROCEDURAL_OPTIMIZATION}")
string(REPLACE ";" "|" SPHSAND_BUILD_OPTIONS_TEXT "${SPHSAND_BUILD_OPTIONS}")
string(REPLACE ";" "|" SPHSAND_ENGINE_SOURCES_TEXT "${SPHSAND_ENGINE_SOURCES}")
set(SPHSAND_IDENTITY_HEADER ${CMAKE_BINARY_DIR}/generated/sphsand_engine_identity.hpp)
add_custom_target(sphsand_engine_identity
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} "-DSOURCES=${SPHSAND_ENGINE_SOURCES_TEXT}"
          "-DOPTIONS=${SPHSAND_BUILD_OPTIONS_TEXT}" -DOUTPUT=${SPHSAND_IDENTITY_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/engine_identity.cmake
  BYPRODUCTS ${SPHSAND_IDENTITY_HEADER}
  COMMENT "engine identity"
  VERBATIM)
add_dependencies(_core sphsand_engine_identity)
target_include_directories(_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(_core PRIVATE SPHSAND_BUILD_OPTIONS="${SPHSAND_BUILD_OPTIONS_TEXT}")
if(SPHSAND_NATIVE)
  # both targets, never one: Eigen's fixed-size types change their alignment with the vector
  # width, and a core built for AVX called from bindings built for SSE2 corrupts the heap
  target_compile_options(sphsand_core PRIVATE -march=native)
  target_compile_options(_core PRIVATE -march=native)
endif()
target_compile_definitions(_core PRIVATE SPHSAND_GIT_REVISION="${SPHSAND_GIT_REVISION}"
                                         SPHSAND_VERSION="${SKBUILD_PROJECT_VERSION}")
install(TARGETS _core DESTINATION sphsand)
