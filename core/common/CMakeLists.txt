# cairn_common: header-only pieces shared by several core libraries (no Qt, no Eigen).
add_library(cairn_common INTERFACE)
target_include_directories(cairn_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(cairn_common INTERFACE cxx_std_20)
