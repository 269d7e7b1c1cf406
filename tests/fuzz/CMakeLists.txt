# libFuzzer targets, built with -DCAIRN_FUZZ=ON and clang (docs/fuzzing.md).
if(CAIRN_FUZZ)
  add_executable(fuzz_framer_decoder fuzz_framer_decoder.cpp)
  target_link_options(fuzz_framer_decoder PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_framer_decoder PRIVATE cairn_protocol)
endif()
