# One Catch2 test executable per library, each test case registered in CTest with a label.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(test_main STATIC main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)

function(add_library_tests name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE test_main ${ARGN})
  target_compile_definitions(test_${name} PRIVATE
    SOURCE_DIR="${CMAKE_SOURCE_DIR}" BINARY_DIR="${CMAKE_BINARY_DIR}")
  # In the sanitizer build (GRANULAR_RODS_SANITIZE) every library test is labelled `sanitize`.
  set(label ${name})
  if(GRANULAR_RODS_SANITIZE)
    set(label sanitize)
  endif()
  catch_discover_tests(test_${name} PROPERTIES LABELS ${label}
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

add_library_tests(psy psy app_io)
target_include_directories(test_psy PRIVATE ${CMAKE_SOURCE_DIR}/psy/src)  # tests of internal laws
add_library_tests(giraffe giraffe)
# giraffe's tests also check its internals (element, rotation update, contact kernels: giraffe/src).
target_include_directories(test_giraffe PRIVATE ${CMAKE_SOURCE_DIR}/giraffe/src)
add_library_tests(coupling coupling)

# End-to-end checks of the executables (Debian's python3-h5py, hence /usr/bin/python3).
foreach(check usage broken_cases psy_refuses_rods sigkill xdmf divergence lock early_kill
              notes_and_warnings runaway output_errors)
  add_test(NAME cli_${check}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py ${CMAKE_BINARY_DIR}/bin ${check})
  set_tests_properties(cli_${check} PROPERTIES LABELS cli)
endforeach()
# The guards (cases/README.md, Guards) and the stability boundaries against theory (coarse grids, seconds).
foreach(check silent_failures guard_setting hertz_boundary spring_boundary pass_through)
  add_test(NAME cli_guards_${check}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_guards.py ${CMAKE_BINARY_DIR}/bin ${check})
  set_tests_properties(cli_guards_${check} PROPERTIES LABELS cli)
endforeach()
# Restart: runs killed with SIGKILL between checkpoints and continued, bit-identical (--restart).
foreach(check psy_settling paper_6_1 adaptive sieve refusals)
  add_test(NAME cli_restart_${check}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_restart.py ${CMAKE_BINARY_DIR}/bin ${check})
  set_tests_properties(cli_restart_${check} PROPERTIES LABELS cli)
endforeach()
# Faults never passed silently: output targets, damaged checkpoints, non-finite energy, aliasing.
foreach(check output_targets checkpoint_integrity foreign_checkpoint non_finite_energy motion_frequency
              generation)
  add_test(NAME cli_faults_${check}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_faults.py ${CMAKE_BINARY_DIR}/bin ${check})
  set_tests_properties(cli_faults_${check} PROPERTIES LABELS cli)
endforeach()
add_test(NAME cases_schema_and_parser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_cases.py ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(cases_schema_and_parser PROPERTIES LABELS cli)
# scripts/study.py: a small dt sweep with runs that stop, rows and fitted orders checked.
add_test(NAME cli_study
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_study.py ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(cli_study PROPERTIES LABELS cli)

# The README's two library examples, shown verbatim, built and run.
add_test(NAME cli_examples
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_examples.py ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(cli_examples PROPERTIES LABELS cli)

# Seeded fuzzing: 2000 mutants of the shipped cases to --check, 40 short runs, 12 restarts of
# checkpoints with a flipped byte and the output-target runs (tests/cli/fuzz_cases.py).
add_test(NAME cli_fuzz_cases
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/fuzz_cases.py ${CMAKE_BINARY_DIR}/bin
                 --mutants 2000 --runs 40 --seed 13 --faults 12)
set_tests_properties(cli_fuzz_cases PROPERTIES LABELS cli TIMEOUT 1200)

# The Python module (python/README.md), with Debian's pytest: the module from BUILD/python, the
# executables from BUILD/bin, run from the source tree (the examples read cases/ from there).
if(TARGET granular_rods_core)
  foreach(check case simulation restart examples)
    add_test(NAME python_${check}
             COMMAND ${GRANULAR_RODS_PYTHON} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${check}.py
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(python_${check} PROPERTIES LABELS python
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRANULAR_RODS_BIN=${CMAKE_BINARY_DIR}/bin")
  endforeach()
endif()

# The source layout: no include runs from a library up to a layer above it, no include loops
# between modules, at most two functions over 100 lines (scripts/check_layout.py).
add_test(NAME layout_rules COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_layout.py)
set_tests_properties(layout_rules PROPERTIES LABELS layout)

# ParaView (Debian's paraview, python3-paraview, xvfb: not installed by setup.sh) opens results
# without an error line and renders them; registered only where it is installed.
find_program(PVBATCH pvbatch)
find_program(XVFB_RUN xvfb-run)
if(PVBATCH AND XVFB_RUN)
  add_test(NAME cli_paraview
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_paraview.py ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(cli_paraview PROPERTIES LABELS cli RUN_SERIAL TRUE)
endif()

# psy on MPI ranks against the serial run, bit for bit (tests/mpi/test_mpi.py), on 2 and 4 ranks.
if(GRANULAR_RODS_MPI)
  foreach(ranks 2 4)
    foreach(check settling_deck settling_column wall_shear crossing_cut on_cut empty_rank restart threads
                  runaway)
      add_test(NAME mpi_${check}_${ranks}
               COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_mpi.py ${CMAKE_BINARY_DIR}/bin ${check} ${ranks})
      set_tests_properties(mpi_${check}_${ranks} PROPERTIES LABELS mpi TIMEOUT 600)
    endforeach()
  endforeach()
  add_test(NAME mpi_sleep_refused
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_mpi.py ${CMAKE_BINARY_DIR}/bin sleep_refused 2)
  set_tests_properties(mpi_sleep_refused PROPERTIES LABELS mpi)
  add_test(NAME mpi_coupled_host_refuses
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_mpi.py ${CMAKE_BINARY_DIR}/bin coupled_host_refuses 2)
  set_tests_properties(mpi_coupled_host_refuses PROPERTIES LABELS mpi)
endif()
