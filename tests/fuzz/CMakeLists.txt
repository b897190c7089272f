# libFuzzer targets (docs/reliability.md, "Fuzzing"): each links libFuzzer's main; ctest runs
# each for a few seconds from its seed corpus with a fixed seed (new inputs go to a scratch
# directory, never into the stored corpus). `make fuzz` runs them longer.
set(CYTOQUAKE_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz target runs under ctest")
foreach(target network_json condition_toml matrix_market trajectory)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE cytoquake_io cytoquake_sim)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${target}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                   ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz_target.sh $<TARGET_FILE:fuzz_${target}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict
                   ${CMAKE_CURRENT_BINARY_DIR}/scratch_${target} ${CYTOQUAKE_FUZZ_SECONDS})
  set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT 600)
endforeach()
