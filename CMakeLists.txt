cmake_minimum_required(VERSION 3.25)
project(fxr VERSION 0.1.0 LANGUAGES CXX)

# fxr: a pure-CPU reference rasterizer for Direct3D 9 HLSL effect (.fx) files.
# Every folder under src/ is one layer of the pipeline; see README.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FXR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FXR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FXR_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(FXR_FUZZ "Build the libFuzzer targets of the .fx front end and the render path (clang only; see fuzz/)" OFF)

# Numerics are part of the contract: no FMA contraction, no fast-math, so that every SIMD
# width and the scalar twin produce identical bits. -fno-math-errno only lets sqrtf inline;
# -fno-trapping-math lets selects be if-converted (FP exceptions are masked and never read,
# so no result changes).
set(FXR_COMMON_FLAGS -ffp-contract=off -fno-fast-math -fno-math-errno -fno-trapping-math -Wall -Wextra -Werror
    -Wno-missing-field-initializers)
if(FXR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FXR_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Everything is instrumented for coverage and sanitizers; clang's extra warnings do not
  # stop a fuzz build.
  list(APPEND FXR_COMMON_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
       -fno-omit-frame-pointer -g -Wno-error)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FXR_SANITIZE)
  # GCC 12's -Wmaybe-uninitialized gives false positives inside <regex> and <functional>
  # once ASan instruments them; it stays an error in every other build.
  list(APPEND FXR_COMMON_FLAGS -Wno-maybe-uninitialized)
  list(APPEND FXR_COMMON_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
       -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(${FXR_COMMON_FLAGS})
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O2)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian 12's OpenImageIO CMake config insists on /usr/include/opencv4; pkg-config does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# ---- the library: every .cpp under src/ except the command line -------------------------
file(GLOB FXR_FX_SOURCES CONFIGURE_DEPENDS src/fx/*.cpp)
file(GLOB FXR_INTERP_SOURCES CONFIGURE_DEPENDS src/interp/*.cpp)
file(GLOB FXR_RASTER_SOURCES CONFIGURE_DEPENDS src/raster/*.cpp)
file(GLOB FXR_SCENE_SOURCES CONFIGURE_DEPENDS src/scene/*.cpp)
file(GLOB FXR_HOST_SOURCES CONFIGURE_DEPENDS src/host/*.cpp)
file(GLOB FXR_API_SOURCES CONFIGURE_DEPENDS src/api/*.cpp)
file(GLOB FXR_TEXTURE_SOURCES CONFIGURE_DEPENDS src/texture/*.cpp)
file(GLOB FXR_TRACE_SOURCES CONFIGURE_DEPENDS src/trace/*.cpp)
# Files named *_isa.cpp hold width-agnostic SIMD kernels; they are compiled once per target ISA
# (each into its own namespace) and chosen at run time. They are excluded from the plain build.
list(FILTER FXR_INTERP_SOURCES EXCLUDE REGEX "_isa\\.cpp$")
list(FILTER FXR_RASTER_SOURCES EXCLUDE REGEX "_isa\\.cpp$")
file(GLOB FXR_ISA_SOURCES CONFIGURE_DEPENDS src/interp/*_isa.cpp src/raster/*_isa.cpp)

add_library(fxr STATIC ${FXR_FX_SOURCES} ${FXR_INTERP_SOURCES} ${FXR_RASTER_SOURCES}
                       ${FXR_SCENE_SOURCES} ${FXR_HOST_SOURCES} ${FXR_API_SOURCES}
                       ${FXR_TEXTURE_SOURCES} ${FXR_TRACE_SOURCES})
add_library(fxr::fxr ALIAS fxr)
target_include_directories(fxr PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:include>
                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fxr PRIVATE Threads::Threads glm::glm TinyGLTF::TinyGLTF PkgConfig::OIIO)

# One object library per ISA. The kernels are plain C++ loops over a fixed lane count; the
# compiler vectorizes them for the ISA (-fopenmp-simd: the interpreter's lane loops carry
# `omp simd`, without which GCC left the AVX2 and SSE builds of the select-based ops scalar;
# it only enables the pragma, no OpenMP runtime). Results are identical across ISAs (IEEE ops only).
set(FXR_ISAS sse4 avx2 avx512)
set(FXR_ISA_FLAGS_sse4 -msse4.2)
set(FXR_ISA_FLAGS_avx2 -mavx2 -mno-fma)
set(FXR_ISA_FLAGS_avx512 -mavx512f -mavx512bw -mavx512dq -mavx512vl -mno-fma -mprefer-vector-width=512)
if(NOT FXR_ISA_SOURCES)
  set(FXR_ISAS "")
endif()
foreach(isa IN LISTS FXR_ISAS)
  add_library(fxr_isa_${isa} OBJECT ${FXR_ISA_SOURCES})
  # -O3: GCC 12's -O2 uses the "very cheap" vectorizer cost model, which leaves the
  # if-converted transcendental lane functions scalar.
  target_compile_options(fxr_isa_${isa} PRIVATE ${FXR_ISA_FLAGS_${isa}} -fopenmp-simd $<$<CONFIG:Release>:-O3>)
  target_compile_definitions(fxr_isa_${isa} PRIVATE FXR_ISA=${isa} FXR_ISA_NAME="${isa}")
  target_include_directories(fxr_isa_${isa} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                    ${CMAKE_CURRENT_SOURCE_DIR}/src)
  set_target_properties(fxr_isa_${isa} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(fxr PRIVATE $<TARGET_OBJECTS:fxr_isa_${isa}>)
endforeach()
# The portable build of the same kernels (baseline x86-64 / any CPU) is the "generic" target.
if(FXR_ISA_SOURCES)
  add_library(fxr_isa_generic OBJECT ${FXR_ISA_SOURCES})
  target_compile_definitions(fxr_isa_generic PRIVATE FXR_ISA=generic FXR_ISA_NAME="generic")
  target_compile_options(fxr_isa_generic PRIVATE -fopenmp-simd)
  target_include_directories(fxr_isa_generic PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                     ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_sources(fxr PRIVATE $<TARGET_OBJECTS:fxr_isa_generic>)
endif()

# ---- the command-line program -------------------------------------------------------------
file(GLOB FXR_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(fxr_cli ${FXR_CLI_SOURCES})
set_target_properties(fxr_cli PROPERTIES OUTPUT_NAME fxr)
# Only the public headers and its own: the program is a client of the API (issue 11), and an
# include from src/ fails to compile.
target_include_directories(fxr_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/cli)
target_link_libraries(fxr_cli PRIVATE fxr CLI11::CLI11 Threads::Threads)

# ---- tests ----------------------------------------------------------------------------------
if(FXR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FXR_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- the front-end fuzz target (fuzz/fx_frontend_fuzz.cpp has the command to run it) ------
if(FXR_FUZZ)
  add_executable(fxr_fuzz_frontend fuzz/fx_frontend_fuzz.cpp)
  target_include_directories(fxr_fuzz_frontend PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(fxr_fuzz_frontend PRIVATE fxr Threads::Threads)
  target_link_options(fxr_fuzz_frontend PRIVATE -fsanitize=fuzzer)
  # The render path (fuzz/fx_render_fuzz.cpp has the command to run it).
  add_executable(fxr_fuzz_render fuzz/fx_render_fuzz.cpp)
  target_include_directories(fxr_fuzz_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(fxr_fuzz_render PRIVATE fxr Threads::Threads)
  target_link_options(fxr_fuzz_render PRIVATE -fsanitize=fuzzer)
endif()

# ---- install: headers, the library, the program and a CMake package ------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS fxr EXPORT fxrTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS fxr_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/fxr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fxrTargets NAMESPACE fxr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fxr)
configure_package_config_file(cmake/fxrConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fxrConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fxr)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fxrConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fxrConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fxrConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fxr)
