#include <fstream>
#include <string>
#include <thread>

#include <Eigen/Core>
#include <sundials/sundials_config.h>

#include "frictionlab/sweep.hpp"
#include "frictionlab/version.hpp"
#include "summaries.hpp"

namespace frictionlab {

nlohmann::json environment_json() {
  std::string cpu = "unknown";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return {
      {"frictionlab", kVersion},
      {"sundials", SUNDIALS_VERSION},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION)},
      {"compiler", std::string("g++ ") + __VERSION__},
      {"build_type", FRICTIONLAB_BUILD_TYPE},
      {"cpu", cpu},
      {"hardware_threads", std::thread::hardware_concurrency()},
  };
}

}  // namespace frictionlab
