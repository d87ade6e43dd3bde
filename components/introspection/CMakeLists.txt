# Decodes any topic's CDR bytes from the project's IDL text, without generated code: for
# `mav topic echo` and recorders. Pure C++ on raw bytes (no Fast DDS headers); mav_idl only
# supplies the embedded IDL texts.
mav_add_library(mav_introspection
  SOURCES
    src/absurd_sample.cpp
    src/array_stats.cpp
    src/cdr_decoder.cpp
    src/idl_lexer.cpp
    src/idl_parser.cpp
    src/idl_schema.cpp
    src/idl_types.cpp
    src/json_renderer.cpp
    src/scalar_format.cpp
    src/text_renderer.cpp
    src/value.cpp
  DEPS mav_idl nlohmann_json::nlohmann_json)
if(MAV_BUILD_TESTS)
  # The tests serialize with the generated types and fastcdr, then decode with the library.
  mav_add_test(introspection_test
    SOURCES tests/introspection_test.cpp tests/idl_schema_test.cpp tests/render_test.cpp tests/absurd_sample_test.cpp
    DEPS mav_introspection mav_idl LABELS unit)
endif()
