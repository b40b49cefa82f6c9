// Running the program as a user does (a shell command line) and reading the
// sweep CSVs it writes.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace frictionlab::testing {

struct Outcome {
  int exit_code;
  std::string stdout_text, stderr_text;
};

// Runs a shell command line, its stderr kept in stderr_path.
inline Outcome run_shell(const std::string& command_line, const std::string& stderr_path) {
  const std::string command = command_line + " 2>" + stderr_path;
  Outcome out{};
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (std::size_t got = fread(buffer, 1, sizeof buffer, pipe)) out.stdout_text.append(buffer, got);
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(stderr_path);
  std::stringstream s;
  s << e.rdbuf();
  out.stderr_text = s.str();
  return out;
}

// A CSV line split at the commas outside quotes.
inline std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) fields.emplace_back();
    else fields.back() += c;
  }
  return fields;
}

// A sweep CSV's rows without the given columns (those that differ from run to
// run: the wall times, the rank), one line per row.
inline std::string rows_without(const std::string& path, const std::set<std::string>& dropped) {
  std::ifstream in(path);
  std::string header, out;
  std::getline(in, header);
  const std::vector<std::string> names = csv_fields(header);
  for (std::string row; std::getline(in, row);) {
    const std::vector<std::string> fields = csv_fields(row);
    for (std::size_t i = 0; i < fields.size() && i < names.size(); ++i)
      if (!dropped.count(names[i])) out += fields[i] + ",";
    out += "\n";
  }
  return out;
}

}  // namespace frictionlab::testing
