#pragma once
// Private to module preview: the text of a .vtm, for writers that publish it together with its pieces.

#include <filesystem>
#include <string>
#include <vector>

#include "helicam/preview/multiblock.hpp"

namespace helicam::preview::detail {

/// The XML write_multiblock() writes to `path`.
std::string multiblock_xml(const std::filesystem::path& path, const std::vector<MultiblockEntry>& entries);

}  // namespace helicam::preview::detail
