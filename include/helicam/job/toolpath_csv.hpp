#pragma once
/// \file The machine-neutral toolpath file: one CSV row per pose with the move that arrives at it
/// (docs/toolpath-format.md). Part frame, mm, rad.

#include <filesystem>
#include <string>
#include <string_view>

#include "helicam/toolpath/toolpath.hpp"

namespace helicam::job {

/// What a toolpath file says about where it came from (its first line).
struct ToolpathOrigin {
  std::string operation;  ///< operation name
  std::string part;       ///< part name
  std::string tool;       ///< tool name
};

/// The CSV text of a toolpath: a "# helicam toolpath ..." line, the column header, one row per pose. Doubles
/// are printed round-trip exact.
std::string toolpath_csv(const toolpath::Toolpath& path, const ToolpathOrigin& origin);

/// Reads a toolpath file written by toolpath_csv. Throws core::IoError when it cannot be read and
/// core::InvalidInput naming the file and line for anything malformed.
toolpath::Toolpath read_toolpath_csv(const std::filesystem::path& path, ToolpathOrigin* origin = nullptr);

/// Parses toolpath file text; `source` names it in diagnostics. Throws core::InvalidInput as read_toolpath_csv.
toolpath::Toolpath parse_toolpath_csv(std::string_view text, const std::string& source, ToolpathOrigin* origin = nullptr);

}  // namespace helicam::job
