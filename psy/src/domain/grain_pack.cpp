#include "psy/domain/grain_pack.hpp"

#include <algorithm>
#include <stdexcept>

namespace psy::domain {

namespace {

constexpr std::size_t fixed = 4 + 8 * 3 + 4;  // header, eight 3-vectors, the quaternion

void put(std::vector<double>& out, const Vec3& v) { out.insert(out.end(), {v.x(), v.y(), v.z()}); }
Vec3 get3(const double* p) { return {p[0], p[1], p[2]}; }

}  // namespace

void pack_grain(const GrainStates& g, std::size_t k, double flag, std::vector<double>& out) {
  const std::uint32_t p0 = g.pair_row[k], p1 = g.pair_row[k + 1];
  const std::uint32_t w0 = g.wall_row[k], w1 = g.wall_row[k + 1];
  out.insert(out.end(), {static_cast<double>(g.id[k]), flag, static_cast<double>(p1 - p0),
                         static_cast<double>(w1 - w0)});
  put(out, g.position[k]), put(out, g.velocity[k]), put(out, g.angular_velocity[k]);
  const Eigen::Vector4d& q = g.orientation[k];
  out.insert(out.end(), {q[0], q[1], q[2], q[3]});
  put(out, g.force[k]), put(out, g.moment[k]);
  put(out, g.external_force[k]), put(out, g.external_moment[k]);
  put(out, g.build_position[k]);
  for (std::uint32_t p = p0; p < p1; ++p) {
    out.push_back(static_cast<double>(g.pair_partner[p]));
    put(out, g.pair_history[p]);
    out.push_back(g.pair_state[p]);
  }
  for (std::uint32_t w = w0; w < w1; ++w) {
    out.push_back(g.wall_plane[w]);
    put(out, g.wall_history[w]);
    out.push_back(g.wall_touching[w]);
  }
}

GrainStates unpack_grains(std::span<const double> buf, std::vector<unsigned char>& flags) {
  struct Ref {
    double id;
    std::size_t at;
  };
  std::vector<Ref> refs;
  for (std::size_t at = 0; at < buf.size();) {
    if (at + fixed > buf.size()) throw std::logic_error("unpack_grains: a truncated record");
    refs.push_back({buf[at], at});
    at += fixed + 5 * static_cast<std::size_t>(buf[at + 2] + buf[at + 3]);
  }
  std::sort(refs.begin(), refs.end(), [](const Ref& a, const Ref& b) { return a.id < b.id; });
  GrainStates g;
  flags.clear();
  for (const Ref& r : refs) {
    const double* p = buf.data() + r.at;
    g.id.push_back(static_cast<std::uint32_t>(p[0]));
    flags.push_back(static_cast<unsigned char>(p[1]));
    const std::size_t np = static_cast<std::size_t>(p[2]), nw = static_cast<std::size_t>(p[3]);
    p += 4;
    g.position.push_back(get3(p)), g.velocity.push_back(get3(p + 3));
    g.angular_velocity.push_back(get3(p + 6));
    g.orientation.emplace_back(p[9], p[10], p[11], p[12]);
    p += 13;
    g.force.push_back(get3(p)), g.moment.push_back(get3(p + 3));
    g.external_force.push_back(get3(p + 6)), g.external_moment.push_back(get3(p + 9));
    g.build_position.push_back(get3(p + 12));
    p += 15;
    for (std::size_t q = 0; q < np; ++q, p += 5) {
      g.pair_partner.push_back(static_cast<std::uint32_t>(p[0]));
      g.pair_history.push_back(get3(p + 1));
      g.pair_state.push_back(static_cast<unsigned char>(p[4]));
    }
    g.pair_row.push_back(static_cast<std::uint32_t>(g.pair_partner.size()));
    for (std::size_t q = 0; q < nw; ++q, p += 5) {
      g.wall_plane.push_back(static_cast<std::uint16_t>(p[0]));
      g.wall_history.push_back(get3(p + 1));
      g.wall_touching.push_back(static_cast<unsigned char>(p[4]));
    }
    g.wall_row.push_back(static_cast<std::uint32_t>(g.wall_plane.size()));
  }
  return g;
}

}  // namespace psy::domain
