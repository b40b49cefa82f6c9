#pragma once

namespace frictionlab::cli {

int simulate_command(int argc, char** argv);    // argv[0] is "simulate"
int parameters_command(int argc, char** argv);  // argv[0] is "parameters"
int figure3_command(int argc, char** argv);     // argv[0] is "figure3"
int sweep_command(int argc, char** argv);       // argv[0] is "sweep"
int scenarios_command(int argc, char** argv);   // argv[0] is "scenarios"

}  // namespace frictionlab::cli
