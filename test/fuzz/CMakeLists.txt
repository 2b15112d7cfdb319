# libFuzzer targets for the log readers. Each is also a short ctest run on a
# corpus seeded from the real PX4 files (their first 64 kB: the definitions
# and the first data) and the CSV test logs; run them longer by hand, e.g.
#   build-asan/test/fuzz/ulog_fuzzer -max_total_time=300 CORPUS_DIR
# Coverage instrumentation only where the fuzzers look (it slows everything).
target_compile_options(proxima_datasets PRIVATE -fsanitize=fuzzer-no-link)
foreach(reader ulog csv)
  add_executable(${reader}_fuzzer ${reader}_fuzzer.cc)
  target_link_libraries(${reader}_fuzzer PRIVATE proxima::datasets)
  target_link_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()

set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz.seed_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus.sh ${PROJECT_SOURCE_DIR}/test/data ${corpus})
set_tests_properties(fuzz.seed_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus)
foreach(reader ulog csv)
  add_test(NAME fuzz.${reader}_smoke
    COMMAND ${reader}_fuzzer -runs=3000 -max_len=65536 -rss_limit_mb=2048 ${corpus}/${reader})
  set_tests_properties(fuzz.${reader}_smoke PROPERTIES FIXTURES_REQUIRED fuzz_corpus)
endforeach()
