# labkit_add_lab(<NN-slug> <labNN> [PROGRAM_SOURCES file...]): wires one lab like every other.
#   (PROGRAM_SOURCES: more files of the lab program in labs/NN-slug/program/ beside main.cpp)
#   labNN_impl      the student's labNN.cpp (labs/) or the reference (solutions/), per LABKIT_SOLUTIONS
#   labNN-<slug>    the lab program (labs/NN-slug/program/main.cpp), in <build>/bin
#   labNN_test      the graded tests (tests/labNN_test.cpp) against labNN_impl, labelled "graded;labNN"
#   labNN_skeleton_test   the same tests against the committed skeleton, when LABKIT_SKELETON_DIR is set
function(labkit_add_lab dir lab)
  set(lab_src "${PROJECT_SOURCE_DIR}/labs/${dir}")
  if(LABKIT_SOLUTIONS)
    set(impl "${PROJECT_SOURCE_DIR}/solutions/${dir}/${lab}.cpp")
  else()
    set(impl "${lab_src}/${lab}.cpp")
  endif()
  # (An object library: linked as the object itself, no archive to write after each edit.)
  add_library(${lab}_impl OBJECT "${impl}")
  # A stub leaves its parameters unused until the task is done: only that warning is off here.
  # One section per function: grade.py reads which task's function references which symbol.
  target_compile_options(${lab}_impl PRIVATE -Wno-unused-parameter -ffunction-sections)
  target_include_directories(${lab}_impl PUBLIC "${lab_src}")
  target_link_libraries(${lab}_impl PUBLIC labkit_kit)

  string(REGEX REPLACE "^[0-9]+-" "" slug "${dir}")
  set(program "${lab}-${slug}")
  cmake_parse_arguments(PARSE_ARGV 2 ARG "" "" "PROGRAM_SOURCES")
  list(TRANSFORM ARG_PROGRAM_SOURCES PREPEND "${lab_src}/program/")
  add_executable(${program} "${lab_src}/program/main.cpp" ${ARG_PROGRAM_SOURCES})
  target_include_directories(${program} PRIVATE "${lab_src}/program")
  target_link_libraries(${program} PRIVATE ${lab}_impl)
  set_target_properties(${program} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

  if(NOT LABKIT_TESTS)
    return()
  endif()
  set(tests "${PROJECT_SOURCE_DIR}/tests/${lab}_test.cpp")
  # The instructor's hidden tests ([hidden]: shown after the due date), never in the student kit.
  if(EXISTS "${PROJECT_SOURCE_DIR}/tests/hidden/${lab}_test.cpp")
    list(APPEND tests "${PROJECT_SOURCE_DIR}/tests/hidden/${lab}_test.cpp")
  endif()
  add_executable(${lab}_test ${tests})
  target_link_libraries(${lab}_test PRIVATE ${lab}_impl labkit_grading Catch2::Catch2WithMain)
  set_target_properties(${lab}_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
  # Catch2 v2 flattens a LABELS list passed through PROPERTIES, so the labels go on afterwards.
  # ctest lists the tests from the program when it starts (cmake/labkit_ctest_tests.cmake).
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${lab}_ctest.cmake"
       "set(LABKIT_LAB ${lab})\nset(LABKIT_BIN \"${CMAKE_BINARY_DIR}/bin/${lab}_test\")\n"
       "set(LABKIT_LISTING \"${CMAKE_CURRENT_BINARY_DIR}/${lab}_ctest.listing\")\n"
       "set(LABKIT_CMAKE \"${CMAKE_COMMAND}\")\n"
       "set(LABKIT_RUN \"${CMAKE_CROSSCOMPILING_EMULATOR}\")\n"
       "include(\"${PROJECT_SOURCE_DIR}/cmake/labkit_ctest_tests.cmake\")\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               "${CMAKE_CURRENT_BINARY_DIR}/${lab}_ctest.cmake")

  if(LABKIT_SKELETON_DIR AND NOT EXISTS "${LABKIT_SKELETON_DIR}/labs/${dir}/${lab}.cpp")
    message(WARNING "${lab}: no committed skeleton in ${LABKIT_SKELETON_DIR}: commit "
                    "labs/${dir}/${lab}.cpp for the skeleton check")
  elseif(LABKIT_SKELETON_DIR)
    add_library(${lab}_skeleton STATIC "${LABKIT_SKELETON_DIR}/labs/${dir}/${lab}.cpp")
    target_compile_options(${lab}_skeleton PRIVATE -Wno-unused-parameter)
    target_include_directories(${lab}_skeleton PUBLIC "${lab_src}")
    target_link_libraries(${lab}_skeleton PUBLIC labkit_kit)
    add_executable(${lab}_skeleton_test ${tests})
    target_link_libraries(${lab}_skeleton_test PRIVATE ${lab}_skeleton labkit_grading
                                                       Catch2::Catch2WithMain)
    set_target_properties(${lab}_skeleton_test PROPERTIES
                          RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
  endif()
endfunction()

# labkit_add_bench(<labNN>): the lab's benchmark of the engine, tests/bench/labNN_bench.cpp ->
# bin/labNN_bench. Built with everything (so it cannot rot) but never run by ctest: speed is
# measured side by side with the peers (./labkit bench), not asserted in tests.
function(labkit_add_bench lab)
  add_executable(${lab}_bench "${PROJECT_SOURCE_DIR}/tests/bench/${lab}_bench.cpp")
  target_link_libraries(${lab}_bench PRIVATE labkit_kit)
  target_compile_definitions(${lab}_bench PRIVATE LABKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # its data files
  set_target_properties(${lab}_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endfunction()
