# Benchmarks: speed and quality, never asserted in tests. Results: bench/RESULTS.md.
add_executable(bench_union_properties bench_union_properties.cpp)
target_link_libraries(bench_union_properties PRIVATE clumpkit::shape fmt::fmt)
add_executable(bench_fit_quality bench_fit_quality.cpp)
add_executable(bench_fit_shapes bench_fit_shapes.cpp)
target_link_libraries(bench_fit_shapes PRIVATE clumpkit::shape fmt::fmt)
target_link_libraries(bench_fit_quality PRIVATE clumpkit::shape fmt::fmt)
add_executable(bench_dem_vs_liggghts bench_dem_vs_liggghts.cpp)
target_link_libraries(bench_dem_vs_liggghts PRIVATE clumpkit::dem clumpkit::shape fmt::fmt)
