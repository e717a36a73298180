#include "psy/io/xdmf.hpp"

#include <cstdio>
#include <sstream>

namespace psy::io {

namespace {

// One frame's slice [f, 0:rows, 0:cols] of a [F, rows, cols] dataset (cols = 0: [F, rows]).
void hyperslab(std::ostringstream& out, const std::string& h5, const std::string& dataset,
               std::size_t frame, std::size_t frames, std::size_t rows, std::size_t cols) {
  // XDMF hyperslab: rows of (start, stride, count), one column per dimension.
  std::ostringstream start, stride, count, dims;
  start << frame << " 0";
  stride << "1 1";
  count << "1 " << rows;
  dims << rows;
  if (cols > 0) {
    start << " 0";
    stride << " 1";
    count << " " << cols;
    dims << " " << cols;
  }
  const int rank = cols > 0 ? 3 : 2;
  out << "        <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << dims.str() << "\">\n"
      << "          <DataItem Dimensions=\"3 " << rank << "\" Format=\"XML\">" << start.str() << " "
      << stride.str() << " " << count.str() << "</DataItem>\n"
      << "          <DataItem Dimensions=\"" << frames << " " << dims.str()
      << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << dataset
      << "</DataItem>\n        </DataItem>\n";
}

void vector_attribute(std::ostringstream& out, const std::string& name, const std::string& h5,
                      const std::string& dataset, std::size_t f, std::size_t frames, std::size_t rows) {
  out << "      <Attribute Name=\"" << name << "\" AttributeType=\"Vector\" Center=\"Node\">\n";
  hyperslab(out, h5, dataset, f, frames, rows, 3);
  out << "      </Attribute>\n";
}

}  // namespace

std::string xdmf_text(const XdmfLayout& l, const std::string& h5, const std::vector<double>& times) {
  std::ostringstream out;
  out.precision(17);
  const std::size_t frames = times.size();
  out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n";
  const auto series = [&](const std::string& name, auto body) {
    out << "  <Grid Name=\"" << name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t f = 0; f < frames; ++f) {
      out << "    <Grid Name=\"" << name << "_" << f << "\" GridType=\"Uniform\">\n"
          << "      <Time Value=\"" << times[f] << "\"/>\n";
      body(f);
      out << "    </Grid>\n";
    }
    out << "  </Grid>\n";
  };
  if (l.particles > 0) {
    series("particles", [&](std::size_t f) {
      out << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << l.particles << "\"/>\n"
          << "      <Geometry GeometryType=\"XYZ\">\n";
      hyperslab(out, h5, "/particles/position", f, frames, l.particles, 3);
      out << "      </Geometry>\n"
          << "      <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "        <DataItem Dimensions=\"" << l.particles
          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5
          << ":/particles/radius</DataItem>\n      </Attribute>\n";
      vector_attribute(out, "velocity", h5, "/particles/velocity", f, frames, l.particles);
      vector_attribute(out, "angular_velocity", h5, "/particles/angular_velocity", f, frames, l.particles);
    });
  }
  if (l.rod_nodes > 0) {
    series("rods", [&](std::size_t f) {
      out << "      <Topology TopologyType=\"" << (l.nodes_per_element == 3 ? "Edge_3" : "Polyline")
          << "\" NumberOfElements=\"" << l.rod_elements << "\" NodesPerElement=\""
          << l.nodes_per_element << "\">\n"
          << "        <DataItem Dimensions=\"" << l.rod_elements << " " << l.nodes_per_element
          << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5
          << ":/rods/elements</DataItem>\n      </Topology>\n"
          << "      <Geometry GeometryType=\"XYZ\">\n";
      hyperslab(out, h5, "/rods/position", f, frames, l.rod_nodes, 3);
      out << "      </Geometry>\n";
      vector_attribute(out, "velocity", h5, "/rods/velocity", f, frames, l.rod_nodes);
      vector_attribute(out, "rotation", h5, "/rods/rotation", f, frames, l.rod_nodes);
    });
  }
  out << "</Domain>\n</Xdmf>\n";
  return out.str();
}

}  // namespace psy::io
