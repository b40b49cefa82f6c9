// A TOML file read for an option (--config): one reader for every command.
#pragma once

#include <string>

#include <toml++/toml.h>

namespace frictionlab {

// The file's table. Throws InputError naming the option and the file: a
// folder, a file that cannot be opened (with the system's reason), or a parse
// error with its line and column. The file is read as a stream, so a FIFO
// (`--config <(...)`) works.
toml::table read_toml_file(const std::string& option, const std::string& path);

}  // namespace frictionlab
