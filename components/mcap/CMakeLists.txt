# mcap: the MCAP recording file format (https://mcap.dev/spec) as a pure library: a streaming,
# crash-safe Writer (chunks compressed with zstd or lz4 frames, indexed summary) and a Reader
# that uses the summary when there is one and recovers truncated or damaged files by a linear
# scan, reporting the byte offset of the damage. `mav record` / `mav replay` / `mav bag info`
# build on it; no DDS here (messages are opaque CDR bytes).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

mav_add_library(mav_mcap
  SOURCES
    src/crc32.cpp
    src/record_encoding.cpp
    src/compression.cpp
    src/posix_file.cpp
    src/writer_options.cpp
    src/writer.cpp
    src/read_error.cpp
    src/chunk_decoder.cpp
    src/linear_cursor.cpp
    src/log_time_cursor.cpp
    src/reader.cpp
    src/info.cpp
  DEPS mav_config)
target_link_libraries(mav_mcap PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)
target_compile_definitions(mav_mcap PRIVATE MAV_MCAP_PROJECT_VERSION="${PROJECT_VERSION}")

# The write-cost figure (15 Hz VGA frames + 200 Hz small messages, zstd and lz4): build/bin.
add_executable(mcap_bench_probe bench/mcap_bench_probe.cpp)
target_link_libraries(mcap_bench_probe PRIVATE mav_mcap)
set_target_properties(mcap_bench_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(MAV_BUILD_TESTS)
  mav_add_test(mcap_test
    SOURCES
      tests/crc32_test.cpp
      tests/options_test.cpp
      tests/roundtrip_test.cpp
      tests/layout_test.cpp
      tests/truncation_test.cpp
      tests/corruption_test.cpp
    DEPS mav_mcap LABELS unit TIMEOUT 60)
  target_include_directories(mcap_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)

  # Independent reader: the official TypeScript @mcap/core (tests/interop/mcap) reads our files.
  find_package(OpenSSL REQUIRED)
  mav_add_test(mcap_interop_test SOURCES tests/interop_test.cpp
               DEPS mav_mcap nlohmann_json::nlohmann_json OpenSSL::Crypto LABELS integration TIMEOUT 120)
  target_include_directories(mcap_interop_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # For a direct run outside ctest (ctest sets MAV_SOURCE_DIR).
  target_compile_definitions(mcap_interop_test PRIVATE MAV_MCAP_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
