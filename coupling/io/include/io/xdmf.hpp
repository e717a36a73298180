#pragma once
// XDMF 3 sidecar for ParaView: one temporal collection per grid, each frame read from the HDF5
// file written beside it through the frame's views: /xdmf/<grid>/<series>/<frame> is a virtual
// dataset [N, 3] on frame <frame> of /<grid>/<series> (no copy). ParaView's three XDMF readers
// (XDMF Reader, Xdmf3 Reader S and T) read plain datasets like these without errors; a
// hyperslab of the [F, N, 3] series makes the first print errors and the other two read nothing. A grid is a set of points (the particles) or of line
// elements on points (2-node "Polyline" or 3-node "Edge_3", e.g. a host's rods), with per-point
// scalars written once and per-point vectors written every frame.
#include <cstddef>
#include <string>
#include <vector>

namespace io {

struct XdmfGrid {
  std::string name;                 // grid and HDF5 group name, e.g. "particles": /particles/*
  std::size_t points = 0;           // N; the geometry is <group>/position [F, N, 3]
  std::size_t elements = 0;         // E, 0: points only; else <group>/elements [E, k]
  int nodes_per_element = 2;        // k: 2 or 3
  std::vector<std::string> static_scalars;  // <group>/<name> [N], written once
  std::vector<std::string> vectors;         // <group>/<name> [F, N, 3]
};

using XdmfLayout = std::vector<XdmfGrid>;

// Where the view of frame `frame` of the series /<group>/<name> lies.
std::string frame_view_path(const std::string& group, const std::string& name, std::size_t frame);

// The XDMF text for `times.size()` frames of the HDF5 file named `h5_name` (relative to the
// sidecar).
std::string xdmf_text(const XdmfLayout& layout, const std::string& h5_name,
                      const std::vector<double>& times);

}  // namespace io
