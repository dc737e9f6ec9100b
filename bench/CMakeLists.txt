# Every bench/*_bench.cc is one Google Benchmark program. Timings are measured and
# reported in docs/performance.md, never asserted.
file(GLOB FRODE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${FRODE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE frode_solvers frode_special frode_verification benchmark::benchmark
                                        benchmark::benchmark_main)
  frode_set_warnings(${name})
endforeach()
# The problem-file speed goal (issue 14) also needs the problem-file library and the
# example file.
if(TARGET problem_file_bench)
  if(FRODE_WITH_PROBLEM_FILES)
    target_link_libraries(problem_file_bench PRIVATE frode_problems)
    target_compile_definitions(problem_file_bench PRIVATE FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  else()
    set_target_properties(problem_file_bench PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endif()

# The large implicit systems of issue 21, timed as whole programs (bench/large_implicit.sh):
# the 2D reaction-diffusion example built in-tree from its own source, so the bench runs
# exactly what a user of the installed package runs.
add_executable(reaction_diffusion_example ${PROJECT_SOURCE_DIR}/examples/reaction_diffusion.cc)
target_link_libraries(reaction_diffusion_example PRIVATE frode_solvers frode_special)

# The automobile's continuous loop, uniform against adaptive steps (issue 19): a plain
# program (every run is one whole solve), bench/automobile_work_precision.sh.
add_executable(automobile_work_precision automobile_work_precision.cc)
target_link_libraries(automobile_work_precision PRIVATE frode_models)
frode_set_warnings(automobile_work_precision)

# KLU's solve against frode's copy of its factors (issue 21): calls KLU directly.
target_link_libraries(klu_solve_bench PRIVATE SUNDIALS::KLU)
