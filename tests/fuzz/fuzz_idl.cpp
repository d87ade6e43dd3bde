// Harness: IDL text through the tools' parser and schema set (mav_introspection), the way
// `mav bag` reads the schemas a recording carries. The input is split at "--8<--" lines into
// files (a.idl, b.idl, ...: a later one may use the types of earlier ones), added to a fresh
// SchemaSet; then every struct it accepted decodes three payloads (all zero bytes, all 0x01
// bytes, the input itself) and renders what decodes. add_files must accept or throw IdlError;
// decoding must return or throw CdrError (its depth limit stops a self-referencing struct).
#include <span>
#include <string>
#include <vector>

#include "dataset_files.hpp"
#include "fuzz_support.hpp"
#include "mav_introspection/cdr_decoder.hpp"
#include "mav_introspection/idl_parser.hpp"
#include "mav_introspection/idl_schema.hpp"
#include "mav_introspection/text_renderer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<mav::introspection::IdlSource> files;
  for (const std::string_view part : mav::fuzz::split_parts(text)) {
    std::string name = std::to_string(files.size());  // f0.idl, f1.idl, ...
    name.insert(0, 1, 'f');
    name.append(".idl");
    files.push_back({std::move(name), std::string(part)});
  }
  mav::introspection::SchemaSet set;
  try {
    set.add_files(files);
  } catch (const mav::introspection::IdlError&) {
    return 0;
  }
  const std::vector<std::uint8_t> zeros(256, 0x00);
  std::vector<std::uint8_t> ones(256, 0x01);
  ones[0] = 0x00;  // encapsulation: CDR little endian
  for (const std::string& name : set.struct_names()) {
    const mav::introspection::StructType& type = set.get_struct(name);
    (void)set.files_for(type);
    for (const auto& payload : {std::span<const std::uint8_t>(zeros), std::span<const std::uint8_t>(ones),
                                std::span<const std::uint8_t>(data, size)}) {
      try {
        (void)mav::introspection::to_text(mav::introspection::decode_cdr(payload, type));
      } catch (const mav::introspection::CdrError&) {
      }
    }
  }
  return 0;
}
