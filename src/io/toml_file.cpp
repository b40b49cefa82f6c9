#include "toml_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "frictionlab/parameters.hpp"

namespace frictionlab {

toml::table read_toml_file(const std::string& option, const std::string& path) {
  const std::string where = option + " '" + path + "': ";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(where + "is a directory, not a TOML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + "cannot be opened (" + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(where + "cannot be read (" + std::strerror(errno) + ")");
  try {
    return toml::parse(text.str(), path);
  } catch (const toml::parse_error& error) {
    std::ostringstream s;
    s << where << error.description();
    if (error.source().begin.line > 0)
      s << " (line " << error.source().begin.line << ", column " << error.source().begin.column << ")";
    throw InputError(s.str());
  }
}

}  // namespace frictionlab
