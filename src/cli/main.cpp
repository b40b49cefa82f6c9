// frictionlab: the command line. Each subcommand lives in its own file.
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "frictionlab/parameters.hpp"
#include "frictionlab/solver_error.hpp"
#include "frictionlab/version.hpp"

namespace {

const char* kUsage =
    "usage: frictionlab <command> [options]\n"
    "\n"
    "Coulomb friction in an electrohydraulic actuator: fixed-step and event-driven simulation.\n"
    "\n"
    "commands:\n"
    "  simulate     run one simulation and write its trajectory (CSV) and summary (JSON)\n"
    "  figure3      reproduce the paper's Figure 3 (CSV, JSON and PNG)\n"
    "  sweep        accuracy and cost of every strategy across mass, stiffness and accuracy\n"
    "  scenarios    every method on the named scenarios (sine tracking, slow ramp, ...)\n"
    "  parameters   list the parameter names, defaults and allowed ranges\n"
    "\n"
    "options:\n"
    "  --help       this text; 'frictionlab <command> --help' for a command\n"
    "  --version    the program version\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = argv[1];
  try {
    if (command == "--help" || command == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (command == "--version") {
      std::cout << "frictionlab " << frictionlab::kVersion << "\n";
      return 0;
    }
    if (command == "simulate") return frictionlab::cli::simulate_command(argc - 1, argv + 1);
    if (command == "sweep") return frictionlab::cli::sweep_command(argc - 1, argv + 1);
    if (command == "figure3") return frictionlab::cli::figure3_command(argc - 1, argv + 1);
    if (command == "scenarios") return frictionlab::cli::scenarios_command(argc - 1, argv + 1);
    if (command == "parameters") return frictionlab::cli::parameters_command(argc - 1, argv + 1);
    throw frictionlab::InputError("unknown command '" + command + "'; allowed: simulate, figure3, sweep, scenarios, parameters");
  } catch (const frictionlab::InputError& error) {
    std::cerr << "frictionlab: error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "frictionlab: failure: " << error.what() << "\n";
    return 1;
  }
}
