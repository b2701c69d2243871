#include "helicam/preview/multiblock.hpp"

#include <string>
#include <system_error>

#include "helicam/core/atomic_file.hpp"
#include "multiblock_xml.hpp"

namespace helicam::preview {

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::filesystem::path absolute_of(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::path a = std::filesystem::absolute(p, ec);
  return (ec ? p : a).lexically_normal();
}

std::string relative_name(const std::filesystem::path& file, const std::filesystem::path& base) {
  if (file.is_relative()) return file.lexically_normal().generic_string();
  const std::filesystem::path rel = absolute_of(file).lexically_relative(base);
  return (rel.empty() ? file : rel).generic_string();
}

std::string dataset(int index, const MultiblockEntry& e, const std::filesystem::path& base, const char* indent) {
  return std::string(indent) + "<DataSet index=\"" + std::to_string(index) + "\" name=\"" + xml_escape(e.name) +
         "\" file=\"" + xml_escape(relative_name(e.file, base)) + "\"/>\n";
}

}  // namespace

namespace detail {

std::string multiblock_xml(const std::filesystem::path& path, const std::vector<MultiblockEntry>& entries) {
  const std::filesystem::path base = absolute_of(path).parent_path();
  std::vector<std::string> groups;
  for (const MultiblockEntry& e : entries) {
    if (e.group.empty()) continue;
    bool seen = false;
    for (const std::string& g : groups) seen = seen || g == e.group;
    if (!seen) groups.push_back(e.group);
  }
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <vtkMultiBlockDataSet>\n";
  int index = 0;
  for (const MultiblockEntry& e : entries) {
    if (e.group.empty()) xml += dataset(index++, e, base, "    ");
  }
  for (const std::string& g : groups) {
    xml += "    <Block index=\"" + std::to_string(index++) + "\" name=\"" + xml_escape(g) + "\">\n";
    int inner = 0;
    for (const MultiblockEntry& e : entries) {
      if (e.group == g) xml += dataset(inner++, e, base, "      ");
    }
    xml += "    </Block>\n";
  }
  xml += "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
  return xml;
}

}  // namespace detail

void write_multiblock(const std::filesystem::path& path, const std::vector<MultiblockEntry>& entries) {
  core::write_file_atomically(path, detail::multiblock_xml(path, entries));
}

}  // namespace helicam::preview
