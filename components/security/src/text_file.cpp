#include "text_file.hpp"

#include <fstream>
#include <sstream>

namespace mav::security::detail {

bool read_text_file(const std::filesystem::path& file, std::string& content, std::string& error) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    error = "cannot open it";
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  content = s.str();
  return true;
}

}  // namespace mav::security::detail
