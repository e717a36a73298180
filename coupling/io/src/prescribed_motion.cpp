#include "io/prescribed_motion.hpp"

#include <sstream>

#include "io/json_input.hpp"

namespace io {

namespace {

// Four significant digits, as the stability lines print their ratios.
std::string number(double x) {
  std::ostringstream o;
  o.precision(4);
  o << x;
  return o.str();
}

}  // namespace

std::vector<PrescribedFrequency> wall_frequencies(const psy::SceneDef& scene, double dt) {
  std::vector<PrescribedFrequency> out;
  for (std::size_t k = 0; k < scene.walls.size(); ++k)
    if (scene.walls[k].motion.type == psy::MotionDef::Type::sine)
      out.push_back({"/walls/" + std::to_string(k) + "/motion/frequency", scene.walls[k].motion.frequency, dt});
  return out;
}

std::vector<std::string> check_prescribed_frequencies(const std::vector<PrescribedFrequency>& motions,
                                                      const std::string& file) {
  std::vector<std::string> warnings;
  for (const PrescribedFrequency& m : motions) {
    const double nyquist = 0.5 / m.dt;
    const std::string rate = "the Nyquist rate 1 / (2 dt) = " + number(nyquist) + " Hz of the step dt = " +
                             number(m.dt) + " s that samples it";
    if (m.frequency > nyquist)
      throw CaseError(file, m.pointer,
                      "a frequency of " + number(m.frequency) + " Hz is above " + rate +
                          ": the motion is aliased at every step (expected at most " + number(nyquist) +
                          " Hz, or a smaller /time/dt)");
    if (m.frequency > 0.1 * nyquist)
      warnings.push_back(m.pointer + " = " + number(m.frequency) + " Hz: above a tenth of " + rate +
                         " (" + number(1.0 / (m.frequency * m.dt)) + " steps a period; 20 or more resolve it)");
  }
  return warnings;
}

}  // namespace io
