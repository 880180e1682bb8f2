# libFuzzer targets (ROVERLOOP_FUZZ=ON, clang only; run them with scripts/fuzz). Each
# <name>_fuzzer.cc feeds whole inputs to one reader of untrusted bytes; the seeds are in
# corpus/<name>_fuzzer/. The libraries they link are instrumented by the top-level
# CMakeLists.txt (-fsanitize=fuzzer-no-link,address,undefined).

# scripts/fuzz reads the list of the targets this build has from fuzzers.txt.
set(ROVERLOOP_FUZZERS_FILE ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt)
file(WRITE ${ROVERLOOP_FUZZERS_FILE} "")

function(roverloop_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} roverloop_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  file(APPEND ${ROVERLOOP_FUZZERS_FILE} "${name}\n")
endfunction()

roverloop_add_fuzzer(scenario_fuzzer roverloop_proto roverloop_core)

roverloop_add_fuzzer(event_script_fuzzer roverloop_proto)
target_compile_definitions(event_script_fuzzer PRIVATE
  ROVERLOOP_LAB_SINGLE="${PROJECT_SOURCE_DIR}/scenarios/lab-single.textproto")

roverloop_add_fuzzer(benchmark_readers_fuzzer roverloop_core)

roverloop_add_fuzzer(envelope_fuzzer roverloop_coordinator roverloop_agents roverloop_proto)
target_compile_definitions(envelope_fuzzer PRIVATE
  ROVERLOOP_LAB_SINGLE="${PROJECT_SOURCE_DIR}/scenarios/lab-single.textproto")

# The decoder's implementation came from branch `wire`; a checkout without it has
# nothing to fuzz here.
if(EXISTS ${PROJECT_SOURCE_DIR}/proto/link_frame.cc)
  roverloop_add_fuzzer(frame_decoder_fuzzer roverloop_proto)
else()
  message(STATUS "proto/link_frame.cc does not exist yet: frame_decoder_fuzzer is not built")
endif()

# Writes the binary seeds of envelope_fuzzer and frame_decoder_fuzzer (run by hand,
# see write_link_corpus.cc).
add_executable(write_link_corpus write_link_corpus.cc)
target_link_libraries(write_link_corpus PRIVATE roverloop_proto roverloop_warnings)
target_compile_definitions(write_link_corpus PRIVATE
  ROVERLOOP_LAB_SINGLE="${PROJECT_SOURCE_DIR}/scenarios/lab-single.textproto")
