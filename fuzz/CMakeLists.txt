# Built only in the clang configuration (-DADIT_FUZZ=ON) that the sanitizer build adds as an
# external project; see tests/CMakeLists.txt for the ctest that runs it.
add_executable(fuzz_scenario_loader scenario_loader_fuzz.cpp)
target_link_libraries(fuzz_scenario_loader PRIVATE adit_scripting)
target_link_options(fuzz_scenario_loader PRIVATE -fsanitize=fuzzer)

# The companion protocol's decoders, fed what a hostile client could send.
add_executable(fuzz_companion_decoder companion_decoder_fuzz.cpp)
target_link_libraries(fuzz_companion_decoder PRIVATE adit_protocol)
target_link_options(fuzz_companion_decoder PRIVATE -fsanitize=fuzzer)
