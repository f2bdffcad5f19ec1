# libFuzzer harnesses (CLUMPKIT_FUZZ, clang): one per reader of user files. scripts/fuzz runs
# each on its committed seed corpus (fuzz/corpus/NAME); `make fuzz` runs them for long.
foreach(name clump_file scenario piling_config import mesh final_state)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE clumpkit::dem clumpkit::shape)
endforeach()
