# Benchmark executables (Google Benchmark). Built with CAIRN_BUILD_BENCHMARKS; run by hand
# or by .ci/run, which prints their figures. Never registered as tests.
find_package(benchmark REQUIRED)
add_executable(bench_packet_framer bench_packet_framer.cpp)
target_link_libraries(bench_packet_framer PRIVATE cairn_protocol benchmark::benchmark)
