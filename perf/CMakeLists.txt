# Benchmarks: Google Benchmark binaries; results recorded in perf/RESULTS.md.
add_executable(geometry_bench geometry_bench.cpp)
target_link_libraries(geometry_bench PRIVATE vfreg::geometry benchmark::benchmark vfreg::warnings)

add_executable(estep_bench estep_bench.cpp)
target_link_libraries(estep_bench PRIVATE vfreg::registration TBB::tbb benchmark::benchmark vfreg::warnings)

add_executable(cpd_scenarios cpd_scenarios.cpp)
target_link_libraries(cpd_scenarios PRIVATE vfreg::registration vfreg::phantom TBB::tbb vfreg::warnings)

add_executable(phantom_accuracy phantom_accuracy.cpp)
target_link_libraries(phantom_accuracy PRIVATE vfreg::registration vfreg::phantom vfreg::warnings)

add_executable(table1 table1.cpp)
target_link_libraries(table1 PRIVATE vfreg::fixture vfreg::phantom vfreg::warnings)
