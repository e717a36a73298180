#include "io/xdmf.hpp"

#include <cstdio>
#include <sstream>

namespace io {

namespace {

// The view of frame f of the series <group>/<name> (frame_view_path, a [rows, 3] dataset).
void frame_item(std::ostringstream& out, const std::string& h5, const std::string& group,
                const std::string& name, std::size_t frame, std::size_t rows) {
  out << "        <DataItem Dimensions=\"" << rows << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
      << h5 << ":" << frame_view_path(group, name, frame) << "</DataItem>\n";
}

}  // namespace

std::string frame_view_path(const std::string& group, const std::string& name, std::size_t frame) {
  return "/xdmf/" + group + "/" + name + "/" + std::to_string(frame);
}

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
      frame_item(out, h5, g.name, "position", f, g.points);
      out << "      </Geometry>\n";
      for (const std::string& a : g.static_scalars)
        out << "      <Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
            << "        <DataItem Dimensions=\"" << g.points
            << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << group << a
            << "</DataItem>\n      </Attribute>\n";
      for (const std::string& a : g.vectors) {
        out << "      <Attribute Name=\"" << a << "\" AttributeType=\"Vector\" Center=\"Node\">\n";
        frame_item(out, h5, g.name, a, f, g.points);
        out << "      </Attribute>\n";
      }
    });
  }
  out << "</Domain>\n</Xdmf>\n";
  return out.str();
}

}  // namespace io
