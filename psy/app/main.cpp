// psy: runs a pure granular case (no rods) with the DEM engine alone.
#include <cmath>
#include <iostream>
#include <sstream>

#include "psy/io/particle_output.hpp"
#include "psy/io/run_loop.hpp"
#include "psy/world.hpp"

namespace {

using namespace psy;
using namespace psy::io;

class GranularSimulation final : public Simulation {
 public:
  explicit GranularSimulation(const SceneDef& scene) : world_(scene) {}

  void advance() override {
    world_.step();
    check_finite();
  }
  double time() const override { return world_.time(); }
  long steps() const override { return world_.steps(); }
  double dt() const override { return world_.dt(); }

  void describe_output(ResultFile& file) const override {
    describe_particle_output(file, world_.particles());
    for (const char* name : {"energy/kinetic", "energy/external_work"}) file.add_series(name, {});
    XdmfLayout layout;
    layout.particles = world_.particles().size();
    file.set_xdmf_layout(layout);
  }

  void write_frame(ResultFile& file) const override {
    write_particle_frame(file, world_.particles());
    const double kinetic = world_.kinetic_energy();
    const double gravity_work = initial_potential_ - world_.potential_energy();
    file.append("energy/kinetic", &kinetic);
    file.append("energy/external_work", &gravity_work);
  }

 private:
  // A non-finite state means the step is far past its stability limit: stop, keep the file.
  void check_finite() const {
    const ParticleStore& p = world_.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.position[i].allFinite() || !p.velocity[i].allFinite()) {
        std::ostringstream msg;
        msg << "diverged at step " << world_.steps() << ", t = " << world_.time()
            << " s: particle " << i << " has a non-finite position or velocity (dt = "
            << world_.dt() << " s is too large for the stiffest contact?)";
        throw RunFailure(msg.str());
      }
    }
  }

  World world_;
  double initial_potential_ = world_.potential_energy();
};

}  // namespace

int main(int argc, char** argv) {
  return run_program(argc, argv, "psy", "Runs a pure granular case (particles, walls; no rods) with the DEM engine.",
                     [](CaseInput& in) -> std::unique_ptr<Simulation> {
                       JsonNode root = in.document.root();
                       if (auto rods = root.find("rods"))
                         rods->fail("psy runs pure granular cases; run cases with rods with the giraffe host");
                       const auto materials = read_materials(root);
                       SceneDef scene = read_scene(root, materials, in.run);
                       return std::make_unique<GranularSimulation>(scene);
                     });
}
