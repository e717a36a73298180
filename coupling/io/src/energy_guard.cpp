#include "io/energy_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace io {

EnergyGuard::EnergyGuard(double threshold, std::vector<psy::StepLimit> limits)
    : threshold_(threshold), limits_(std::move(limits)) {}

std::string EnergyGuard::describe() const {
  if (!active()) return "energy guard off (/solver/energy_guard)";
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "energy guard: stops the run when the total energy exceeds its initial value by "
                "%.3g x (initial kinetic + strain + contact energy + largest |external work| so "
                "far); checked every %ld steps, with psy's contact energy every %ld "
                "(/solver/energy_guard: a number, or false)",
                threshold_, kLowerEvery, kExactEvery);
  return buf;
}

void EnergyGuard::start(const EnergyLedger& e) {
  started_ = true;
  e0_ = e.total;
  stored0_ = e.stored;
  work_max_ = std::abs(e.external_work);
}

std::optional<std::string> EnergyGuard::check(const EnergyLedger& e, long step, double time) {
  if (!active() || !started_) return std::nullopt;
  work_max_ = std::max(work_max_, std::abs(e.external_work));
  const double scale = stored0_ + work_max_;
  const double gain = e.total - e0_;
  if (!(scale > 0.0)) return std::nullopt;
  const double growth = gain / scale;
  if (std::isfinite(growth) && growth <= threshold_) {
    largest_growth_ = std::max(largest_growth_, growth);
    return std::nullopt;
  }
  std::ostringstream msg;
  msg.precision(4);
  msg << "energy blow-up at step " << step << ", t = " << time << " s: the total energy grew from "
      << e0_ << " J to " << e.total << " J, " << growth << " x the energy scale " << scale
      << " J (energy guard threshold " << threshold_ << ", /solver/energy_guard); likely cause: "
      << likely_cause();
  return msg.str();
}

void EnergyGuard::save_state(psy::StateArchive& out, const std::string& prefix) const {
  out.put_integer(prefix + "started", started_ ? 1 : 0);
  out.put_all(prefix + "reference", std::vector<double>{e0_, stored0_, work_max_, largest_growth_});
}

void EnergyGuard::restore_state(const psy::StateArchive& in, const std::string& prefix) {
  started_ = in.integer(prefix + "started") != 0;
  std::vector<double> r;
  in.get_all(prefix + "reference", r, 4);
  e0_ = r[0], stored0_ = r[1], work_max_ = r[2], largest_growth_ = r[3];
}

std::string EnergyGuard::likely_cause() const {
  std::ostringstream o;
  o.precision(4);
  const psy::StepLimit* closest = nullptr;
  for (const psy::StepLimit& l : limits_) {
    if (!l.stability) continue;
    if (l.exceeded()) {
      if (o.tellp() > 0) o << "; ";
      o << warning(l);
    }
    if (!closest || l.ratio() > closest->ratio()) closest = &l;
  }
  if (o.tellp() > 0) return o.str();
  // Resolution scales that know what an unresolved step can do (e.g. the rods' axial transit
  // under the trapezoidal rule).
  for (const psy::StepLimit& l : limits_)
    if (!l.stability && l.ratio() > 1.0 && !l.consequence.empty()) {
      if (o.tellp() > 0) o << "; ";
      o << "dt is " << l.ratio() << " x the " << l.name << ": " << l.consequence;
    }
  if (o.tellp() > 0) return o.str();
  if (closest)
    return "no stability limit of the case is exceeded (closest: " + closest->name + ", ratio " +
           std::to_string(closest->ratio()) + "); decrease time.dt";
  return "no stability limit known for this case; decrease time.dt";
}

}  // namespace io
