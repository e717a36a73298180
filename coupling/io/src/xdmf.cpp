#include "io/xdmf.hpp"

#include <cstdio>
#include <sstream>

namespace io {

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
  for (const XdmfGrid& g : l) {
    if (g.points == 0) continue;
    const std::string group = "/" + g.name + "/";
    series(g.name, [&](std::size_t f) {
      if (g.elements == 0) {
        out << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << g.points << "\"/>\n";
      } else {
        out << "      <Topology TopologyType=\"" << (g.nodes_per_element == 3 ? "Edge_3" : "Polyline")
            << "\" NumberOfElements=\"" << g.elements << "\" NodesPerElement=\"" << g.nodes_per_element
            << "\">\n"
            << "        <DataItem Dimensions=\"" << g.elements << " " << g.nodes_per_element
            << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << group
            << "elements</DataItem>\n      </Topology>\n";
      }
      out << "      <Geometry GeometryType=\"XYZ\">\n";
      hyperslab(out, h5, group + "position", f, frames, g.points, 3);
      out << "      </Geometry>\n";
      for (const std::string& a : g.static_scalars)
        out << "      <Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
            << "        <DataItem Dimensions=\"" << g.points
            << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << group << a
            << "</DataItem>\n      </Attribute>\n";
      for (const std::string& a : g.vectors) vector_attribute(out, a, h5, group + a, f, frames, g.points);
    });
  }
  out << "</Domain>\n</Xdmf>\n";
  return out.str();
}

}  // namespace io
