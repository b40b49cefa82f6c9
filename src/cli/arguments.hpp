// A small, strict argv walker: every option is known, every value is present.
#pragma once

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "frictionlab/options.hpp"
#include "frictionlab/parameters.hpp"
#include "frictionlab/scenarios.hpp"
#include "frictionlab/strategy.hpp"

namespace frictionlab::cli {

class Arguments {
 public:
  Arguments(int argc, char** argv, int first) : args_(argv + first, argv + argc) {}
  bool done() const { return index_ >= args_.size(); }
  const std::string& peek() const { return args_[index_]; }
  std::string next() { return args_[index_++]; }
  // The value of the option just read: "--name VALUE" or "--name=VALUE".
  std::string value_of(std::string& option) {
    if (auto eq = option.find('='); eq != std::string::npos) {
      std::string value = option.substr(eq + 1);
      option = option.substr(0, eq);
      return value;
    }
    if (done()) throw InputError(option + ": a value is required");
    return next();
  }

 private:
  std::vector<std::string> args_;
  std::size_t index_ = 0;
};

// "--name" or "--name=value" matches name.
inline bool is_option(const std::string& arg, const char* name) {
  const std::string n(name);
  return arg == n || arg.rfind(n + "=", 0) == 0;
}

// The method parameter whose option this is ("--karnopp-band" or
// "--karnopp-band=..."), from the registry; null if none.
inline const MethodParameter* method_parameter_option(const std::string& arg) {
  for (const MethodInfo& m : methods())
    for (const MethodParameter& p : m.parameters)
      if (is_option(arg, p.option.c_str())) return &p;
  return nullptr;
}

// The methods, their families, accuracy knobs and own parameters, from the registry.
inline std::string methods_help() {
  std::ostringstream s;
  s << "methods:\n";
  for (const MethodInfo& m : methods()) {
    s << "  " << m.name << std::string(m.name.size() < 16 ? 16 - m.name.size() : 1, ' ') << to_string(m.family)
      << ", accuracy by --" << (m.accuracy.name == "step_s" ? "step-s" : m.accuracy.name) << ": " << m.summary << "\n";
    for (const MethodParameter& p : m.parameters)
      s << "      " << p.option << " V    " << p.meaning << " (" << p.name << ", default " << p.default_value << ")\n";
  }
  return s.str();
}

// The named scenarios with their one-line summaries.
inline std::string scenarios_help() {
  std::ostringstream s;
  s << "scenarios (--scenario NAME; docs/model.md, \"Scenarios\"):\n";
  for (const Scenario& sc : scenarios())
    s << "  " << sc.name << std::string(sc.name.size() < 16 ? 16 - sc.name.size() : 1, ' ') << sc.summary << "\n";
  return s.str();
}

// The option's name as the option parsers take it: "--bulk-moduli=1e9" ->
// "bulk_moduli"; a method parameter's option ("--karnopp-band") -> its name.
inline std::string setting_name(const std::string& option) {
  if (const MethodParameter* own = method_parameter_option(option)) return own->name;
  if (option.rfind("--", 0) != 0) return "";
  std::string name = option.substr(2, option.find('=') == std::string::npos ? std::string::npos : option.find('=') - 2);
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

}  // namespace frictionlab::cli
