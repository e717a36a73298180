#pragma once
// XDMF 3 sidecar for ParaView: a temporal collection of frames; each frame holds the particles
// (points with radius, velocity and angular velocity) and the rods (line elements, 2-node
// "Polyline" or 3-node "Edge_3", with velocity and rotation), all read by hyperslab from the
// HDF5 file written beside it.
#include <cstddef>
#include <string>
#include <vector>

namespace psy::io {

struct XdmfLayout {
  std::size_t particles = 0;        // N, 0 -> no particle grid
  std::size_t rod_nodes = 0;        // M, 0 -> no rod grid
  std::size_t rod_elements = 0;     // E
  int nodes_per_element = 2;        // k: 2 or 3
};

// The XDMF text for `times.size()` frames of the HDF5 file named `h5_name` (relative to the
// sidecar).
std::string xdmf_text(const XdmfLayout& layout, const std::string& h5_name,
                      const std::vector<double>& times);

}  // namespace psy::io
