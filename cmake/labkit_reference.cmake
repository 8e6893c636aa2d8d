# The engine's reference part (src/kit/reference/): the code that answers the labs' graded tasks
# (the SDFs and operators, the march loops, marching squares and cubes, interval arithmetic and
# pruning, and what evaluates them, the exact intersections included: a march in double).
# The public headers in src/kit/ only declare it.
#   In the kit it is built from source: target labkit_reference (a static library).
#   The student kit (./labkit export-student) ships it prebuilt instead, for one platform:
#   src/kit/reference/lib/liblabkit_reference-<platform>.a, and labkit_reference is that file.
# labkit_kit links labkit_reference and labkit_reference links labkit_kit back (static
# libraries; CMake repeats them on the link line).

set(LABKIT_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/src/kit/reference")
set(LABKIT_REFERENCE_SOURCES sdf.cpp scene.cpp trace.cpp trace_packets.cpp gradient.cpp contour.cpp
                             metaballs.cpp marching_cubes.cpp interval.cpp prune.cpp glsl.cpp
                             intersect.cpp)
list(TRANSFORM LABKIT_REFERENCE_SOURCES PREPEND "${LABKIT_REFERENCE_DIR}/")

# The platform a prebuilt library is for: the processor, on Linux (x86_64-linux, aarch64-linux).
# The student kit ships one per platform, built with the oldest compiler the kit supports
# (GCC 11) and checked to need no newer glibc or libstdc++ symbols than Ubuntu 22.04's
# (./labkit export-student), so GCC 11 and 12 and clang link it alike.
string(TOLOWER "${CMAKE_SYSTEM_PROCESSOR}" _cpu)
if(_cpu STREQUAL "amd64")
  set(_cpu x86_64)
elseif(_cpu STREQUAL "arm64")
  set(_cpu aarch64)
endif()
string(TOLOWER "${_cpu}-${CMAKE_SYSTEM_NAME}" LABKIT_PLATFORM)
set(LABKIT_REFERENCE_LIBRARY_NAME "liblabkit_reference-${LABKIT_PLATFORM}.a")

set(_present "")
set(_missing "")
foreach(src IN LISTS LABKIT_REFERENCE_SOURCES)
  if(EXISTS "${src}")
    list(APPEND _present "${src}")
  else()
    list(APPEND _missing "${src}")
  endif()
endforeach()

if(NOT _missing)
  add_library(labkit_reference STATIC ${LABKIT_REFERENCE_SOURCES})
  target_include_directories(labkit_reference PUBLIC "${PROJECT_SOURCE_DIR}/src")
  target_compile_definitions(labkit_reference PUBLIC GLM_FORCE_CTOR_INIT)
  target_compile_options(labkit_reference PRIVATE -Wall -Wextra)
  # the tracers and the mesher: see trace_packets.cpp and marching_cubes.cpp
  set_source_files_properties("${LABKIT_REFERENCE_DIR}/trace.cpp"
                              "${LABKIT_REFERENCE_DIR}/trace_packets.cpp" PROPERTIES
                              COMPILE_OPTIONS "-O3")
  set_source_files_properties("${LABKIT_REFERENCE_DIR}/marching_cubes.cpp" PROPERTIES
                              COMPILE_OPTIONS "-O3")
  target_link_libraries(labkit_reference PUBLIC glm::glm PkgConfig::CAIRO PkgConfig::OIIO
                                                SDL2::SDL2 Threads::Threads labkit::float_contract)
  message(STATUS "Implicit Lab: the engine's reference part built from source (src/kit/reference/)")
elseif(_present)
  list(JOIN _missing "\n  " _missing_list)
  message(FATAL_ERROR "Implicit Lab: src/kit/reference/ holds only some of the reference part's "
                      "sources; missing:\n  ${_missing_list}\nRestore them (git checkout "
                      "src/kit/reference) or delete them all to use the prebuilt library.")
else()
  set(_lib "${LABKIT_REFERENCE_DIR}/lib/${LABKIT_REFERENCE_LIBRARY_NAME}")
  if(NOT EXISTS "${_lib}")
    file(GLOB _shipped RELATIVE "${LABKIT_REFERENCE_DIR}/lib" "${LABKIT_REFERENCE_DIR}/lib/liblabkit_reference-*.a")
    if(_shipped)
      list(JOIN _shipped ", " _shipped)
    else()
      set(_shipped "none")
    endif()
    message(FATAL_ERROR
      "Implicit Lab: this kit ships the engine's reference part prebuilt, and not for this "
      "platform.\n  this platform: ${LABKIT_PLATFORM} (processor and system)\n"
      "  shipped in src/kit/reference/lib/: ${_shipped}\n"
      "The kit runs on x86_64 and aarch64 Linux (on a Mac or Windows: in Docker, a Linux VM "
      "or WSL; README \"Platforms\").")
  endif()
  add_library(labkit_reference STATIC IMPORTED GLOBAL)
  set_target_properties(labkit_reference PROPERTIES IMPORTED_LOCATION "${_lib}")
  target_link_libraries(labkit_reference INTERFACE glm::glm PkgConfig::CAIRO PkgConfig::OIIO
                                                   SDL2::SDL2 Threads::Threads)
  message(STATUS "Implicit Lab: the engine's reference part prebuilt for ${LABKIT_PLATFORM} "
                 "(src/kit/reference/lib/${LABKIT_REFERENCE_LIBRARY_NAME})")
endif()
# The reference part calls the rest of the engine (images, cameras, canvases, parallel tiles).
set_property(TARGET labkit_reference APPEND PROPERTY INTERFACE_LINK_LIBRARIES "$<LINK_ONLY:labkit_kit>")
