#pragma once
/// \file A VTK XML multiblock file (.vtm) that ties written preview files together by relative path, so
/// that ParaView opens a whole job with one file. Blocks are grouped by name; the pieces are not copied.

#include <filesystem>
#include <string>
#include <vector>

namespace helicam::preview {

/// One file of the multiblock.
struct MultiblockEntry {
  std::string group;           ///< name of the block it sits in ("parts", "operation finish"); empty: top level
  std::string name;            ///< block name ParaView shows
  std::filesystem::path file;  ///< the piece: absolute, or relative to the .vtm's directory
};

/// Writes `path` (.vtm) atomically: top-level entries first as data sets, then one block per group in the
/// order the groups first appear. Files are referenced relative to the .vtm's directory (with '/').
/// Throws core::IoError when the file cannot be written.
void write_multiblock(const std::filesystem::path& path, const std::vector<MultiblockEntry>& entries);

}  // namespace helicam::preview
