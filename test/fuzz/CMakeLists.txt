# libFuzzer targets for every input: the log readers, the YAML files (vehicle,
# estimator config, command configs) and the command-line parser. Each is
# also a short ctest run on a corpus seeded from the real PX4 files (their
# first 64 kB: the definitions and the first data), the CSV test logs and
# seed configs and command lines; run them longer by hand (./bench.sh --fuzz
# runs each for five minutes), e.g.
#   build-sanitize/test/fuzz/ulog_fuzzer -max_total_time=300 CORPUS_DIR
# Coverage instrumentation only where the fuzzers look (it slows everything).
target_compile_options(proxima_datasets PRIVATE -fsanitize=fuzzer-no-link)
foreach(reader ulog csv)
  add_executable(${reader}_fuzzer ${reader}_fuzzer.cc)
  target_link_libraries(${reader}_fuzzer PRIVATE proxima::datasets)
  target_link_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
if(PROXIMA_BUILD_APPS)
  target_compile_options(proxima_cli_commands PRIVATE -fsanitize=fuzzer-no-link)
  foreach(input config cli)
    add_executable(${input}_fuzzer ${input}_fuzzer.cc)
    target_link_libraries(${input}_fuzzer PRIVATE proxima_cli_commands)
    target_link_options(${input}_fuzzer PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz.seed_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus.sh ${PROJECT_SOURCE_DIR}/test/data ${corpus})
set_tests_properties(fuzz.seed_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus LABELS sanitize)
set(fuzzed ulog csv)
if(PROXIMA_BUILD_APPS)
  list(APPEND fuzzed config cli)
endif()
# The YAML and command-line targets build the whole command line per input
# (about 100 inputs a second): fewer runs in the suite.
set(runs_ulog 3000)
set(runs_csv 3000)
set(runs_config 800)
set(runs_cli 800)
foreach(input ${fuzzed})
  add_test(NAME fuzz.${input}_smoke
    COMMAND ${input}_fuzzer -runs=${runs_${input}} -max_len=65536 -rss_limit_mb=2048
            ${corpus}/${input})
  set_tests_properties(fuzz.${input}_smoke PROPERTIES FIXTURES_REQUIRED fuzz_corpus
                       LABELS sanitize)
endforeach()
