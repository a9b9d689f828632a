cmake_minimum_required(VERSION 3.22)
project(fleetmap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FLEETMAP_WERROR "Treat warnings as errors" ON)
option(FLEETMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLEETMAP_TESTS "Build the GoogleTest suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow=local)
# GCC 12 reports false -Wrestrict positives inside std::string (GCC PR 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(FLEETMAP_WERROR)
  add_compile_options(-Werror)
endif()
if(FLEETMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12 reports false maybe-uninitialized warnings inside std::regex and
  # std::function once ASan instruments them.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GDAL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The whole source tree is the include root: #include "mission/field.h".
set(FLEETMAP_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
configure_file(mission/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/mission/version.h)

add_subdirectory(mission)
add_subdirectory(planning)
add_subdirectory(control_sim)
add_subdirectory(imaging)
add_subdirectory(reports)
add_subdirectory(pipeline)

if(FLEETMAP_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
