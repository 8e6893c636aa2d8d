# Implicit Lab: the engine (src/kit), the labs (labs/ or solutions/), their programs and tests.
# Configure with a preset: cmake --preset solutions   (or student, sanitize); ./labkit does it for you.
cmake_minimum_required(VERSION 3.22...3.25)
project(implicit_lab VERSION 0.1 LANGUAGES CXX)
# A sysroot's include folders are the compiler's own: never -isystem them ahead of the C++
# headers (pkg-config's -I${sysroot}/usr/include would mix two glibc versions' headers). CMake
# can miss them when a compiler launcher rewrites --sysroot into a relative path (ccache with
# base_dir), so they are named here.
if(CMAKE_SYSROOT)
  list(APPEND CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES "${CMAKE_SYSROOT}/usr/include"
       "${CMAKE_SYSROOT}/usr/include/${CMAKE_LIBRARY_ARCHITECTURE}")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # for editors (clangd) and the grader's include rule
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LABKIT_SOLUTIONS "Build each lab from solutions/ instead of the student files in labs/" OFF)
option(LABKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LABKIT_TSAN "Build with ThreadSanitizer (the window's threads: tests/window_sanitize.sh)" OFF)
option(LABKIT_TESTS "Build the graded lab tests" ON)
# The engine's own tests and benchmarks are the instructor's (the student kit leaves them out).
if(EXISTS "${CMAKE_SOURCE_DIR}/tests/kit")
  option(LABKIT_ENGINE_CHECKS "Build the engine's own tests and the benchmarks" ON)
else()
  set(LABKIT_ENGINE_CHECKS OFF CACHE BOOL "No tests/kit here: the student kit" FORCE)
endif()

# --- dependencies (Debian 12 packages; see README "Install") ----------------------------------
find_package(SDL2 2.0 REQUIRED CONFIG)
find_package(glm 0.9.9 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo>=1.16)
# Debian 12's OpenImageIO CMake export names /usr/include/opencv4, which does not exist: use pkg-config.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.2)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)  # --serve's fast PNG frames
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)  # --record FILE.png (libpng-dev's zlib)
find_package(Threads REQUIRED)
# --serve: civetweb (libcivetweb-dev) for HTTP and the WebSocket. Found by header and library,
# not by its CMake export, which not every distribution's package ships.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h)
find_library(CIVETWEB_LIBRARY civetweb)
if(NOT CIVETWEB_INCLUDE_DIR OR NOT CIVETWEB_LIBRARY)
  message(FATAL_ERROR "civetweb not found (the window in a browser, --serve): install libcivetweb-dev")
endif()
if(LABKIT_TESTS)
  # Catch2 2.13 (Debian 12, Ubuntu 22.04) or 3.x (Ubuntu 24.04, Homebrew, vcpkg): the tests
  # include tests/grading/catch.hpp, which takes the version from LABKIT_CATCH2_MAJOR.
  find_package(Catch2 CONFIG)
  if(NOT Catch2_FOUND OR Catch2_VERSION VERSION_LESS 2.13)
    message(FATAL_ERROR "Implicit Lab: the tests need Catch2 2.13 or 3.x (found: "
                        "'${Catch2_VERSION}'). Install the package catch2, or configure with "
                        "-DLABKIT_TESTS=OFF to build the lab programs alone.")
  endif()
  string(REGEX MATCH "^[0-9]+" LABKIT_CATCH2_MAJOR "${Catch2_VERSION}")
  include(CTest)
  include(Catch)
endif()
message(STATUS "Implicit Lab: SDL2 ${SDL2_VERSION}, GLM ${glm_VERSION}, Cairo ${CAIRO_VERSION}, "
               "OpenImageIO ${OIIO_VERSION}, Catch2 ${Catch2_VERSION}, civetweb ${CIVETWEB_LIBRARY}")
if(LABKIT_SOLUTIONS)
  message(STATUS "Implicit Lab: labs built from the reference solutions (solutions/)")
else()
  message(STATUS "Implicit Lab: labs built from the student files (labs/)")
endif()

# Every target, the student's files included, warns as any course's build would. (The kit
# builds its aggregates from partial brace lists on purpose, Panel{"title", image}: GCC's
# missing-field-initializers would flag each one although every member has a default.)
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

# The gold linker where the toolchain has it (binutils ships it beside ld): a lab's test program
# links in a fifth of GNU ld's time, most of a student's wait between a save and the verdict.
include(CheckLinkerFlag)
option(LABKIT_GOLD "Link with gold when the compiler accepts -fuse-ld=gold" ON)
if(LABKIT_GOLD)
  check_linker_flag(CXX -fuse-ld=gold LABKIT_HAVE_GOLD)
  if(LABKIT_HAVE_GOLD)
    add_link_options(-fuse-ld=gold)
  endif()
endif()
# A program depends on the shared libraries it calls, no more: a lab's test program that draws
# nothing does not load OpenImageIO's 260 libraries at each of its runs (one per graded test).
add_link_options(LINKER:--as-needed)

# The floating-point contract of the whole engine, and of everything that links it: each
# operation is rounded on its own, never fused into a multiply-add (GCC's default contracts
# a * b + c wherever the target has FMA, as aarch64 and AVX-512 do; clang's fuses within an
# expression). So the scalar, packet and pruned paths give the same floats, bit for bit, on
# x86_64 and aarch64, with GCC and clang. errno and FP traps are not part of it: no code reads
# errno after maths, and the kit never enables traps (neither flag changes a value).
add_library(labkit_float_contract INTERFACE)
add_library(labkit::float_contract ALIAS labkit_float_contract)
target_compile_options(labkit_float_contract INTERFACE
                       -ffp-contract=off -fno-math-errno -fno-trapping-math)

if(LABKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LABKIT_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# --- the engine ------------------------------------------------------------------------------
add_library(labkit_kit STATIC
  src/kit/string_instances.cpp  # first: see the file
  src/kit/task.cpp
  src/kit/camera.cpp
  src/kit/image.cpp
  src/kit/image_file.cpp
  src/kit/grid.cpp
  src/kit/colormap.cpp
  src/kit/canvas.cpp
  src/kit/animation.cpp
  src/kit/plot.cpp
  src/kit/window/script.cpp
  src/kit/window/chrome.cpp
  src/kit/window/video.cpp
  src/kit/window/session.cpp
  src/kit/follow.cpp
  src/kit/serve.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/serve_page.cpp
  src/kit/background.cpp
  src/kit/parallel.cpp
  src/kit/scene_file.cpp
  src/kit/vm_file.cpp
  src/kit/render2d/tape.cpp
  src/kit/render2d/shorten.cpp
  src/kit/render2d/renderer.cpp
  src/kit/scenes.cpp
  src/kit/trace_health.cpp
  src/kit/slice.cpp
  src/kit/exactness.cpp
  src/kit/figure.cpp
  src/kit/measure.cpp
  src/kit/mc_tables.cpp
  src/kit/mesh.cpp
  src/kit/fields3d.cpp
  src/kit/cube_figure.cpp
  src/kit/scene_grid.cpp
  src/kit/scene_bounds.cpp
  src/kit/cli.cpp)
target_include_directories(labkit_kit PUBLIC src)
target_include_directories(labkit_kit PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(labkit_kit PRIVATE PkgConfig::PNG PkgConfig::ZLIB)
# The --serve page, embedded in the programs: src/kit/serve_page.html as a string literal.
file(READ src/kit/serve_page.html LABKIT_SERVE_PAGE)
configure_file(src/kit/serve_page.cpp.in generated/serve_page.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/kit/serve_page.html)
target_compile_definitions(labkit_kit PUBLIC GLM_FORCE_CTOR_INIT)
# the 2D renderer: its SIMD leaves, and the tape passes of every tile
set_source_files_properties(src/kit/render2d/tape.cpp src/kit/render2d/shorten.cpp
                            src/kit/render2d/renderer.cpp PROPERTIES COMPILE_OPTIONS "-O3")
target_link_libraries(labkit_kit PUBLIC glm::glm PkgConfig::CAIRO PkgConfig::OIIO SDL2::SDL2
                                        Threads::Threads labkit::float_contract labkit_reference
                                        ${CIVETWEB_LIBRARY})
# The part of the engine that answers the labs' tasks: from source, or prebuilt in a student kit.
include(cmake/labkit_reference.cmake)

# --- the labs --------------------------------------------------------------------------------
include(cmake/labkit_add_lab.cmake)
if(LABKIT_TESTS)
  # Reporters (gradescope, skeleton-check) and the test listener; an OBJECT library so the
  # self-registering reporters are always linked in.
  # table.cpp lists every test case for grade.py's table (LABKIT_TABLE_OUT); guard.cpp is the
  # seccomp filter graded tests run under (LABKIT_GUARD), with libseccomp where it is installed.
  add_library(labkit_grading OBJECT tests/grading/reporters.cpp tests/grading/table.cpp
                                    tests/grading/guard.cpp)
  target_link_libraries(labkit_grading PUBLIC Catch2::Catch2 labkit_kit)
  target_compile_definitions(labkit_grading PUBLIC LABKIT_CATCH2_MAJOR=${LABKIT_CATCH2_MAJOR})
  target_include_directories(labkit_grading PUBLIC tests)  # "grading/catch.hpp", "grading/check.hpp"
  pkg_check_modules(LIBSECCOMP QUIET IMPORTED_TARGET libseccomp)
  if(LIBSECCOMP_FOUND)
    target_link_libraries(labkit_grading PUBLIC PkgConfig::LIBSECCOMP)
    target_compile_definitions(labkit_grading PRIVATE LABKIT_HAVE_SECCOMP)
  else()
    message(STATUS "libseccomp not found: graded tests run without the grader's guard")
  endif()
  # The figure of ./labkit grade --class (tests/grading/class_plot.cpp).
  add_executable(class_plot tests/grading/class_plot.cpp)
  target_link_libraries(class_plot PRIVATE labkit_kit)
  set_target_properties(class_plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
  # The late rule on Gradescope's dates (offsets, fractions Python 3.10 cannot read as they are).
  find_program(LABKIT_PYTHON3 python3)
  if(LABKIT_PYTHON3)
    add_test(NAME "grading: the late rule reads Gradescope's dates"
             COMMAND "${LABKIT_PYTHON3}" "${PROJECT_SOURCE_DIR}/tests/grading/late_check.py")
  endif()
  # The grader against hostile submissions (tests/grading/README.md), where solutions/ exists.
  if(EXISTS "${PROJECT_SOURCE_DIR}/solutions" AND NOT LABKIT_SANITIZE)
    add_test(NAME "grading:attacks" COMMAND bash "${PROJECT_SOURCE_DIR}/tests/grading/attacks.sh"
                                            "${CMAKE_BINARY_DIR}/grade-attacks")
    set_tests_properties("grading:attacks" PROPERTIES TIMEOUT 2400 RUN_SERIAL TRUE LABELS grading)
  endif()
endif()

labkit_add_lab(01-sdf-modeling lab01 PROGRAM_SOURCES views.cpp report.cpp)
labkit_add_lab(02-ray-marching lab02 PROGRAM_SOURCES views.cpp report.cpp)
labkit_add_lab(03-gradient-normals lab03 PROGRAM_SOURCES views.cpp report.cpp)
labkit_add_lab(04-metaballs lab04 PROGRAM_SOURCES views.cpp report.cpp)
labkit_add_lab(05-marching-cubes lab05 PROGRAM_SOURCES views.cpp report.cpp)
labkit_add_lab(06-pruning lab06 PROGRAM_SOURCES views.cpp report.cpp prospero.cpp)
if(LABKIT_ENGINE_CHECKS)
  foreach(bench lab02 lab03 lab04 lab05 lab06 prospero)
    labkit_add_bench(${bench})
  endforeach()
endif()

# --- the kit's own tests ---------------------------------------------------------------------
if(LABKIT_TESTS AND LABKIT_ENGINE_CHECKS)
  add_executable(kit_tests
    tests/kit/camera_test.cpp
    tests/kit/image_test.cpp
    tests/kit/grid_test.cpp
    tests/kit/colormap_test.cpp
    tests/kit/canvas_test.cpp
    tests/kit/animation_test.cpp
    tests/kit/plot_test.cpp
    tests/kit/window_test.cpp
    tests/kit/parallel_test.cpp
    tests/kit/background_test.cpp
    tests/kit/sdf_test.cpp
    tests/kit/scene_test.cpp
    tests/kit/scene_file_test.cpp
    tests/kit/scene_bounds_test.cpp
    tests/kit/trace_test.cpp
    tests/kit/gradient_test.cpp
    tests/kit/intersect_test.cpp
    tests/kit/contour_test.cpp
    tests/kit/mesh_test.cpp
    tests/kit/marching_cubes_test.cpp
    tests/kit/interval_test.cpp
    tests/kit/prune_test.cpp
    tests/kit/glsl_test.cpp
    tests/kit/scene_grid_test.cpp
    tests/kit/measure_test.cpp
    tests/kit/bad_input_test.cpp
    tests/kit/expression_test.cpp
    tests/kit/serve_test.cpp)
  target_link_libraries(kit_tests PRIVATE labkit_kit labkit_grading Catch2::Catch2WithMain
                                          ${CIVETWEB_LIBRARY})
  target_include_directories(kit_tests PRIVATE ${CIVETWEB_INCLUDE_DIR})  # serve_test's client
  target_compile_definitions(kit_tests PRIVATE LABKIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  find_program(LABKIT_GLSLANG_VALIDATOR glslangValidator)  # glslang-tools: tests/kit/glsl_test.cpp
  target_compile_definitions(kit_tests PRIVATE LABKIT_GLSLANG_VALIDATOR="${LABKIT_GLSLANG_VALIDATOR}")
  find_package(OpenGL COMPONENTS EGL)  # Mesa headless: glsl_test renders the exported shader
  if(TARGET OpenGL::EGL)
    target_link_libraries(kit_tests PRIVATE OpenGL::EGL)
    target_compile_definitions(kit_tests PRIVATE LABKIT_HAVE_EGL=1)
  else()
    message(STATUS "Implicit Lab: no EGL (libegl-dev): glsl_test does not render on Mesa")
  endif()
  catch_discover_tests(kit_tests TEST_PREFIX "kit:" PROPERTIES TIMEOUT 120
                       ENVIRONMENT "SDL_VIDEODRIVER=dummy")
  # Catch2 2.13's discovery cuts a test name at ';' into two ctest tests that match nothing and
  # pass without running: no test name may hold one.
  if(LABKIT_CATCH2_MAJOR EQUAL 2)
    set(_list_names --list-test-names-only)
  else()
    set(_list_names --list-tests --verbosity quiet)
  endif()
  add_test(NAME "kit: every test name reaches ctest whole (no ';')"
           COMMAND sh -c "! \"$0\" \"$@\" | grep -n ';'" $<TARGET_FILE:kit_tests> ${_list_names})
  # The packet tracer's kernels exist once per instruction set and the CPU picks one; these run
  # the tracer's tests on the other copies too (on a CPU without the wider sets they repeat).
  foreach(isa generic avx2)
    add_test(NAME "kit:tracer kernels for ${isa}" COMMAND kit_tests "[trace],[prune]")
    set_tests_properties("kit:tracer kernels for ${isa}" PROPERTIES TIMEOUT 300
                         ENVIRONMENT "SDL_VIDEODRIVER=dummy;LABKIT_PACKET_ISA=${isa}")
  endforeach()
endif()
