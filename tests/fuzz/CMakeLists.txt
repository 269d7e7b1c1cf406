# libFuzzer targets, built with -DCAIRN_FUZZ=ON and clang (docs/fuzzing.md). Each target's
# properties live in a *_fuzz.cpp beside it, which a regular test also compiles to replay
# the seeds in corpus/<target> on every build.
if(CAIRN_FUZZ)
  function(cairn_add_fuzzer NAME)
    cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${NAME} ${NAME}.cpp ${F_SOURCES})
    target_link_options(${NAME} PRIVATE -fsanitize=fuzzer)
    target_include_directories(${NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
    target_compile_definitions(${NAME} PRIVATE CAIRN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_link_libraries(${NAME} PRIVATE ${F_LIBS})
  endfunction()
  cairn_add_fuzzer(fuzz_framer_decoder LIBS cairn_protocol)
  cairn_add_fuzzer(fuzz_gamebots_message SOURCES gamebots_message_fuzz.cpp LIBS cairn_gamebots)
  cairn_add_fuzzer(fuzz_layout_loader SOURCES layout_loader_fuzz.cpp LIBS cairn_protocol)
  cairn_add_fuzzer(fuzz_mapinfo SOURCES map_formats_fuzz.cpp LIBS cairn_maps Qt6::Core)
  cairn_add_fuzzer(fuzz_map_server SOURCES map_formats_fuzz.cpp LIBS cairn_maps Qt6::Core)
  # scenario.cpp alone, not all of cairn_runtime (SLAM, team, store): it needs only the simulator's worlds.
  cairn_add_fuzzer(fuzz_scenario SOURCES scenario_fuzz.cpp ${CMAKE_SOURCE_DIR}/core/runtime/scenario.cpp LIBS cairn_sim Qt6::Core Eigen3::Eigen)
  cairn_add_fuzzer(fuzz_mrclam_import SOURCES dataset_import_fuzz.cpp LIBS cairn_store)
  cairn_add_fuzzer(fuzz_carmen_import SOURCES dataset_import_fuzz.cpp LIBS cairn_store)
endif()
